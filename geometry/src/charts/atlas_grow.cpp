// Growing the atlas's charts: geodesic disks of faces from seed faces, limited by a normal cone
// and a radius, kept topological disks face by face (docs/mesh-charts.md, "Atlas").
#include "atlas_grow.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <unordered_set>

#include <tbb/enumerable_thread_specific.h>

#include "internal/edge_sides.hpp"

namespace strata::detail {

std::vector<std::array<int, 3>> manifold_neighbours(const TriangleMesh& mesh) {
  std::vector<std::array<int, 3>> out(mesh.faces.size(), {-1, -1, -1});
  const std::vector<EdgeSide> sides = sorted_edge_sides(mesh.faces);
  for_each_edge(sides, [&](std::size_t i, std::size_t j) {
    if (j - i != 2 || sides[i].lo == sides[i].hi || sides[i].face == sides[i + 1].face) return true;
    if (sides[i].forward(mesh.faces) == sides[i + 1].forward(mesh.faces)) return true;  // misoriented
    out[sides[i].face][sides[i].slot] = sides[i + 1].face;
    out[sides[i + 1].face][sides[i + 1].slot] = sides[i].face;
    return true;
  });
  return out;
}

namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (std::uint64_t{lo} << 32) | hi;
}

// Everything growth needs about the mesh, computed once.
struct MeshTables {
  std::vector<std::array<int, 3>> neighbours;
  std::vector<Vec3> face_normal;   // unit; zero for a degenerate face
  std::vector<Vec3> centroid;
  std::vector<Vec3> vertex_normal; // unit angle-weighted; zero where undefined
  std::vector<int> ring_start, ring;  // CSR: faces around each vertex
  double diagonal = 0;

  explicit MeshTables(const TriangleMesh& mesh) : neighbours(manifold_neighbours(mesh)) {
    const std::size_t nf = mesh.faces.size(), nv = mesh.vertices.size();
    face_normal.resize(nf);
    centroid.resize(nf);
    vertex_normal.assign(nv, Vec3::Zero());
    ring_start.assign(nv + 1, 0);
    Box3 box;
    for (const Vec3& p : mesh.vertices) box.lo = box.lo.cwiseMin(p), box.hi = box.hi.cwiseMax(p);
    diagonal = box.diagonal();
    for (std::size_t f = 0; f < nf; ++f) {
      const auto& t = mesh.faces[f];
      const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
      const Vec3 n = (b - a).cross(c - a);
      const double len = n.norm();
      // Zero-area faces (area below 1e-14 of the squared longest edge, MeshChart's degeneracy rule) get no normal.
      const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
      face_normal[f] = (len > 2e-14 * longest && len > 0) ? Vec3(n / len) : Vec3::Zero();
      centroid[f] = (a + b + c) / 3;
      for (int k = 0; k < 3; ++k) {
        ++ring_start[t[k] + 1];
        if (face_normal[f].isZero()) continue;
        const Vec3 e1 = mesh.vertices[t[(k + 1) % 3]] - mesh.vertices[t[k]];
        const Vec3 e2 = mesh.vertices[t[(k + 2) % 3]] - mesh.vertices[t[k]];
        const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
        vertex_normal[t[k]] += angle * face_normal[f];
      }
    }
    for (Vec3& n : vertex_normal)
      if (n.norm() > 0) n.normalize();
    for (std::size_t v = 0; v < nv; ++v) ring_start[v + 1] += ring_start[v];
    ring.resize(ring_start[nv]);
    std::vector<int> fill(ring_start.begin(), ring_start.end() - 1);
    for (std::size_t f = 0; f < nf; ++f)
      for (int v : mesh.faces[f]) ring[fill[v]++] = static_cast<int>(f);
  }

  bool degenerate(int f) const { return face_normal[f].isZero(); }
};

// One chart's growth state; the per-face and per-vertex arrays are shared between charts and
// reset through the lists of what was touched, so a chart costs its own size, not the mesh's.
class Grower {
 public:
  Grower(const TriangleMesh& mesh, const MeshTables& tables, const AtlasOptions& o)
      : mesh_(mesh), t_(tables), in_chart_(mesh.faces.size(), 0), rejected_(mesh.faces.size(), 0),
        best_(mesh.faces.size(), kInf), vertex_count_(mesh.vertices.size(), 0),
        cos_cone_(std::cos(o.cone_degrees * std::numbers::pi / 180)), full_radius_(o.radius * tables.diagonal),
        core_fraction_(o.core_fraction) {}

