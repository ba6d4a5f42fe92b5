#pragma once
// Exact closest-point projection onto a triangle mesh. Embree's BVH finds the
// candidates; distances are then computed in double precision, so results equal a
// brute-force double-precision closest point. Embree and CGAL stay in the .cpp.
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_io.hpp"

namespace strata {

namespace detail {
struct ProjectorCache;  // geometry/src/mesh/projector_cache.cpp
}

/// The closest point of a mesh to a query point p.
struct MeshPoint {
  Vec3 point = Vec3::Zero();        ///< closest point on the mesh
  Vec3 normal = Vec3::Zero();       ///< outward unit normal with p = point + signed_distance * normal
                                    ///< (for p on the surface: the angle-weighted pseudo-normal)
  double signed_distance = 0;       ///< z: distance, positive outside (sign rule: see SignRule)
  int face = -1;                    ///< face holding the closest point (smallest index among ties)
  Vec3 barycentric = Vec3::Zero();  ///< of point in face
  int ties = 1;                     ///< number of faces at the same (minimal) distance not sharing the point
};

/// How the sign of z is decided; chosen from validate_mesh() at construction.
enum class SignRule {
  pseudo_normal,   ///< clean mesh: angle-weighted pseudo-normal at the closest feature (equals CGAL's exact side test)
  winding_number,  ///< open, non-manifold or self-intersecting mesh: inside iff generalised winding number > 1/2
};

class MeshProjector {
 public:
  /// Builds the acceleration structures. Throws strata::Error for an empty mesh.
  explicit MeshProjector(TriangleMesh mesh);
  /// The same, for a caller that has validated the mesh already: `report` must be validate_mesh(mesh).
  /// (MeshObject validates first so that it can build the chart while the projector is built.)
  MeshProjector(TriangleMesh mesh, MeshReport report);
  ~MeshProjector();
  MeshProjector(MeshProjector&&) noexcept;
  MeshProjector& operator=(MeshProjector&&) noexcept;

  /// Global closest point; distance equal to brute force within 1e-12 of the bounding-box diagonal.
  MeshPoint closest(const Vec3& p) const;
  /// Same result as closest(p), faster when p is near the query that produced previous.
  MeshPoint closest_near(const Vec3& p, const MeshPoint& previous) const;
  /// closest() for every point, on all cores, in input order.
  std::vector<MeshPoint> closest_all(const std::vector<Vec3>& points) const;
  /// sink(i, closest(points[i])) for every i, on all cores: once per point, from any thread, in no
  /// fixed order, concurrently for different i (closest_all without the vector of answers, for
  /// callers that store them elsewhere). A bad point throws before any reaches the sink.
  void closest_each(std::span<const Vec3> points, const std::function<void(std::size_t, const MeshPoint&)>& sink) const;

  /// Generalised winding number of the mesh around p (1 inside, 0 outside a closed mesh).
  double winding_number(const Vec3& p) const;

  SignRule sign_rule() const;
  const MeshReport& report() const;
  const TriangleMesh& mesh() const;
  Box3 bounds() const;

 private:
  struct Impl;
  // The projector cache stores a built projector's state and reads it back for the same mesh.
  friend struct detail::ProjectorCache;
  explicit MeshProjector(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
