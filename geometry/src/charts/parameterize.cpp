// Disk parameterisation chart (CGAL Surface_mesh_parameterization) for closed genus-0 meshes
// (cut to a disk along a shortest edge path, CGAL::Seam_mesh) and for topological disks.
// Fixed-border convex maps (Tutte-type: mean-value coordinates, then uniform barycentric
// weights) onto a circle are bijective in exact arithmetic (Floater 2003); the result is still
// checked in double precision, because strongly protruding meshes squeeze triangles to zero.
#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Barycentric_mapping_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Circular_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <CGAL/boost/graph/Seam_mesh.h>

#include <Eigen/Geometry>
#include <Eigen/SparseLU>
#include <functional>
#include <queue>
#include <unordered_map>

#include "strata/geometry/error.hpp"
#include "charts/disk_maps.hpp"
#include "strata/geometry/mesh_chart.hpp"

namespace strata {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using SM = CGAL::Surface_mesh<Kernel::Point_3>;
using SM_vd = boost::graph_traits<SM>::vertex_descriptor;
using SM_hd = boost::graph_traits<SM>::halfedge_descriptor;
using SM_ed = boost::graph_traits<SM>::edge_descriptor;
using SeamEdgeMap = SM::Property_map<SM_ed, bool>;
using SeamVertexMap = SM::Property_map<SM_vd, bool>;
using UvMap = SM::Property_map<SM_hd, Kernel::Point_2>;
using SeamMesh = CGAL::Seam_mesh<SM, SeamEdgeMap, SeamVertexMap>;
using Seam_hd = boost::graph_traits<SeamMesh>::halfedge_descriptor;
namespace SMP = CGAL::Surface_mesh_parameterization;

}  // namespace
}  // namespace strata

// CGAL 5.5's LSCM, fixed-border and two-vertex parameterizers each start by collecting the
// border's connected component with PMP::connected_component, which marks the faces it has
// seen in a std::set (a node allocation and a tree search per face: ~9% of an atlas build, three
// calls per chart). This is the same depth-first traversal, face for face in the same order (so
// the vertex set the parameterizers fill, and everything computed from it, is the same), with
// the faces marked in a vector. Specialised for exactly the Seam_mesh and output iterator of
// this file's parameterizers; any other use gets CGAL's.
namespace CGAL::Polygon_mesh_processing {
using StrataComponentFiller = boost::iterators::function_output_iterator<
    CGAL::Surface_mesh_parameterization::internal::Containers_filler<strata::SeamMesh>>;

template <>
StrataComponentFiller connected_component<strata::SeamMesh, StrataComponentFiller, parameters::Default_named_parameters>(
    boost::graph_traits<strata::SeamMesh>::face_descriptor seed_face, const strata::SeamMesh& pmesh,
    StrataComponentFiller out, const parameters::Default_named_parameters&) {
  using face_descriptor = boost::graph_traits<strata::SeamMesh>::face_descriptor;
  using halfedge_descriptor = boost::graph_traits<strata::SeamMesh>::halfedge_descriptor;
  std::vector<char> already_processed(pmesh.mesh().num_faces(), 0);
  std::vector<face_descriptor> stack;
  stack.push_back(seed_face);
  while (!stack.empty()) {
    seed_face = stack.back();
    stack.pop_back();
    char& seen = already_processed[static_cast<std::size_t>(seed_face)];
    if (seen) continue;
    seen = 1;
    *out++ = seed_face;
    for (halfedge_descriptor hd : halfedges_around_face(halfedge(seed_face, pmesh), pmesh)) {
      // No edge is constrained (CGAL's default No_constraint map).
      const face_descriptor neighbor = face(opposite(hd, pmesh), pmesh);
      if (neighbor != boost::graph_traits<strata::SeamMesh>::null_face()) stack.push_back(neighbor);
    }
  }
  return out;
}
}  // namespace CGAL::Polygon_mesh_processing

namespace strata {
namespace {

// A direct sparse solver: the default iterative one (BiCGSTAB) leaves residuals that flip
// the tiny triangles of protrusions.
using SparseLU = Eigen::SparseLU<CGAL::Eigen_sparse_matrix<double>::EigenType, Eigen::COLAMDOrdering<int>>;

// CGAL 5.5's fixed-border parameterizers solve A x_u = b_u and A x_v = b_v with two calls of
// linear_solver(A, b, x, D), and Eigen_solver_traits factorizes A in each. The factorization is
// most of the parameterisation's time (832k faces: 22 -> 16 s with one), so it is kept for the
// next call with the same matrix. A traits object lives for one parameterize() call (run() makes
// a fresh parameterizer), whose A does not change between the two calls; solutions are the same
// bit for bit.
class Solver : public CGAL::Eigen_solver_traits<SparseLU> {
 public:
  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D) {
    if (factored_ != &A) {
      solver().compute(A.eigen_object());
      if (solver().info() != Eigen::Success) return false;
      factored_ = &A;
    }
    D = 1;  // CGAL's convention: the solution is X / D
    X = solver().solve(B.eigen_object());
    return solver().info() == Eigen::Success;
  }

