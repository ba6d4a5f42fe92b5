#pragma once
// CGAL's AABB tree closest point on a Surface_mesh (Epick), as the CGAL manual shows
// it: AABB_face_graph_triangle_primitive, accelerate_distance_queries(). Also the
// Surface_mesh <-> strata::TriangleMesh conversion and Loop refinement of the big meshes.
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Subdivision_method_3/subdivision_methods_3.h>
#include <CGAL/Surface_mesh.h>

#include "strata/geometry/mesh.hpp"

namespace strata::bench {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

/// Copies a strata mesh into a CGAL Surface_mesh (same vertex and face order).
inline SurfaceMesh to_surface_mesh(const TriangleMesh& m) {
  SurfaceMesh sm;
  for (const auto& v : m.vertices) sm.add_vertex(Point3(v.x(), v.y(), v.z()));
  for (const auto& f : m.faces)
    sm.add_face(SurfaceMesh::Vertex_index(f[0]), SurfaceMesh::Vertex_index(f[1]), SurfaceMesh::Vertex_index(f[2]));
  return sm;
}

/// Copies a (garbage-free) Surface_mesh back into a strata mesh.
inline TriangleMesh to_triangle_mesh(const SurfaceMesh& sm) {
  TriangleMesh m;
  for (auto v : sm.vertices()) {
    const Point3& p = sm.point(v);
    m.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = int(v.idx());
    m.faces.push_back(t);
  }
  return m;
}

/// `steps` rounds of Loop subdivision (each multiplies the triangle count by 4).
inline TriangleMesh loop_refine(const TriangleMesh& m, int steps) {
  SurfaceMesh sm = to_surface_mesh(m);
  CGAL::Subdivision_method_3::Loop_subdivision(sm, CGAL::parameters::number_of_iterations(steps));
  return to_triangle_mesh(sm);
}

class CgalAabb {
 public:
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<SurfaceMesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

  /// Builds the tree and its distance-query acceleration eagerly (queries are then const).
  explicit CgalAabb(const TriangleMesh& m) : mesh_(to_surface_mesh(m)), tree_(faces(mesh_).first, faces(mesh_).second, mesh_) {
    tree_.build();
    tree_.accelerate_distance_queries();
  }

  /// Closest point and its face index.
  std::pair<Eigen::Vector3d, int> closest(const Eigen::Vector3d& p) const {
    const auto r = tree_.closest_point_and_primitive(Point3(p.x(), p.y(), p.z()));
    return {Eigen::Vector3d(r.first.x(), r.first.y(), r.first.z()), int(r.second.idx())};
  }
  /// Closest point searched from a hint (CGAL's own warm start for coherent queries).
  Eigen::Vector3d closest(const Eigen::Vector3d& p, const Eigen::Vector3d& hint) const {
    const Point3 r = tree_.closest_point(Point3(p.x(), p.y(), p.z()), Point3(hint.x(), hint.y(), hint.z()));
    return {r.x(), r.y(), r.z()};
  }

 private:
  SurfaceMesh mesh_;
  Tree tree_;
};

}  // namespace strata::bench
