// MeshChart: per-corner (u, v), the bijectivity check, and locate() through a 2-D BVH.
#include "strata/geometry/mesh_chart.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <sstream>

#include "charts/disk_maps.hpp"
#include "internal/chart_cache.hpp"
#include "mesh_chart_bvh.hpp"
#include "strata/geometry/error.hpp"

namespace strata {

namespace {

using Tri = std::array<Vec2, 3>;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double signed_area(const Tri& t) { return 0.5 * cross2(t[1] - t[0], t[2] - t[0]); }
double longest_edge(const Tri& t) {
  return std::max({(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
}

// A triangle is numerically degenerate when its area is below what rounding of its
// corner coordinates can produce (relative 1e-14 of its longest edge squared).
bool degenerate(const Tri& t) {
  const double l = longest_edge(t);
  return !(std::abs(signed_area(t)) > 1e-14 * l * l);
}

Tri shifted(const Tri& t, double dv) {
  Tri s = t;
  for (Vec2& p : s) p.y() += dv;
  return s;
}

// What the separating-axis test needs from one triangle alone, computed once per triangle
// instead of once per pair: its longest edge, its unit edge normals and its own extent along each.
struct SatAxes {
  Vec2 normal[3];
  double lo[3], hi[3];  // the triangle's own projections onto normal[e] from corner e
  bool axis[3];         // false for a zero-length edge (no axis)
  double longest = 0;   // longest_edge()

  explicit SatAxes(const Tri& t) {
    for (int e = 0; e < 3; ++e) {
      const Vec2 d = t[(e + 1) % 3] - t[e];
      const double len = d.norm();
      axis[e] = len != 0;
      normal[e] = axis[e] ? Vec2(-d.y() / len, d.x() / len) : Vec2::Zero();
      lo[e] = std::numeric_limits<double>::infinity(), hi[e] = -lo[e];
      for (const Vec2& p : t) {
        const double s = normal[e].dot(p - t[e]);
        lo[e] = std::min(lo[e], s);
        hi[e] = std::max(hi[e], s);
      }
    }
    longest = longest_edge(t);
  }

  // Whether `other` reaches past this triangle's extent by more than tol along every one of its axes.
  bool overlaps_along_own_axes(const Tri& t, const Tri& other, double tol) const {
    for (int e = 0; e < 3; ++e) {
      if (!axis[e]) continue;
      double omin = std::numeric_limits<double>::infinity(), omax = -omin;
      for (const Vec2& p : other) {
        const double s = normal[e].dot(p - t[e]);
        omin = std::min(omin, s);
        omax = std::max(omax, s);
      }
      if (std::min(hi[e], omax) - std::max(lo[e], omin) <= tol) return false;
    }
    return true;
  }
};

// MeshChart::check's tolerance for a pair: the overlap two triangles may have and still count as
// touching, relative to the smaller one, with a floor relative to the chart's size `scale`.
double overlap_tolerance(const SatAxes& a, const SatAxes& b, double scale) {
  return std::max(1e-9 * std::min(a.longest, b.longest), 1e-15 * scale);
}

// A chart's size for that floor: the longer side of its uv bounds.
double chart_scale(const detail::Box2& bounds) { return std::max((bounds.hi - bounds.lo).maxCoeff(), 1e-300); }

// Separating-axis test: the interiors of a and b (with their axes sa, sb) overlap by more than tol
// along every edge normal of both.
bool interiors_overlap(const Tri& a, const SatAxes& sa, const Tri& b, const SatAxes& sb, double tol) {
  return sa.overlaps_along_own_axes(a, b, tol) && sb.overlaps_along_own_axes(b, a, tol);
}

// Barycentric coordinates of p in t (no clamping).
Vec3 barycentric(const Tri& t, const Vec2& p) {
  const Vec2 e1 = t[1] - t[0], e2 = t[2] - t[0], d = p - t[0];
  const double det = cross2(e1, e2);
  const double b1 = cross2(d, e2) / det, b2 = cross2(e1, d) / det;
  return Vec3(1 - b1 - b2, b1, b2);
}

// Closest point of t to p: distance and its barycentric coordinates.
std::pair<double, Vec3> closest_in_triangle(const Tri& t, const Vec2& p) {
  const Vec3 b = barycentric(t, p);
  if (std::isfinite(b.minCoeff()) && b.minCoeff() >= 0) return {0.0, b};
  double best = std::numeric_limits<double>::infinity();
  Vec3 best_b = Vec3(1, 0, 0);
  for (int e = 0; e < 3; ++e) {
    const Vec2 &a = t[e], &c = t[(e + 1) % 3];
    const Vec2 d = c - a;
    const double len2 = d.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (a + s * d - p).norm();
    if (dist < best) {
      best = dist;
      best_b = Vec3::Zero();
      best_b[e] = 1 - s;
      best_b[(e + 1) % 3] = s;
    }
  }
  return {best, best_b};
}

}  // namespace

ChartSource parse_chart_source(const std::string& name) {
  if (name == "auto") return ChartSource::automatic;
  if (name == "auto-atlas") return ChartSource::automatic_atlas;
  if (name == "texture") return ChartSource::texture;
  if (name == "radial") return ChartSource::radial;
  if (name == "parameterization" || name == "parameterisation") return ChartSource::parameterization;
  if (name == "atlas") return ChartSource::atlas;
  if (name == "none") return ChartSource::none;
  if (name == "spherical") return ChartSource::spherical;
  throw Error("unknown chart source '" + name +
              "': expected auto, auto-atlas, texture, radial, spherical, parameterization, atlas or none");
}

const char* chart_source_name(ChartSource source) {
  switch (source) {
    case ChartSource::automatic: return "auto";
    case ChartSource::automatic_atlas: return "auto-atlas";
    case ChartSource::texture: return "texture";
    case ChartSource::radial: return "radial";
    case ChartSource::parameterization: return "parameterization";
    case ChartSource::atlas: return "atlas";
    case ChartSource::none: return "none";
    case ChartSource::spherical: return "spherical";
  }
  return "none";
}

std::string ChartCheck::summary() const {
  std::ostringstream s;
  const char* sep = "";
  if (degenerate) {
    s << degenerate << " degenerate uv triangle" << (degenerate > 1 ? "s" : "");
    sep = ", ";
  }
  if (flipped) {
    s << sep << flipped << " flipped uv triangle" << (flipped > 1 ? "s" : "");
    sep = ", ";
  }
  if (overlapping_pairs) s << sep << overlapping_pairs << " overlapping pair" << (overlapping_pairs > 1 ? "s" : "");
  if (ok()) return "bijective";
  if (first_bad_face >= 0) {
    s << " (e.g. face " << first_bad_face;
    if (second_bad_face >= 0) s << " and " << second_bad_face;
    s << ")";
  }
  return s.str();
}

namespace {

// First pass of the check: degenerate and flipped triangles (against the chart's overall orientation).
void check_orientation(const std::vector<Tri>& uv, ChartCheck& out) {
  double total = 0;
  for (const Tri& t : uv) total += signed_area(t);
  const double orient = total >= 0 ? 1.0 : -1.0;
  for (std::size_t f = 0; f < uv.size(); ++f) {
    const bool bad_value = !std::isfinite(uv[f][0].sum() + uv[f][1].sum() + uv[f][2].sum()) || degenerate(uv[f]);
    const bool flipped = !bad_value && signed_area(uv[f]) * orient < 0;
    out.degenerate += bad_value;
    out.flipped += flipped;
    if ((bad_value || flipped) && out.first_bad_face < 0) out.first_bad_face = static_cast<int>(f);
  }
}

// Second pass: pairs of triangles whose interiors overlap (periodic charts: also across the seam),
// found through the chart's BVH. Faces are checked in parallel (832k faces, 2 cores: 2.2 -> 1.4 s);
// the counts are sums and the reported pair is the one with the smallest first face, as in a
// sequential pass, however TBB splits the faces. Each triangle's axes are computed once (SatAxes),
// not once per pair.
// any_overlap: stop at the first overlapping pair found (by any thread); then only "some pair
// overlaps" is known (overlapping_pairs is 1 and the example is whichever pair was found), which is
// all a caller that discards a refused chart's reason needs. Whether some pair overlaps does not
// depend on where the scan stops.
void check_overlaps(const std::vector<Tri>& uv, const ChartDomain& domain, const detail::UvBvh& bvh, ChartCheck& out,
                    bool any_overlap = false) {
  const double period = domain.v_max - domain.v_min;
  const double scale = chart_scale(bvh.bounds());
  std::vector<double> shifts{0.0};
  if (domain.v_periodic) shifts = {0.0, -period, period};
  std::vector<SatAxes> axes;
  axes.reserve(uv.size());
  for (const Tri& t : uv) axes.emplace_back(t);
  struct Found {
    long long pairs = 0;
    int first = -1, second = -1;
  };
  std::atomic<bool> stop{false};
  // Looking for any overlap in a chart without seam, the faces are scanned from the last, each
  // against the faces before it (still each pair once): a chart's faces come in order of growth
  // from its seed, and the overlaps of a refused map are mostly between faces near its border.
  const bool backwards = any_overlap && shifts.size() == 1;
  auto scan = [&](const tbb::blocked_range<std::size_t>& r, Found found) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (any_overlap && stop.load(std::memory_order_relaxed)) break;
      const std::size_t f = backwards ? uv.size() - 1 - i : i;
      for (double dv : shifts) {
        const Tri tf = shifted(uv[f], dv);
        detail::Box2 box;
        for (const Vec2& p : tf) box.add(p);
        bvh.for_each_overlapping(box, [&](int g) {
          // Each unshifted pair once (g > f, backwards g < f); shifted copies against everything, itself included.
          if (dv == 0 && (backwards ? g >= static_cast<int>(f) : g <= static_cast<int>(f))) return;
          if (dv != 0 && g < static_cast<int>(f)) return;
          const double tol = overlap_tolerance(axes[f], axes[g], scale);
          // A shifted copy has axes of its own (the shift rounds); an unshifted one has them ready.
          const bool overlap = dv == 0 ? interiors_overlap(tf, axes[f], uv[g], axes[g], tol)
                                       : interiors_overlap(tf, SatAxes(tf), uv[g], axes[g], tol);
          if (overlap) {
            ++found.pairs;
            if (found.first < 0) found.first = static_cast<int>(f), found.second = g;
            if (any_overlap) stop.store(true, std::memory_order_relaxed);
          }
        });
      }
    }
    return found;
  };
  auto join = [](const Found& a, const Found& b) {
    Found j = b.first >= 0 && (a.first < 0 || b.first < a.first) ? b : a;  // the smaller first face
    j.pairs = a.pairs + b.pairs;
    return j;
  };
  const Found found = tbb::parallel_reduce(tbb::blocked_range<std::size_t>(0, uv.size(), 256), Found{}, scan, join);
  out.overlapping_pairs = any_overlap ? static_cast<std::size_t>(found.pairs > 0) : static_cast<std::size_t>(found.pairs);
  if (found.first >= 0 && out.first_bad_face < 0) out.first_bad_face = found.first, out.second_bad_face = found.second;
}

// Both passes; the BVH of the second is built into `bvh` (left empty when the first fails).
// any_overlap: see check_overlaps.
ChartCheck run_check(const std::vector<Tri>& uv, const ChartDomain& domain, detail::UvBvh& bvh,
                     bool any_overlap = false) {
  ChartCheck out;
  check_orientation(uv, out);
  if (!out.ok()) return out;  // overlaps are meaningless once triangles are flipped
  bvh.build(uv);
  check_overlaps(uv, domain, bvh, out, any_overlap);
  return out;
}

}  // namespace

ChartCheck MeshChart::check(const std::vector<Tri>& uv, const ChartDomain& domain) {
  detail::UvBvh bvh;
  return run_check(uv, domain, bvh);
}

struct MeshChart::Impl {
  std::vector<Tri> uv;
  ChartDomain domain;
  int orientation = 1;
  double covered_area = 0;
  detail::UvBvh bvh;  // built by the check, else on the first locate (tree())
  bool bvh_built = false;
  std::once_flag bvh_once;

