#include "strata/geometry/point_io.hpp"

#include <charconv>
#include <cmath>
#include <istream>
#include <ostream>

#include "internal/table_reader.hpp"
#include "strata/geometry/error.hpp"

namespace strata {
namespace {

// The whole table through the chunked reader, so that streamed and whole-file reads share every rule.
template <typename Row>
void read_table(std::istream& in, const std::string& source, int min_fields, int max_fields, Row row) {
  detail::TableReader reader(in, source, min_fields, max_fields);
  detail::TableChunk chunk;
  detail::TableRows rows;
  while (reader.read(chunk, 1 << 16)) {
    detail::TableReader::parse(chunk);
    reader.accept(chunk, rows);
    for (std::size_t k = 0; k < rows.values.size(); ++k)
      row(rows.values[k], rows.fields[k], source + ":" + std::to_string(rows.lines[k]) + ": ");
  }
}

}  // namespace

std::vector<Vec3> read_triples(std::istream& in, const std::string& source) {
  std::vector<Vec3> rows;
  read_table(in, source, 3, 3, [&](const std::array<double, 4>& x, int, const std::string&) {
    rows.emplace_back(x[0], x[1], x[2]);
  });
  return rows;
}

int chart_id_from_number(double value, const std::string& where) {
  if (!(value >= 0 && value <= 1e9 && value == std::floor(value)))
    throw Error(where + "chart '" + format_exact(value) + "' is not a chart id (a whole number >= 0)");
  return static_cast<int>(value);
}

SurfaceCoords coords_of_row(const std::array<double, 4>& x, int fields, const std::string& where) {
  SurfaceCoords c{x[0], x[1], x[2], 0};
  if (fields == 4) c.chart = chart_id_from_number(x[3], where);
  return c;
}

std::vector<SurfaceCoords> read_coords(std::istream& in, const std::string& source) {
  std::vector<SurfaceCoords> rows;
  read_table(in, source, 3, 4, [&](const std::array<double, 4>& x, int fields, const std::string& where) {
    rows.push_back(coords_of_row(x, fields, where));
  });
  return rows;
}

void append_exact(std::string& out, double value) {
  char buffer[32];  // the shortest round-trip form of a double has at most 24 characters
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, r.ptr);
}

std::string format_exact(double value) {
  std::string s;
  append_exact(s, value);
  return s;
}

const char* projection_csv_header() { return "u,v,z,cx,cy,cz,nx,ny,nz,face,chart\n"; }
const char* lift_csv_header() { return "x,y,z,nx,ny,nz\n"; }

void append_projection_row(std::string& out, const Projection& p) {
  if (p.has_uv) {
    append_exact(out, p.coords.u);
    out += ',';
    append_exact(out, p.coords.v);
  } else {
    out += ',';
  }
  out += ',';
  append_exact(out, p.coords.z);
  for (int k = 0; k < 3; ++k) out += ',', append_exact(out, p.point[k]);
  for (int k = 0; k < 3; ++k) out += ',', append_exact(out, p.normal[k]);
  out += ',';
  out += std::to_string(p.face);
  out += ',';
  if (p.has_uv) out += std::to_string(p.coords.chart);
  out += '\n';
}

void append_lift_row(std::string& out, const Lifted& l) {
  for (int k = 0; k < 3; ++k) append_exact(out, l.point[k]), out += ',';
  for (int k = 0; k < 3; ++k) append_exact(out, l.normal[k]), out += k < 2 ? ',' : '\n';
}

void write_projection_csv(std::ostream& out, const std::vector<Projection>& rows) {
  std::string text = projection_csv_header();
  for (const Projection& p : rows) append_projection_row(text, p);
  out << text;
}

void write_lift_csv(std::ostream& out, const std::vector<Lifted>& rows) {
  std::string text = lift_csv_header();
  for (const Lifted& l : rows) append_lift_row(text, l);
  out << text;
}

}  // namespace strata
