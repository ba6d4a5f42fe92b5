#pragma once
// A point or coordinate table read in chunks of lines, in three steps so that a streamed run
// can parse chunks on several threads and still apply the table's rules in input order:
//   read()   serial, in order: the next lines of raw text;
//   parse()  any thread: each line's numbers, or the field that is not a number;
//   accept() serial, in order: the one-header rule, the field counts, the first error.
#include <array>
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace strata::detail {

/// What parse() found on one line.
struct ParsedLine {
  enum Kind : std::uint8_t { blank, numbers, not_numbers } kind = blank;
  bool header_like = false;        ///< not_numbers and no field is a number ("x,y,z")
  int fields = 0;                  ///< numbers: how many
  std::array<double, 4> values{};  ///< numbers: the first four
  std::string_view bad_field;      ///< not_numbers: the first field that is not a finite number <= 1e18
};

/// Lines of the input as read, and (after parse) what is on each.
struct TableChunk {
  std::string text;                 ///< the lines, each ended by '\n'
  std::vector<std::uint32_t> ends;  ///< end offset (at the '\n') of each line in text
  long long first_line = 1;         ///< input line number of the chunk's first line
  std::vector<ParsedLine> parsed;   ///< one per line, filled by parse()
};

/// The accepted data rows of a chunk.
struct TableRows {
  std::vector<std::array<double, 4>> values;
  std::vector<int> fields;
  std::vector<long long> lines;  ///< input line number of each row
  long long first_row = 0;       ///< index (from 0) of the first row among all data rows
};

class TableReader {
 public:
  /// Rows of min_fields..max_fields numbers; `source` names the input in messages ("points.csv:3: ...").
  TableReader(std::istream& in, std::string source, int min_fields, int max_fields);

  /// Replaces chunk's text by the next lines, at most max_lines (>= 1). False at the end of the input.
  bool read(TableChunk& chunk, std::size_t max_lines);

  /// Fills chunk.parsed. Touches nothing but the chunk, so chunks can be parsed concurrently.
  static void parse(TableChunk& chunk);

  /// The chunk's data rows, in order. Must see the chunks in input order: it keeps the header rule
  /// (one header line, only before any data). Throws strata::Error for the first bad line.
  void accept(const TableChunk& chunk, TableRows& rows);

  const std::string& source() const { return source_; }

 private:
  std::istream& in_;
  std::string source_;
  int min_fields_, max_fields_;
  std::string pending_;     ///< read from the stream, not yet handed out
  bool at_end_ = false;
  long long next_line_ = 1;
  bool seen_content_ = false;
  long long rows_ = 0;
};

}  // namespace strata::detail
