// The shell's fibre directions (a smoothed vertex normal field) and where the lift above the
// shell starts (docs/smooth-shell.md, "Fibres" and "Above the shell").
#include <algorithm>
#include <cmath>
#include <limits>

#include "smooth_shell_detail.hpp"

namespace strata::smooth_detail {

std::vector<Vec3> smoothed_normals(const TriangleMesh& mesh, const std::vector<Vec3>& normals, double radius) {
  const std::size_t nv = mesh.vertices.size();
  // Each undirected edge once.
  std::vector<std::pair<int, int>> edges;
  edges.reserve(3 * mesh.faces.size());
  for (const auto& t : mesh.faces)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::minmax(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  double mean = 0;
  for (const auto& [a, b] : edges) mean += (mesh.vertices[static_cast<std::size_t>(a)] - mesh.vertices[static_cast<std::size_t>(b)]).norm();
  mean /= std::max<std::size_t>(1, edges.size());
  const int rounds = mean > 0 ? static_cast<int>(std::min<double>(kMaxSmoothingRounds, std::ceil(std::pow(radius / mean, 2)))) : 0;
  std::vector<Vec3> n = normals, sum(nv);
  for (int r = 0; r < rounds; ++r) {
    sum = n;
    for (const auto& [a, b] : edges) {
      sum[static_cast<std::size_t>(a)] += n[static_cast<std::size_t>(b)];
      sum[static_cast<std::size_t>(b)] += n[static_cast<std::size_t>(a)];
    }
    for (std::size_t v = 0; v < nv; ++v) {
      const double len = sum[v].norm();
      // Opposite normals can cancel on a sliver: the vertex keeps its direction then.
      if (len > 1e-9) n[v] = sum[v] / len;
    }
  }
  return n;
}

std::vector<double> far_starts(const TriangleMesh& mesh, const std::vector<double>& face_thickness) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double global = kInf;
  for (double t : face_thickness)
    if (t > 0) global = std::min(global, t);
  if (!(global < kInf)) global = 0;
  // tau_k: within it, the far lift is the shell's own lift, which is inverted on every face
  // around vertex k (so sum b_k tau_k <= face_thickness(face) on each of them).
  std::vector<double> start(mesh.vertices.size(), kInf);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    if (face_thickness[f] > 0)
      for (int v : mesh.faces[f]) start[static_cast<std::size_t>(v)] = std::min(start[static_cast<std::size_t>(v)], face_thickness[f]);
  for (double& t : start)
    if (t == kInf) t = global;  // only degenerate or folded faces around it: the global thickness
  return start;
}

}  // namespace strata::smooth_detail