 private:
  const Matrix* factored_ = nullptr;
};
using Border = SMP::Circular_border_arc_length_parameterizer_3<SeamMesh>;
using MeanValue = SMP::Mean_value_coordinates_parameterizer_3<SeamMesh, Border, Solver>;
using Tutte = SMP::Barycentric_mapping_parameterizer_3<SeamMesh, Border, Solver>;
using Lscm = SMP::LSCM_parameterizer_3<SeamMesh>;  // free border, two pinned vertices

// Shortest edge path between the two extreme vertices along the longest box axis (Dijkstra).
// On a closed genus-0 surface cutting along any simple path leaves a disk.
std::vector<int> seam_path(const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.vertices.size());
  std::vector<std::vector<std::pair<int, double>>> adj(n);
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      const int a = f[k], b = f[(k + 1) % 3];
      adj[a].emplace_back(b, (mesh.vertices[a] - mesh.vertices[b]).norm());
    }
  Box3 box;
  for (const Vec3& p : mesh.vertices) {
    box.lo = box.lo.cwiseMin(p);
    box.hi = box.hi.cwiseMax(p);
  }
  int axis;
  (box.hi - box.lo).maxCoeff(&axis);
  int s = 0, t = 0;
  for (int i = 0; i < n; ++i) {
    if (mesh.vertices[i][axis] < mesh.vertices[s][axis]) s = i;
    if (mesh.vertices[i][axis] > mesh.vertices[t][axis]) t = i;
  }
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<int> prev(n, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[s] = 0;
  queue.emplace(0, s);
  while (!queue.empty()) {
    auto [d, a] = queue.top();
    queue.pop();
    if (d > dist[a]) continue;
    if (a == t) break;
    for (auto [b, w] : adj[a])
      if (d + w < dist[b]) {
        dist[b] = d + w;
        prev[b] = a;
        queue.emplace(dist[b], b);
      }
  }
  std::vector<int> path;
  if (prev[t] < 0) return path;
  for (int v = t; v != -1; v = prev[v]) path.push_back(v);
  return path;
}

template <class Parameterizer>
std::string run(SeamMesh& seam_mesh, SM& sm, const TriangleMesh& mesh, std::vector<std::array<Vec2, 3>>& uv) {
  UvMap uv_map = sm.add_property_map<SM_hd, Kernel::Point_2>("h:uv").first;
  const Seam_hd border = CGAL::Polygon_mesh_processing::longest_border(seam_mesh).first;
  // What SMP::parameterize() does, without its first step: it finds the border's connected
  // component (PMP::connected_component, a std::set of faces: ~1.5 s on 832k faces) only to number
  // that component's vertices. The mesh is one component (parameterization_chart checks it), and
  // CGAL then numbers every vertex in vertices() order, as here.
  auto vertex_index = get(CGAL::dynamic_vertex_property_t<int>(), seam_mesh);
  int next = 0;
  for (const auto v : vertices(seam_mesh)) put(vertex_index, v, next++);
  auto parameterized = get(CGAL::dynamic_vertex_property_t<bool>(), seam_mesh);
  Parameterizer parameterizer;
  const SMP::Error_code err = parameterizer.parameterize(seam_mesh, border, uv_map, vertex_index, parameterized);
  if (err != SMP::OK) {
    sm.remove_property_map(uv_map);
    return SMP::get_error_message(err);
  }
  uv.assign(mesh.faces.size(), {});
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    SM_hd h = sm.halfedge(SM::Face_index(static_cast<SM::size_type>(f)));
    for (int i = 0; i < 3; ++i, h = sm.next(h)) {
      const int vertex = static_cast<int>(sm.target(h));
      const auto vd = target(Seam_hd(h), seam_mesh);  // the seam-mesh vertex on this side of the cut
      const Kernel::Point_2 p = get(uv_map, SM_hd(vd));
      for (int k = 0; k < 3; ++k)
        if (mesh.faces[f][k] == vertex) uv[f][k] = Vec2(p.x(), p.y());
    }
  }
  sm.remove_property_map(uv_map);
  return {};
}

}  // namespace

