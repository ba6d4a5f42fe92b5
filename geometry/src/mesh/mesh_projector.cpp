// MeshProjector: exact closest point. A face near p (a grid guess or the previous result)
// gives an upper bound; the best-first search of the distance tree (Embree-built, oriented
// float boxes rounded outward) yields every face that could be closer; each is
// evaluated in double precision; ties (within tie_tol) go to the smallest face index.
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "internal/mesh_projector_impl.hpp"
#include "strata/geometry/error.hpp"

namespace strata {

namespace {

// Position of p in the box (clamped to it) as a 63-bit Morton code: 21 bits per axis, interleaved.
std::uint64_t morton_key(const Vec3& p, const Box3& box) {
  constexpr double kCells = double(1 << 21) - 1;
  auto spread = [](std::uint64_t x) {  // bit k of x moves to bit 3 k
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::uint64_t key = 0;
  for (int k = 0; k < 3; ++k) {
    const double extent = std::max(box.hi[k] - box.lo[k], 1e-300);
    const double t = std::clamp((p[k] - box.lo[k]) / extent * kCells, 0.0, kCells);
    key |= spread(static_cast<std::uint64_t>(t)) << k;
  }
  return key;
}

// Beyond kMaxCoordinate squared distances overflow to infinity and every face ties.
bool valid_point(const Vec3& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() <= kMaxCoordinate; }

void check_point(const Vec3& p) {
  if (!valid_point(p))
    throw Error("mesh projection: the query point has a coordinate that is not finite or above 1e18 in magnitude");
}

}  // namespace

MeshProjector::MeshProjector(TriangleMesh mesh) : impl_(std::make_unique<Impl>()) {
  MeshReport report = validate_mesh(mesh);  // throws for an empty mesh or bad indices
  *this = MeshProjector(std::move(mesh), std::move(report));
}

void MeshProjector::Impl::set_up(TriangleMesh input, MeshReport input_report) {
  static std::atomic<std::uint64_t> next_id{1};
  id = next_id++;
  report = std::move(input_report);
  mesh = std::move(input);
  rule = report.clean() ? SignRule::pseudo_normal : SignRule::winding_number;
  for (const auto& f : mesh.faces)
    for (int v : f) box.lo = box.lo.cwiseMin(mesh.vertices[v]), box.hi = box.hi.cwiseMax(mesh.vertices[v]);
  diag = box.diagonal();
  // Tolerances, the grid's cells and the tree's frames are fractions of the diagonal: a mesh whose
  // faces all collapse to one point has none (found by fuzzing: 0 / 0 cell counts in build_grid).
  require(diag > 0, "mesh has zero extent: every vertex its faces use is the same point; nothing to project onto");
  tie_tol = 1e-13 * diag;
}

MeshProjector::MeshProjector(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

MeshProjector::MeshProjector(TriangleMesh mesh, MeshReport report) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  m.set_up(std::move(mesh), std::move(report));
  const std::size_t nf = m.mesh.faces.size();
  {
    // The distance tree (built by Embree on the input order) fixes the internal face order.
    std::vector<std::array<Vec3, 3>> input(nf);
    for (std::size_t f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) input[f][k] = m.mesh.vertices[m.mesh.faces[f][k]];
    const double scale = m.diag + m.box.lo.cwiseAbs().cwiseMax(m.box.hi.cwiseAbs()).maxCoeff();
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device) throw Error("Embree: could not create a device (rtcNewDevice failed)");
    try {
      m.tree = detail::build_distance_tree(input, device, 1e-12 * scale, m.box.center());
    } catch (...) {
      rtcReleaseDevice(device);
      throw;
    }
    rtcReleaseDevice(device);
    m.orig_of = m.tree.order;
    m.int_of.resize(nf);
    m.faces.resize(nf);
    m.tri.resize(nf);
    for (std::size_t i = 0; i < nf; ++i) {
      m.int_of[m.orig_of[i]] = static_cast<int>(i);
      m.faces[i] = m.mesh.faces[m.orig_of[i]];
      m.tri[i] = input[m.orig_of[i]];
    }
  }
  const std::size_t nv = m.mesh.vertices.size();
  m.vf_start.assign(nv + 1, 0);
  for (const auto& f : m.faces)
    for (int v : f) ++m.vf_start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) m.vf_start[v + 1] += m.vf_start[v];
  m.vf_faces.resize(m.vf_start[nv]);
  std::vector<int> fill(m.vf_start.begin(), m.vf_start.end() - 1);
  for (std::size_t f = 0; f < nf; ++f)
    for (int v : m.faces[f]) m.vf_faces[fill[v]++] = static_cast<int>(f);
  m.build_sign();
  m.build_grid();
  m.build_side_labels();  // uses the search
  m.build_crossing_references();
}

MeshProjector::~MeshProjector() = default;
MeshProjector::MeshProjector(MeshProjector&&) noexcept = default;
MeshProjector& MeshProjector::operator=(MeshProjector&&) noexcept = default;

