// TableReader: the point/coordinate table rules, applied a chunk of lines at a time.
#include "internal/table_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "strata/geometry/error.hpp"
#include "strata/geometry/types.hpp"

namespace strata::detail {
namespace {

bool is_separator(char c) { return c == ',' || c == ' ' || c == '\t' || c == '\r'; }

// A field is a number if from_chars reads all of it (a leading '+' allowed). Finite values of
// magnitude at most kMaxCoordinate are usable; beyond that squared distances overflow
// (docs/mesh-projection.md, "Input limits").
bool read_number(std::string_view field, double& value, bool& usable) {
  const char* first = field.data();
  const char* last = field.data() + field.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  // "1e400" is out of range but still a number: such a row is refused, not taken for a header.
  const bool number = ptr == last && ptr != first && (ec == std::errc() || ec == std::errc::result_out_of_range);
  usable = number && ec == std::errc() && std::isfinite(value) && std::abs(value) <= kMaxCoordinate;
  return number;
}

// Splits a line (comment already cut) on commas and blanks and reads each field.
ParsedLine parse_line(std::string_view line) {
  ParsedLine out;
  bool any_number = false;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_separator(line[j])) ++j;
    const std::string_view field = line.substr(i, j - i);
    double value = 0;
    bool usable = false;
    any_number |= read_number(field, value, usable);
    if (!usable && out.kind != ParsedLine::not_numbers) {
      out.kind = ParsedLine::not_numbers;
      out.bad_field = field;
    }
    if (out.kind == ParsedLine::blank) out.kind = ParsedLine::numbers;
    if (usable && out.fields < 4) out.values[out.fields] = value;
    ++out.fields;
    i = j;
  }
  // A header is a row none of whose fields is a number ("x,y,z"); "1,2,x" is a bad data row.
  out.header_like = out.kind == ParsedLine::not_numbers && !any_number;
  return out;
}

}  // namespace

TableReader::TableReader(std::istream& in, std::string source, int min_fields, int max_fields)
    : in_(in), source_(std::move(source)), min_fields_(min_fields), max_fields_(max_fields) {}

bool TableReader::read(TableChunk& chunk, std::size_t max_lines) {
  chunk.text.clear();
  chunk.ends.clear();
  chunk.parsed.clear();
  chunk.first_line = next_line_;
  std::size_t scanned = 0;      // pending_[0, scanned) holds complete lines only
  std::size_t search_from = 0;  // no '\n' in pending_[scanned, search_from)
  constexpr std::size_t kBlock = 1 << 18;
  // A table line holds a few numbers; a longer one is not a table (and must not fill the memory).
  constexpr std::size_t kLongestLine = std::size_t{1} << 24;
  while (chunk.ends.size() < max_lines) {
    const std::size_t nl = pending_.find('\n', search_from);
    if (nl != std::string::npos) {
      chunk.ends.push_back(static_cast<std::uint32_t>(nl));
      scanned = search_from = nl + 1;
      continue;
    }
    search_from = pending_.size();
    if (search_from - scanned > kLongestLine)
      throw Error(source_ + ":" + std::to_string(next_line_ + static_cast<long long>(chunk.ends.size())) +
                  ": line longer than 16 MB; not a table of numbers");
    if (at_end_) {
      if (scanned < pending_.size()) {  // a last line without '\n'
        pending_ += '\n';
        continue;
      }
      break;
    }
    const std::size_t old = pending_.size();
    pending_.resize(old + kBlock);
    in_.read(pending_.data() + old, kBlock);
    pending_.resize(old + static_cast<std::size_t>(in_.gcount()));
    if (in_.bad()) throw Error("cannot read " + source_);
    if (!in_) at_end_ = true;
  }
  require(scanned < (std::size_t{1} << 32), source_ + ": a chunk of lines longer than 4 GB");
  chunk.text.assign(pending_, 0, scanned);
  pending_.erase(0, scanned);
  next_line_ += static_cast<long long>(chunk.ends.size());
  return !chunk.ends.empty();
}

void TableReader::parse(TableChunk& chunk) {
  chunk.parsed.resize(chunk.ends.size());
  std::size_t start = 0;
  for (std::size_t k = 0; k < chunk.ends.size(); ++k) {
    std::string_view line(chunk.text.data() + start, chunk.ends[k] - start);
    start = chunk.ends[k] + 1;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    chunk.parsed[k] = parse_line(line);
  }
}

void TableReader::accept(const TableChunk& chunk, TableRows& rows) {
  rows.values.clear();
  rows.fields.clear();
  rows.lines.clear();
  rows.first_row = rows_;
  for (std::size_t k = 0; k < chunk.parsed.size(); ++k) {
    const ParsedLine& p = chunk.parsed[k];
    if (p.kind == ParsedLine::blank) continue;
    const bool first_content = !seen_content_;
    seen_content_ = true;
    if (p.kind == ParsedLine::not_numbers && first_content && p.header_like) continue;  // the one header line
    const long long line_no = chunk.first_line + static_cast<long long>(k);
    const std::string where = source_ + ":" + std::to_string(line_no) + ": ";
    if (p.kind == ParsedLine::not_numbers)
      throw Error(where + "'" + std::string(p.bad_field) + "' is not a finite number of magnitude at most 1e18");
    if (p.fields < min_fields_ || p.fields > max_fields_)
      throw Error(where + "expected " + std::to_string(min_fields_) +
                  (max_fields_ > min_fields_ ? " or " + std::to_string(max_fields_) : std::string()) +
                  " numbers, found " + std::to_string(p.fields));
    rows.values.push_back(p.values);
    rows.fields.push_back(p.fields);
    rows.lines.push_back(line_no);
  }
  rows_ += static_cast<long long>(rows.values.size());
}

}  // namespace strata::detail
