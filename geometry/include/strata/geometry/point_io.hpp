#pragma once
// Plain-text point and coordinate tables, as the command line reads and writes them.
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

/// CSV header and rows of `strata project`: u,v,z,cx,cy,cz,nx,ny,nz,face,chart (%.17g;
/// u, v and chart left empty when the projection has no chart).
void write_projection_csv(std::ostream& out, const std::vector<Projection>& rows);

/// CSV header and rows of `strata lift`: x,y,z,nx,ny,nz (%.17g).
void write_lift_csv(std::ostream& out, const std::vector<Lifted>& rows);

/// Formats a double so that it reads back to the same value (%.17g).
std::string format_exact(double value);

}  // namespace strata