MeshPoint MeshProjector::Impl::query(const Vec3& p, const detail::Candidate& start) const {
  thread_local std::vector<detail::Candidate> near;
  near.clear();
  search(p, std::sqrt(start.d2), near);
  if (near.empty()) near.push_back(start);  // cannot happen: the start face is within U
  return choose(p, near);
}

MeshPoint MeshProjector::Impl::choose(const Vec3& p, const std::vector<detail::Candidate>& near) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : near) best = std::min(best, c.d2);
  const double limit = std::sqrt(best) + tie_tol;
  const detail::Candidate* chosen = nullptr;
  for (const auto& c : near)
    if (std::sqrt(c.d2) <= limit && (!chosen || orig_of[c.face] < orig_of[chosen->face])) chosen = &c;
  // Every candidate's distance is finite (closest_point_triangle.hpp); a NaN would leave none chosen.
  if (!chosen) throw Error("mesh projection: no face gave a finite distance (internal error; please report the mesh)");
  // Ties: distinct foot points at the minimal distance (faces sharing the chosen point do not count).
  int ties = 1;
  thread_local std::vector<Vec3> points;
  points.clear();
  points.push_back(chosen->tp.point);
  for (const auto& c : near) {
    if (std::sqrt(c.d2) > limit) continue;
    bool seen = false;
    for (const auto& q : points) seen = seen || (q - c.tp.point).norm() <= 1e3 * tie_tol;
    if (!seen) points.push_back(c.tp.point), ++ties;
  }
  return finish(p, *chosen, ties);
}

MeshPoint MeshProjector::Impl::finish(const Vec3& p, const detail::Candidate& c, int ties) const {
  MeshPoint r;
  r.point = c.tp.point;
  r.face = orig_of[c.face];
  r.barycentric = c.tp.bary;
  r.ties = ties;
  const double d = std::sqrt(c.d2);
  const Vec3 pn = pseudo_normal(c);
  bool inside;
  if (rule == SignRule::pseudo_normal) {
    inside = (p - r.point).dot(pn) < 0;
  } else {
    inside = inside_by_winding(p, c, pn);
  }
  if (d > 0) {
    r.signed_distance = inside ? -d : d;
    r.normal = (p - r.point) / r.signed_distance;
  } else {
    r.signed_distance = 0;
    r.normal = pn;
  }
  return r;
}

MeshPoint MeshProjector::closest(const Vec3& p) const {
  check_point(p);
  return impl_->query(p, impl_->evaluate(p, impl_->grid_guess(p)));  // grid stores internal indices
}

MeshPoint MeshProjector::closest_near(const Vec3& p, const MeshPoint& previous) const {
  check_point(p);
  const int f = previous.face;
  if (f < 0 || f >= static_cast<int>(impl_->mesh.faces.size())) return closest(p);
  return impl_->coherent(p, previous);
}

std::vector<MeshPoint> MeshProjector::closest_all(const std::vector<Vec3>& points) const {
  std::vector<MeshPoint> out(points.size());
  closest_each(points, [&](std::size_t i, const MeshPoint& m) { out[i] = m; });
  return out;
}

void MeshProjector::closest_each(std::span<const Vec3> points,
                                 const std::function<void(std::size_t, const MeshPoint&)>& sink) const {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!valid_point(points[i]))
      throw Error("mesh projection: point " + std::to_string(i) +
                  " has a coordinate that is not finite or above 1e18 in magnitude");
  // Large batches run in Morton order of the points' positions in the mesh's box, so that
  // consecutive queries of a thread reuse the tree nodes and faces the previous one brought into
  // cache (832k faces, 32768 random points near the surface: 2.5 -> 1.65 us per point); results are
  // written in input order and each is closest()'s, so the order changes nothing but the time.
  // Below ~4096 points the points are too sparse to share much and sorting costs more than it saves.
  constexpr std::size_t kSortFrom = 4096;
  auto run = [&](auto&& index) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        const std::size_t i = index(k);
        sink(i, closest(points[i]));
      }
    });
  };
  if (points.size() < kSortFrom) {
    run([](std::size_t k) { return k; });
    return;
  }
  const Box3& box = impl_->box;
  std::vector<std::pair<std::uint64_t, std::size_t>> order(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 1024), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) order[i] = {morton_key(points[i], box), i};
  });
  tbb::parallel_sort(order.begin(), order.end());
  run([&](std::size_t k) { return order[k].second; });
}

double MeshProjector::winding_number(const Vec3& p) const {
  check_point(p);
  return impl_->winding_number(p);
}

SignRule MeshProjector::sign_rule() const { return impl_->rule; }
const MeshReport& MeshProjector::report() const { return impl_->report; }
const TriangleMesh& MeshProjector::mesh() const { return impl_->mesh; }
Box3 MeshProjector::bounds() const { return impl_->box; }

}  // namespace strata
