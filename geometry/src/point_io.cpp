#include "strata/geometry/point_io.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>

#include "strata/geometry/error.hpp"

namespace strata {
namespace {

// Splits a line on commas and blanks; parses each field with from_chars so that
// "1e400", "nan" or "1.5x" are rejected with the exact field in the message.
bool parse_row(const std::string& line, std::array<double, 4>& out, std::string& bad_field, int& fields) {
  fields = 0;
  std::size_t i = 0;
  const auto is_sep = [](char c) { return c == ',' || c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_sep(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_sep(line[j])) ++j;
    const std::string field = line.substr(i, j - i);
    double value = 0;
    const char* first = field.data();
    if (!field.empty() && field[0] == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, field.data() + field.size(), value);
    // Beyond kMaxCoordinate squared distances overflow (docs/mesh-projection.md, "Input limits").
    if (ec != std::errc() || ptr != field.data() + field.size() || !std::isfinite(value) ||
        std::abs(value) > kMaxCoordinate) {
      bad_field = field;
      return false;
    }
    if (fields < 4) out[fields] = value;
    ++fields;
    i = j;
  }
  return true;
}

// A header is a first row none of whose fields is a number ("x,y,z"); a row like
// "1,2,x" is a malformed data row, not a header. A field that reads as a number but is out of
// range ("1e400", "nan", "1e300") is a number too, so that such a row is refused, not skipped.
bool looks_like_header(const std::string& line) {
  std::string rest = line;
  for (char& c : rest) if (c == ',' || c == '\t' || c == '\r') c = ' ';
  std::size_t i = 0;
  while ((i = rest.find_first_not_of(' ', i)) != std::string::npos) {
    const std::size_t j = std::min(rest.find(' ', i), rest.size());
    const char* first = rest.data() + i;
    if (*first == '+') ++first;
    double value = 0;
    const auto [ptr, ec] = std::from_chars(first, rest.data() + j, value);
    if (ptr == rest.data() + j && ptr != first) return false;
    i = j;
  }
  return true;
}

// Reads the table's rows of min_fields..max_fields numbers and hands each to `row(values, fields, where)`.
template <typename Row>
void read_table(std::istream& in, const std::string& source, int min_fields, int max_fields, Row row) {
  std::string line;
  int line_no = 0;
  bool seen_content = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
    std::array<double, 4> values{};
    std::string bad;
    int fields = 0;
    const bool numeric = parse_row(line, values, bad, fields);
    if (!numeric && !seen_content && looks_like_header(line)) {  // the one allowed header line
      seen_content = true;
      continue;
    }
    seen_content = true;
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (!numeric) throw Error(where + "'" + bad + "' is not a finite number of magnitude at most 1e18");
    if (fields < min_fields || fields > max_fields)
      throw Error(where + "expected " + std::to_string(min_fields) +
                  (max_fields > min_fields ? " or " + std::to_string(max_fields) : std::string()) +
                  " numbers, found " + std::to_string(fields));
    row(values, fields, where);
  }
  if (in.bad()) throw Error("cannot read " + source);
}

}  // namespace

std::vector<Vec3> read_triples(std::istream& in, const std::string& source) {
  std::vector<Vec3> rows;
  read_table(in, source, 3, 3, [&](const std::array<double, 4>& x, int, const std::string&) {
    rows.emplace_back(x[0], x[1], x[2]);
  });
  return rows;
}

std::vector<SurfaceCoords> read_coords(std::istream& in, const std::string& source) {
  std::vector<SurfaceCoords> rows;
  read_table(in, source, 3, 4, [&](const std::array<double, 4>& x, int fields, const std::string& where) {
    SurfaceCoords c{x[0], x[1], x[2], 0};
    if (fields == 4) c.chart = chart_id_from_number(x[3], where);
    rows.push_back(c);
  });
  return rows;
}

int chart_id_from_number(double value, const std::string& where) {
  if (!(value >= 0 && value <= 1e9 && value == std::floor(value)))
    throw Error(where + "chart '" + format_exact(value) + "' is not a chart id (a whole number >= 0)");
  return static_cast<int>(value);
}

std::string format_exact(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void write_projection_csv(std::ostream& out, const std::vector<Projection>& rows) {
  out << "u,v,z,cx,cy,cz,nx,ny,nz,face,chart\n";
  for (const Projection& p : rows) {
    if (p.has_uv) out << format_exact(p.coords.u) << ',' << format_exact(p.coords.v) << ',';
    else out << ",,";
    out << format_exact(p.coords.z);
    for (int k = 0; k < 3; ++k) out << ',' << format_exact(p.point[k]);
    for (int k = 0; k < 3; ++k) out << ',' << format_exact(p.normal[k]);
    out << ',' << p.face << ',';
    if (p.has_uv) out << p.coords.chart;
    out << '\n';
  }
}

void write_lift_csv(std::ostream& out, const std::vector<Lifted>& rows) {
  out << "x,y,z,nx,ny,nz\n";
  for (const Lifted& l : rows) {
    for (int k = 0; k < 3; ++k) out << format_exact(l.point[k]) << ',';
    for (int k = 0; k < 3; ++k) out << format_exact(l.normal[k]) << (k < 2 ? ',' : '\n');
  }
}

}  // namespace strata