  // The chart from `seed`, its radius (and core and free radius with it) scaled by `scale`.
  GrownChart grow(int seed, double scale) {
    radius_ = scale * full_radius_;
    core_radius_ = core_fraction_ * radius_;
    free_radius_ = 0.1 * radius_;
    GrownChart chart;
    chart.seed = seed;
    Vec3 ref = Vec3::Zero();
    for (int v : mesh_.faces[seed]) ref += t_.vertex_normal[v];
    ref_ = ref.norm() > 0 ? Vec3(ref.normalized()) : t_.face_normal[seed];
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    touch(seed, 0.0);
    queue.emplace(0.0, seed);
    while (!queue.empty()) {
      const auto [d, f] = queue.top();
      queue.pop();
      if (in_chart_[f] || rejected_[f] || d > best_[f]) continue;
      // The cone applies beyond a small free radius, so that a seed on a sharp spike or crease still
      // gets a neighbourhood (the parameterisation stays bijective; only distortion grows there).
      const bool outside_cone = d > free_radius_ && t_.face_normal[f].dot(ref_) < cos_cone_;
      if (f != seed && (t_.degenerate(f) || outside_cone || d > radius_)) {
        rejected_[f] = 1;  // permanent: neither the cone nor the distance changes
        continue;
      }
      if (!keeps_disk(f)) {
        waiting_.push_back(f);  // may fit once a neighbour has joined
        continue;
      }
      add(f, d, chart);
      for (int k = 0; k < 3; ++k) {
        const int g = t_.neighbours[f][k];
        if (g < 0 || in_chart_[g] || rejected_[g]) continue;
        const double nd = d + (t_.centroid[f] - t_.centroid[g]).norm();
        if (nd < best_[g]) touch(g, nd);
        queue.emplace(best_[g], g);  // again even if not shorter: the disk rule may pass now
      }
    }
    mark_core(chart);
    reset();
    return chart;
  }

 private:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // Adding f keeps the chart a topological disk iff f meets it in one or two of its edges (through
  // manifold neighbours) and nowhere else: one edge with the opposite vertex outside the chart,
  // or two edges. Any other contact (a vertex, three edges, an edge reached through a
  // non-manifold or misoriented edge) would pinch the disk or close it.
  bool keeps_disk(int f) const {
    if (faces_ == 0) return true;
    const auto& t = mesh_.faces[f];
    int shared = 0, shared_slot = -1;
    for (int k = 0; k < 3; ++k) {
      const int g = t_.neighbours[f][k];
      const bool across = g >= 0 && in_chart_[g];
      if (across) ++shared, shared_slot = k;
      else if (edges_.count(edge_key(t[k], t[(k + 1) % 3]))) return false;
    }
    if (shared == 1) return vertex_count_[t[(shared_slot + 2) % 3]] == 0;
    return shared == 2;
  }

  void add(int f, double d, GrownChart& chart) {
    in_chart_[f] = 1;
    ++faces_;
    added_.push_back(f);
    const auto& t = mesh_.faces[f];
    for (int k = 0; k < 3; ++k) {
      if (vertex_count_[t[k]]++ == 0) vertices_.push_back(t[k]);
      edges_.insert(edge_key(t[k], t[(k + 1) % 3]));
    }
    chart.faces.push_back(f);
    chart.distance.push_back(d);
  }

  void touch(int f, double d) {
    if (best_[f] == kInf) touched_.push_back(f);
    best_[f] = d;
  }

  // Core faces: near the seed, and every face around each of their corners is in the chart, so a
  // point of a core face has a full neighbourhood in the chart.
  void mark_core(GrownChart& chart) const {
    chart.core.assign(chart.faces.size(), 0);
    for (std::size_t i = 0; i < chart.faces.size(); ++i) {
      if (chart.distance[i] > core_radius_) continue;
      bool inside = true;
      for (int v : mesh_.faces[chart.faces[i]])
        for (int r = t_.ring_start[v]; inside && r < t_.ring_start[v + 1]; ++r)
          inside = in_chart_[t_.ring[r]] != 0;
      chart.core[i] = inside;
    }
  }

  void reset() {
    for (int f : added_) in_chart_[f] = 0;
    for (int f : touched_) best_[f] = kInf, rejected_[f] = 0;
    for (int v : vertices_) vertex_count_[v] = 0;
    added_.clear(), touched_.clear(), vertices_.clear(), waiting_.clear(), edges_.clear();
    faces_ = 0;
  }