  // The (u, v) tree, built at most once, by whichever thread locates first. A chart read from the
  // cache skips its check and builds it only when needed: `strata project` never locates.
  const detail::UvBvh& tree() {
    std::call_once(bvh_once, [this] {
      if (!bvh_built) bvh.build(uv);
    });
    return bvh;
  }

  // Keeps checked corners with their domain, orientation and covered area.
  void keep(std::vector<Tri> corner_uv, const ChartDomain& d) {
    domain = d;
    double total = 0;
    for (const Tri& t : corner_uv) {
      total += signed_area(t);
      covered_area += std::abs(signed_area(t));
    }
    orientation = total >= 0 ? 1 : -1;
    uv = std::move(corner_uv);
  }
};

MeshChart::MeshChart(std::unique_ptr<Impl> checked) : impl_(std::move(checked)) {}

std::optional<MeshChart> MeshChart::if_bijective(std::vector<Tri> corner_uv, const ChartDomain& domain,
                                                 ChartCheck& found) {
  return if_bijective(std::move(corner_uv), domain, found, false);
}

std::optional<MeshChart> MeshChart::if_bijective(std::vector<Tri> corner_uv, const ChartDomain& domain,
                                                 ChartCheck& found, bool any_overlap) {
  auto impl = std::make_unique<Impl>();
  found = run_check(corner_uv, domain, impl->bvh, any_overlap);  // the BVH locate() uses afterwards
  if (!found.ok()) return std::nullopt;
  impl->bvh_built = true;
  impl->keep(std::move(corner_uv), domain);
  return MeshChart(std::move(impl));
}

// if_bijective without the check: the corners were checked by this build of strata before (the chart
// cache trusts a file only then). The same chart; its BVH is built on the first locate().
MeshChart detail::CheckedChart::make(std::vector<Tri> corner_uv, const ChartDomain& domain) {
  auto impl = std::make_unique<MeshChart::Impl>();
  impl->keep(std::move(corner_uv), domain);
  return MeshChart(std::move(impl));
}

// The MeshChart constructor's chart, or none where it would throw; a refused chart's check stops at
// the first overlapping pair, because nobody reads why it was refused.
std::optional<MeshChart> detail::ChartOrNone::make(std::vector<Tri> corner_uv, const ChartDomain& domain) {
  if (corner_uv.empty() || !(domain.u_max > domain.u_min && domain.v_max > domain.v_min)) return std::nullopt;
  ChartCheck unread;
  return MeshChart::if_bijective(std::move(corner_uv), domain, unread, true);
}

bool detail::overlaps_from(const std::vector<Tri>& uv, std::size_t first) {
  auto box_of = [](const Tri& t) {
    detail::Box2 box;
    for (const Vec2& p : t) box.add(p);
    return box;
  };
  detail::Box2 all;  // the bounds check_overlaps takes its scale from (its BVH's)
  for (const Tri& t : uv) all.add(box_of(t));
  const double scale = chart_scale(all);
  for (std::size_t f = first; f < uv.size(); ++f) {
    const SatAxes af(uv[f]);
    const detail::Box2 box = box_of(uv[f]);
    for (std::size_t g = 0; g < f; ++g) {
      // Disjoint boxes: some edge normal separates the triangles, as the BVH's box test assumes.
      if (!box.overlaps(box_of(uv[g]))) continue;
      const SatAxes ag(uv[g]);
      if (interiors_overlap(uv[f], af, uv[g], ag, overlap_tolerance(af, ag, scale))) return true;
    }
  }
  return false;
}

MeshChart::MeshChart(std::vector<Tri> corner_uv, const ChartDomain& domain, const std::string& label) {
  require(!corner_uv.empty(), label + ": a (u, v) chart needs at least one face");
  require(domain.u_max > domain.u_min && domain.v_max > domain.v_min,
          label + ": chart domain must have u_max > u_min and v_max > v_min");
  ChartCheck c;
  std::optional<MeshChart> chart = if_bijective(std::move(corner_uv), domain, c);
  if (!chart) throw Error(label + ": (u, v) chart is not bijective: " + c.summary());
  impl_ = std::move(chart->impl_);
}

namespace {
const TriangleMesh& require_uv(const TriangleMesh& mesh, const std::string& label) {
  require(mesh.has_uv() && mesh.uv_domain.has_value(),
          label + ": mesh has no texture coordinates (u, v) to build a chart from");
  require(mesh.corner_uv.size() == mesh.faces.size(),
          label + ": mesh has " + std::to_string(mesh.corner_uv.size()) + " corner (u, v) triples for " +
              std::to_string(mesh.faces.size()) + " faces");
  return mesh;
}
}  // namespace

MeshChart::MeshChart(const TriangleMesh& mesh, const std::string& label)
    : MeshChart(require_uv(mesh, label).corner_uv, *mesh.uv_domain, label) {}

MeshChart::~MeshChart() = default;
MeshChart::MeshChart(MeshChart&&) noexcept = default;
MeshChart& MeshChart::operator=(MeshChart&&) noexcept = default;

const ChartDomain& MeshChart::domain() const { return impl_->domain; }
std::size_t MeshChart::faces() const { return impl_->uv.size(); }
const std::vector<Tri>& MeshChart::corner_uv() const { return impl_->uv; }
int MeshChart::orientation() const { return impl_->orientation; }
double MeshChart::covered_area() const { return impl_->covered_area; }

Vec2 MeshChart::uv(int face, const Vec3& b) const {
  if (face < 0 || face >= static_cast<int>(impl_->uv.size()))  // message built only on failure (hot path)
    throw Error("face " + std::to_string(face) + " is not a face of the chart (" + std::to_string(impl_->uv.size()) +
                " faces)");
  const Tri& t = impl_->uv[face];
  Vec2 p = b[0] * t[0] + b[1] * t[1] + b[2] * t[2];
  const ChartDomain& d = impl_->domain;
  if (d.v_periodic) {
    const double period = d.v_max - d.v_min;
    double v = std::fmod(p.y() - d.v_min, period);
    if (v <= 0) v += period;  // into (v_min, v_max]
    p.y() = d.v_min + v;
  }
  return p;
}

ChartLocation MeshChart::locate(double u, double v) const {
  require(std::isfinite(u) && std::isfinite(v), "chart coordinates (u, v) must be finite numbers");
  const ChartDomain& d = impl_->domain;
  const double period = d.v_max - d.v_min;
  std::vector<double> candidates{v};
  if (d.v_periodic) candidates = {v, v - period, v + period};

  // Inside: the uv triangle that holds (u, v) most deeply (largest smallest barycentric coordinate),
  // which makes the choice on shared edges deterministic.
  ChartLocation best;
  double best_min = -std::numeric_limits<double>::infinity();
  constexpr double kInsideTol = 1e-12;  // barycentric slack for points on edges
  for (double vq : candidates) {
    const Vec2 q(u, vq);
    impl_->tree().for_each_containing(q, 1e-14 * std::max(1.0, std::abs(vq)), [&](int f) {
      const Vec3 b = barycentric(impl_->uv[f], q);
      const double m = b.minCoeff();
      if (std::isfinite(m) && m >= -kInsideTol && m > best_min) {
        best_min = m;
        best.face = f;
        best.barycentric = b;
      }
    });
  }
  if (best.face >= 0) {
    if (best_min < 0) {
      // On an edge within rounding: clamp the tiny negative coordinate, keep the sum 1.
      best.barycentric = best.barycentric.cwiseMax(0.0);
      best.barycentric /= best.barycentric.sum();
    }
    return best;
  }

  // Outside every uv triangle (pole caps, gaps between pole faces, beyond a disk border):
  // the nearest point of the nearest uv triangle.
  best.uv_distance = std::numeric_limits<double>::infinity();
  for (double vq : candidates) {
    const Vec2 q(u, vq);
    impl_->tree().nearest(q, [&](int f) {
      auto [dist, b] = closest_in_triangle(impl_->uv[f], q);
      if (dist < best.uv_distance) {
        best.uv_distance = dist;
        best.face = f;
        best.barycentric = b;
      }
      return best.uv_distance;
    });
  }
  return best;
}

}  // namespace strata
