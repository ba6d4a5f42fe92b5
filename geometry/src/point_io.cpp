#include "strata/geometry/point_io.hpp"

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
bool parse_row(const std::string& line, Vec3& out, std::string& bad_field, int& fields) {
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
    if (fields < 3) out[fields] = value;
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

}  // namespace

std::vector<Vec3> read_triples(std::istream& in, const std::string& source) {
  std::vector<Vec3> rows;
  std::string line;
  int line_no = 0;
  bool seen_content = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r,") == std::string::npos) continue;
    Vec3 row;
    std::string bad;
    int fields = 0;
    const bool numeric = parse_row(line, row, bad, fields);
    if (!numeric && !seen_content && looks_like_header(line)) {  // the one allowed header line
      seen_content = true;
      continue;
    }
    seen_content = true;
    const std::string where = source + ":" + std::to_string(line_no) + ": ";
    if (!numeric) throw Error(where + "'" + bad + "' is not a finite number of magnitude at most 1e18");
    if (fields != 3) throw Error(where + "expected 3 numbers, found " + std::to_string(fields));
    rows.push_back(row);
  }
  if (in.bad()) throw Error("cannot read " + source);
  return rows;
}

std::string format_exact(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void write_projection_csv(std::ostream& out, const std::vector<Projection>& rows) {
  out << "u,v,z,cx,cy,cz,nx,ny,nz,face\n";
  for (const Projection& p : rows) {
    if (p.has_uv) out << format_exact(p.coords.u) << ',' << format_exact(p.coords.v) << ',';
    else out << ",,";
    out << format_exact(p.coords.z);
    for (int k = 0; k < 3; ++k) out << ',' << format_exact(p.point[k]);
    for (int k = 0; k < 3; ++k) out << ',' << format_exact(p.normal[k]);
    out << ',' << p.face << '\n';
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
