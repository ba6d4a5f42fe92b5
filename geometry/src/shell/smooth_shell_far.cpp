// The smooth lift above the shell: where it starts (tau_k) and the smoothed normal field it
// follows (docs/smooth-shell.md, "Above the shell").
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "smooth_shell_detail.hpp"

namespace strata::smooth_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Vertex adjacency with edge lengths (CSR), each undirected edge listed from both ends.
struct Graph {
  std::vector<int> offset, to;
  std::vector<double> length;
};

Graph edge_graph(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::pair<int, int>> e;
  e.reserve(6 * mesh.faces.size());
  for (const auto& t : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      e.emplace_back(t[k], t[(k + 1) % 3]);
      e.emplace_back(t[(k + 1) % 3], t[k]);
    }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  Graph g;
  g.offset.assign(nv + 1, 0);
  for (const auto& [a, b] : e) ++g.offset[static_cast<std::size_t>(a) + 1];
  for (std::size_t v = 0; v < nv; ++v) g.offset[v + 1] += g.offset[v];
  g.to.resize(e.size());
  g.length.resize(e.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    g.to[k] = e[k].second;
    g.length[k] = (mesh.vertices[static_cast<std::size_t>(e[k].first)] - mesh.vertices[static_cast<std::size_t>(e[k].second)]).norm();
  }
  return g;
}

// Reusable Dijkstra state of one thread.
struct Scratch {
  std::vector<double> dist;
  std::vector<int> touched;
};

}  // namespace

FarField compute_far_field(const TriangleMesh& mesh, const std::vector<Vec3>& normals,
                           const std::vector<double>& face_thickness, double diagonal) {
  const std::size_t nv = mesh.vertices.size();
  FarField out;
  out.radius = kFarSmoothingRadius * diagonal;
  // tau_k: within it, the far lift is the shell's own lift, which is inverted on every face
  // around vertex k (so sum b_k tau_k <= face_thickness(face) on each of them).
  double global = kInf;
  for (double t : face_thickness)
    if (t > 0) global = std::min(global, t);
  if (!(global < kInf)) global = 0;
  out.start.assign(nv, kInf);
  std::vector<double> area(nv, 0.0);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& t = mesh.faces[f];
    const double a = 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    for (int v : t) {
      area[static_cast<std::size_t>(v)] += a / 3;
      if (face_thickness[f] > 0) out.start[static_cast<std::size_t>(v)] = std::min(out.start[static_cast<std::size_t>(v)], face_thickness[f]);
    }
  }
  for (double& t : out.start)
    if (t == kInf) t = global;  // only degenerate or folded faces around it: the global thickness

  const Graph g = edge_graph(mesh);
  const double r = out.radius;
  out.normals.assign(nv, Vec3::Zero());
  tbb::enumerable_thread_specific<Scratch> scratch([nv] { return Scratch{std::vector<double>(nv, kInf), {}}; });
  tbb::parallel_for(std::size_t{0}, nv, [&](std::size_t s) {
    if (!(normals[s].squaredNorm() > 0)) return;  // unused vertex
    Scratch& w = scratch.local();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    w.dist[s] = 0;
    w.touched.push_back(static_cast<int>(s));
    heap.emplace(0.0, static_cast<int>(s));
    Vec3 sum = Vec3::Zero();
    double weight = 0;
    int settled = 0;
    while (!heap.empty() && settled < kFarMaxVertices) {
      const auto [d, v] = heap.top();
      heap.pop();
      const std::size_t vi = static_cast<std::size_t>(v);
      if (d > w.dist[vi]) continue;  // stale entry
      ++settled;
      const double x = d / r, fall = (1 - x * x) * (1 - x * x);
      sum += area[vi] * fall * normals[vi];
      weight += area[vi] * fall;
      for (int k = g.offset[vi]; k < g.offset[vi + 1]; ++k) {
        const double nd = d + g.length[static_cast<std::size_t>(k)];
        const std::size_t u = static_cast<std::size_t>(g.to[static_cast<std::size_t>(k)]);
        if (nd < r && nd < w.dist[u]) {
          if (w.dist[u] == kInf) w.touched.push_back(static_cast<int>(u));
          w.dist[u] = nd;
          heap.emplace(nd, static_cast<int>(u));
        }
      }
    }
    for (int v : w.touched) w.dist[static_cast<std::size_t>(v)] = kInf;
    w.touched.clear();
    const double len = sum.norm();
    // Opposite normals can cancel on a sliver thinner than the disk: keep the vertex's own.
    out.normals[s] = len > 1e-3 * weight ? Vec3(sum / len) : normals[s];
  });
  return out;
}

}  // namespace strata::smooth_detail
