#pragma once
// `strata project` and `strata lift` on tables of any length: read, answer and write a chunk
// of rows at a time, in input order, so that memory does not grow with the number of rows.
// Same tables, rules and messages as point_io.hpp's whole-table functions.
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <string>

#include "strata/geometry/object.hpp"

namespace strata {

struct StreamOptions {
  /// Lines per chunk. A few chunks are in flight at once (reading, answering on all cores,
  /// writing), so memory is a few times this many rows, whatever the table's length.
  std::size_t chunk_lines = 16384;
  /// Called after each chunk is written, with the number of data rows written so far.
  std::function<void(long long rows)> progress;
};

/// Reads points (x y z per line) from `in`, writes their projections as write_projection_csv
/// would (header, then one row per point in input order) to `out`. Throws strata::Error for the
/// first bad line or failed projection (in input order); rows before it may have been written.
void project_table(const Object& object, ProjectionMode mode, std::istream& in, const std::string& source,
                   std::ostream& out, const StreamOptions& options = {});

/// Reads coordinates (u v z [chart] per line) and writes their lifts as write_lift_csv would.
/// A coordinate that cannot be lifted is reported as "<source>: row N: <why>" (N counts data rows from 1).
void lift_table(const Object& object, ProjectionMode mode, std::istream& in, const std::string& source,
                std::ostream& out, const StreamOptions& options = {});

}  // namespace strata
