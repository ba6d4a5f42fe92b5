#pragma once
// Plain-text point and coordinate tables, as the command line reads and writes them.
// For tables too large to hold, point_stream.hpp reads, answers and writes them in chunks.
#include <array>
#include <iosfwd>
#include <string>
#include <vector>

#include "strata/geometry/types.hpp"

namespace strata {

/// Reads rows of three finite numbers separated by commas and/or blanks. Blank lines and
/// '#' comments are skipped; one header line (a first row that is not numeric) is allowed.
/// `source` names the input in error messages, which give the line number.
std::vector<Vec3> read_triples(std::istream& in, const std::string& source);

/// Reads rows of `strata lift` input: u v z [chart], the chart a whole number >= 0 (default 0).
/// Same rules as read_triples otherwise.
std::vector<SurfaceCoords> read_coords(std::istream& in, const std::string& source);

/// The chart id a table holds as a number: a whole number in [0, 1e9]; otherwise throws strata::Error
/// "<where>chart '<value>' is not a chart id (a whole number >= 0)".
int chart_id_from_number(double value, const std::string& where);

/// One row of read_coords' table (fields: 3 or 4 numbers in x). Throws strata::Error, message
/// prefixed by `where`, for a chart column that is not a whole number >= 0 (chart_id_from_number).
SurfaceCoords coords_of_row(const std::array<double, 4>& x, int fields, const std::string& where);

/// CSV header and rows of `strata project`: u,v,z,cx,cy,cz,nx,ny,nz,face,chart (format_exact;
/// u, v and chart left empty when the projection has no chart).
void write_projection_csv(std::ostream& out, const std::vector<Projection>& rows);

/// CSV header and rows of `strata lift`: x,y,z,nx,ny,nz (format_exact).
void write_lift_csv(std::ostream& out, const std::vector<Lifted>& rows);

/// The header lines (with '\n') of the two tables, and one row of each appended to `out`.
const char* projection_csv_header();
const char* lift_csv_header();
void append_projection_row(std::string& out, const Projection& p);
void append_lift_row(std::string& out, const Lifted& l);

/// The shortest text that reads back (strtod, std::from_chars) to the same double, bit for bit
/// (std::to_chars): "0.1", "-0", "5e-324", "1.7976931348623157e+308".
std::string format_exact(double value);
void append_exact(std::string& out, double value);

}  // namespace strata