ChartAttempt conformal_disk_chart(const TriangleMesh& disk) {
  ChartAttempt out;
  SM sm;
  for (const Vec3& p : disk.vertices) sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (const auto& f : disk.faces)
    if (sm.add_face(SM_vd(f[0]), SM_vd(f[1]), SM_vd(f[2])) == SM::null_face()) {
      out.reason = "not an oriented manifold disk (CGAL could not add a face)";
      return out;
    }
  SeamEdgeMap seam_edges = sm.add_property_map<SM_ed, bool>("e:on_seam", false).first;
  SeamVertexMap seam_vertices = sm.add_property_map<SM_vd, bool>("v:on_seam", false).first;
  SeamMesh seam_mesh(sm, seam_edges, seam_vertices);  // no seam: the disk's own border
  const std::string why = run<Lscm>(seam_mesh, sm, disk, out.corner_uv);
  if (!why.empty()) {
    out.corner_uv.clear();
    out.reason = "LSCM: " + why;
    return out;
  }
  // Scaled uniformly (angles kept) into [0, 1]^2, the longer side spanning it.
  Eigen::AlignedBox2d box;
  for (const auto& t : out.corner_uv)
    for (const Vec2& q : t) box.extend(q);
  const double span = box.sizes().maxCoeff();
  if (!(span > 0) || !std::isfinite(span)) {
    out.corner_uv.clear();
    out.reason = "LSCM: the map collapsed";
    return out;
  }
  for (auto& t : out.corner_uv)
    for (Vec2& q : t) q = (q - box.min()) / span;
  out.domain = ChartDomain{};
  out.ok = true;  // not checked here: MeshChart's constructor checks it (once)
  return out;
}

ChartAttempt parameterization_chart(const TriangleMesh& mesh, const MeshReport& report) {
  ChartAttempt out;
  if (!report.manifold()) {
    out.reason = "mesh is not manifold (" + std::to_string(report.non_manifold_edges) + " non-manifold edges, " +
                 std::to_string(report.non_manifold_vertices) + " non-manifold vertices)";
    return out;
  }
  if (report.components != 1) {
    out.reason = "mesh has " + std::to_string(report.components) + " connected components";
    return out;
  }
  if (report.degenerate_faces > 0) {
    out.reason = "mesh has " + std::to_string(report.degenerate_faces) + " degenerate faces";
    return out;
  }
  SM sm;
  for (const Vec3& p : mesh.vertices) sm.add_vertex(Kernel::Point_3(p.x(), p.y(), p.z()));
  for (const auto& f : mesh.faces) {
    if (sm.add_face(SM_vd(f[0]), SM_vd(f[1]), SM_vd(f[2])) == SM::null_face()) {
      out.reason = "mesh is not an oriented manifold (CGAL could not add a face)";
      return out;
    }
  }
  // Topology from the half-edge structure: genus-0 closed, or a disk (one border, Euler characteristic 1).
  std::size_t border_cycles = 0;
  {
    std::vector<bool> seen(sm.number_of_halfedges(), false);
    for (SM_hd h : sm.halfedges())
      if (sm.is_border(h) && !seen[h.idx()]) {
        ++border_cycles;
        for (SM_hd g = h; !seen[g.idx()]; g = sm.next(g)) seen[g.idx()] = true;
      }
  }
  const long chi = static_cast<long>(sm.number_of_vertices()) - static_cast<long>(sm.number_of_edges()) +
                   static_cast<long>(sm.number_of_faces());
  // chi = 2 - 2 genus - borders
  const long genus2 = 2 - chi - static_cast<long>(border_cycles);
  if (genus2 != 0) {
    out.reason = "genus " + std::to_string(genus2 / 2) + " mesh";
    return out;
  }
  if (border_cycles > 1) {
    out.reason = "open mesh with " + std::to_string(border_cycles) + " borders";
    return out;
  }

  SeamEdgeMap seam_edges = sm.add_property_map<SM_ed, bool>("e:on_seam", false).first;
  SeamVertexMap seam_vertices = sm.add_property_map<SM_vd, bool>("v:on_seam", false).first;
  SeamMesh seam_mesh(sm, seam_edges, seam_vertices);
  if (border_cycles == 0) {
    const std::vector<int> path = seam_path(mesh);
    if (path.size() < 2) {
      out.reason = "no seam path found to cut the mesh to a disk";
      return out;
    }
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      seam_mesh.add_seam(SM_vd(path[i]), SM_vd(path[i + 1]));
  }

  ChartDomain domain;  // [0, 1]^2; the circle border is centred at (0.5, 0.5) with radius 0.5
  // A map's chart if it passes the check (kept, so that it is checked once), else why not.
  const auto bijective = [&](std::string why) {
    if (!why.empty()) return why;
    ChartCheck c;
    out.chart = MeshChart::if_bijective(out.corner_uv, domain, c);
    if (!out.chart) return c.summary();
    out.ok = true;
    out.domain = domain;
    return std::string();
  };
  const std::string why_mv = bijective(run<MeanValue>(seam_mesh, sm, mesh, out.corner_uv));
  if (out.ok) return out;
  const std::string why_tutte = bijective(run<Tutte>(seam_mesh, sm, mesh, out.corner_uv));
  if (out.ok) return out;
  out.corner_uv.clear();
  out.reason = "disk parameterisation failed in double precision (mean-value: " + why_mv +
               "; Tutte: " + why_tutte + ")";
  return out;
}

}  // namespace strata