  const TriangleMesh& mesh_;
  const MeshTables& t_;
  std::vector<char> in_chart_, rejected_;
  std::vector<double> best_;
  std::vector<int> vertex_count_;
  std::vector<int> added_, touched_, vertices_, waiting_;
  std::unordered_set<std::uint64_t> edges_;
  std::size_t faces_ = 0;
  Vec3 ref_ = Vec3::Zero();
  double cos_cone_, full_radius_, core_fraction_;
  double radius_ = 0, core_radius_ = 0, free_radius_ = 0;
};

// Geodesic estimate (face-centroid paths through manifold neighbours) from each face to the
// nearest seed so far, updated by a Dijkstra from each new seed where it brings a face closer.
class SeedDistance {
 public:
  explicit SeedDistance(const MeshTables& t) : t_(t), d_(t.neighbours.size(), std::numeric_limits<double>::infinity()) {}

  void add_seed(int seed) {
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    d_[seed] = 0;
    queue.emplace(0.0, seed);
    while (!queue.empty()) {
      const auto [d, f] = queue.top();
      queue.pop();
      if (d > d_[f]) continue;
      for (int g : t_.neighbours[f]) {
        if (g < 0) continue;
        const double nd = d + (t_.centroid[f] - t_.centroid[g]).norm();
        if (nd < d_[g]) d_[g] = nd, queue.emplace(nd, g);
      }
    }
  }

  double operator[](int f) const { return d_[f]; }

 private:
  const MeshTables& t_;
  std::vector<double> d_;
};

}  // namespace

struct ChartGrowth::Impl {
  const TriangleMesh& mesh;
  AtlasOptions options;
  MeshTables tables;
  tbb::enumerable_thread_specific<Grower> growers;
  Impl(const TriangleMesh& m, const AtlasOptions& o)
      : mesh(m), options(o), tables(m), growers([this] { return Grower(mesh, tables, options); }) {}
};

ChartGrowth::ChartGrowth(const TriangleMesh& mesh, const AtlasOptions& options)
    : impl_(std::make_unique<Impl>(mesh, options)) {}
ChartGrowth::~ChartGrowth() = default;

bool ChartGrowth::degenerate(int face) const { return impl_->tables.degenerate(face); }

const std::vector<std::array<int, 3>>& ChartGrowth::neighbours() const { return impl_->tables.neighbours; }

std::pair<const int*, const int*> ChartGrowth::faces_around(int v) const {
  const MeshTables& t = impl_->tables;
  return {t.ring.data() + t.ring_start[v], t.ring.data() + t.ring_start[v + 1]};
}

GrownChart ChartGrowth::grow(int seed, double scale) const { return impl_->growers.local().grow(seed, scale); }

std::size_t ChartGrowth::cover(const std::vector<char>& todo, const std::function<void(GrownChart)>& take) const {
  const MeshTables& tables = impl_->tables;
  SeedDistance from_seeds(tables);
  const int n = static_cast<int>(impl_->mesh.faces.size());
  std::vector<char> covered(n, 0);
  for (int f = 0; f < n; ++f) covered[f] = !todo[f] || tables.degenerate(f);
  const double core_radius = impl_->options.core_fraction * impl_->options.radius * tables.diagonal;
  std::size_t charts = 0;
  // Farthest-point seeding: the next seed is the uncovered face farthest from every seed so far
  // (a face of a component not reached yet counts as infinitely far; ties: the lowest index), so
  // that cores tile the surface instead of piling up next to each other.
  int seed = static_cast<int>(std::find(covered.begin(), covered.end(), 0) - covered.begin());
  for (seed = seed < n ? seed : -1; seed >= 0;) {
    GrownChart chart = grow(seed, 1.0);
    covered[seed] = 1;
    for (std::size_t i = 0; i < chart.faces.size(); ++i)
      if (chart.distance[i] <= core_radius) covered[chart.faces[i]] = 1;
    take(std::move(chart));
    ++charts;
    from_seeds.add_seed(seed);
    seed = -1;
    double farthest = -1;
    for (int f = 0; f < n; ++f)
      if (!covered[f] && from_seeds[f] > farthest) farthest = from_seeds[f], seed = f;
  }
  return charts;
}

}  // namespace strata::detail
