#include "strata/geometry/object_batch.hpp"

#include "strata/geometry/error.hpp"

namespace strata {

ProjectionMode parse_projection_mode(const std::string& mode) {
  if (mode == "closest") return ProjectionMode::closest;
  if (mode == "smooth") return ProjectionMode::smooth;
  throw Error("--mode must be 'closest' or 'smooth', not '" + mode + "'");
}

// Sequential on purpose: the first bad row (in input order) is the one reported.
std::vector<Lifted> lift_all(const Object& object, const std::vector<SurfaceCoords>& coords, ProjectionMode mode,
                             const std::string& source) {
  std::vector<Lifted> rows;
  rows.reserve(coords.size());
  for (std::size_t i = 0; i < coords.size(); ++i) {
    try {
      rows.push_back(object.lift(coords[i], mode));
    } catch (const Error& e) {
      throw Error(source + ": row " + std::to_string(i + 1) + ": " + e.what());
    }
  }
  return rows;
}

}  // namespace strata
