// MeshProjector: exact closest point. A descent over faces sharing the closest feature
// gives a tight upper bound (from a grid guess or the previous result); Embree's
// rtcPointQuery with that radius proposes every face that could be closer; each is
// evaluated in double precision; ties (within tie_tol) go to the smallest face index.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "internal/mesh_projector_impl.hpp"
#include "strata/geometry/error.hpp"

namespace strata {

namespace {

void check_point(const Vec3& p) {
  if (!p.allFinite()) throw Error("mesh projection: the query point has a non-finite coordinate");
}

}  // namespace

MeshProjector::MeshProjector(TriangleMesh mesh) : impl_(std::make_unique<Impl>()) {
  auto& m = *impl_;
  static std::atomic<std::uint64_t> next_id{1};
  m.id = next_id++;
  m.report = validate_mesh(mesh);  // throws for an empty mesh or bad indices
  m.mesh = std::move(mesh);
  m.rule = m.report.clean() ? SignRule::pseudo_normal : SignRule::winding_number;
  for (const auto& f : m.mesh.faces)
    for (int v : f) m.box.lo = m.box.lo.cwiseMin(m.mesh.vertices[v]), m.box.hi = m.box.hi.cwiseMax(m.mesh.vertices[v]);
  m.diag = m.box.diagonal();
  m.tie_tol = 1e-13 * m.diag;
  m.origin = m.box.center();
  const std::size_t nf = m.mesh.faces.size();
  {
    // Morton order of face centroids (10 bits per axis) for memory locality of queries.
    auto spread = [](std::uint64_t x) {
      x &= 0x3ff;
      x = (x | (x << 16)) & 0x30000ff;
      x = (x | (x << 8)) & 0x300f00f;
      x = (x | (x << 4)) & 0x30c30c3;
      x = (x | (x << 2)) & 0x9249249;
      return x;
    };
    std::vector<std::pair<std::uint64_t, int>> keys(nf);
    const Vec3 ext = (m.box.hi - m.box.lo).cwiseMax(Vec3::Constant(1e-300));
    for (std::size_t f = 0; f < nf; ++f) {
      const auto& fv = m.mesh.faces[f];
      const Vec3 c = (m.mesh.vertices[fv[0]] + m.mesh.vertices[fv[1]] + m.mesh.vertices[fv[2]]) / 3.0;
      const Vec3 t = ((c - m.box.lo).cwiseQuotient(ext) * 1023.0).cwiseMax(0.0).cwiseMin(1023.0);
      keys[f] = {spread(std::uint64_t(t.x())) | (spread(std::uint64_t(t.y())) << 1) | (spread(std::uint64_t(t.z())) << 2),
                 static_cast<int>(f)};
    }
    std::sort(keys.begin(), keys.end());
    m.orig_of.resize(nf);
    m.int_of.resize(nf);
    m.faces.resize(nf);
    for (std::size_t i = 0; i < nf; ++i) {
      m.orig_of[i] = keys[i].second;
      m.int_of[keys[i].second] = static_cast<int>(i);
      m.faces[i] = m.mesh.faces[keys[i].second];
    }
  }
  m.tri.resize(nf);
  m.bound.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    auto& t = m.tri[f];
    for (int k = 0; k < 3; ++k) t[k] = m.mesh.vertices[m.faces[f][k]];
    auto& b = m.bound[f];
    b.center = (t[0] + t[1] + t[2]) / 3.0;
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]);
    b.normal = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
    b.radius = 0;
    for (const auto& v : t) b.radius = std::max(b.radius, (v - b.center).norm());
    // The plane bound is exact only if the centre is in the plane; pad for rounding of the normal.
    b.radius *= 1 + 1e-12;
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
  m.build_embree();
  m.build_grid();
}

MeshProjector::~MeshProjector() = default;
MeshProjector::MeshProjector(MeshProjector&&) noexcept = default;
MeshProjector& MeshProjector::operator=(MeshProjector&&) noexcept = default;

detail::Candidate MeshProjector::Impl::descend(const Vec3& p, detail::Candidate cur) const {
  using detail::Feature;
  // Walk to a local minimum: only faces touching the current closest feature can improve
  // it locally; a foot point inside a face is already a local minimum.
  for (int step = 0; step < 256 && cur.tp.feature != Feature::face; ++step) {
    const auto& f = faces[cur.face];
    int v = -1, w = -1;
    switch (cur.tp.feature) {
      case Feature::vertex_a: v = f[0]; break;
      case Feature::vertex_b: v = f[1]; break;
      case Feature::vertex_c: v = f[2]; break;
      case Feature::edge_ab: v = f[0], w = f[1]; break;
      case Feature::edge_bc: v = f[1], w = f[2]; break;
      case Feature::edge_ca: v = f[2], w = f[0]; break;
      case Feature::face: break;
    }
    detail::Candidate best = cur;
    for (int i = vf_start[v]; i < vf_start[v + 1]; ++i) {
      const int g = vf_faces[i];
      if (g == cur.face) continue;
      if (w >= 0) {
        const auto& fg = faces[g];
        if (fg[0] != w && fg[1] != w && fg[2] != w) continue;
      }
      const auto c = evaluate(p, g);
      if (c.d2 < best.d2) best = c;
    }
    if (!(best.d2 < cur.d2 * (1 - 1e-12))) break;  // no real progress: local minimum (up to rounding)
    cur = best;
  }
  return cur;
}

MeshPoint MeshProjector::Impl::query(const Vec3& p, const detail::Candidate& start) const {
  const detail::Candidate local = descend(p, start);
  thread_local std::vector<detail::Candidate> near;
  near.clear();
  embree_query(p, std::sqrt(local.d2), near);
  if (near.empty()) near.push_back(local);  // cannot happen unless Embree misses the start face
  return choose(p, near);
}

MeshPoint MeshProjector::Impl::choose(const Vec3& p, const std::vector<detail::Candidate>& near) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& c : near) best = std::min(best, c.d2);
  const double limit = std::sqrt(best) + tie_tol;
  const detail::Candidate* chosen = nullptr;
  for (const auto& c : near)
    if (std::sqrt(c.d2) <= limit && (!chosen || orig_of[c.face] < orig_of[chosen->face])) chosen = &c;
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
    inside = winding_number(p) > 0.5;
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
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw Error("mesh projection: point " + std::to_string(i) + " has a non-finite coordinate");
  std::vector<MeshPoint> out(points.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 64),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) out[i] = closest(points[i]);
                    });
  return out;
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
