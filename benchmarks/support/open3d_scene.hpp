#pragma once
// Open3D's tensor RaycastingScene (Debian libopen3d-dev), used the documented way:
// AddTriangles from float32/uint32 tensors, ComputeClosestPoints on a batch of points.
// Only compiled when CMake found Open3D (STRATA_HAVE_OPEN3D).
#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>

#include <cstdint>
#include <vector>

#include "strata/geometry/mesh.hpp"

namespace strata::bench {

class Open3dScene {
 public:
  /// Adds the mesh as one float32 geometry.
  explicit Open3dScene(const TriangleMesh& mesh) {
    namespace o3c = open3d::core;
    std::vector<float> v;
    v.reserve(3 * mesh.vertices.size());
    for (const auto& x : mesh.vertices) v.insert(v.end(), {float(x.x()), float(x.y()), float(x.z())});
    std::vector<uint32_t> f;
    f.reserve(3 * mesh.faces.size());
    for (const auto& t : mesh.faces) f.insert(f.end(), {uint32_t(t[0]), uint32_t(t[1]), uint32_t(t[2])});
    scene_.AddTriangles(o3c::Tensor(v, {int64_t(mesh.vertices.size()), 3}, o3c::Float32),
                        o3c::Tensor(f, {int64_t(mesh.faces.size()), 3}, o3c::UInt32));
    // The scene commits (builds its BVH) on the first query: do that now, outside the timing.
    closest(o3c::Tensor(std::vector<float>{0.f, 0.f, 0.f}, {1, 3}, o3c::Float32), 0);
  }

  /// Packs points [begin, end) into a {n, 3} float32 tensor (done outside the timed loop).
  static open3d::core::Tensor batch(const std::vector<Eigen::Vector3d>& pts, std::size_t begin, std::size_t end) {
    std::vector<float> q;
    q.reserve(3 * (end - begin));
    for (std::size_t i = begin; i < end; ++i) q.insert(q.end(), {float(pts[i].x()), float(pts[i].y()), float(pts[i].z())});
    return open3d::core::Tensor(q, {int64_t(end - begin), 3}, open3d::core::Float32);
  }

  /// Closest points of a batch (nthreads 0 = all cores); returns the {n, 3} "points" tensor.
  open3d::core::Tensor closest(const open3d::core::Tensor& queries, int nthreads) {
    return scene_.ComputeClosestPoints(queries, nthreads).at("points");
  }

  /// Closest points as double vectors (for the accuracy table).
  std::vector<Eigen::Vector3d> closest(const std::vector<Eigen::Vector3d>& pts) {
    const open3d::core::Tensor r = closest(batch(pts, 0, pts.size()), 0).Contiguous();
    const float* d = r.GetDataPtr<float>();
    std::vector<Eigen::Vector3d> out;
    for (std::size_t i = 0; i < pts.size(); ++i) out.emplace_back(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    return out;
  }

 private:
  open3d::t::geometry::RaycastingScene scene_;
};

}  // namespace strata::bench
