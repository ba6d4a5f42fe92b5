// Global closest-point projection onto an analytic Surface.
//
// Search: the chart is cut into a two-level hierarchy of (u, v) patches, each with a
// bounding sphere and a cone holding its normals. The global minimum of the distance is a
// stationary point (p - c parallel to n), so a patch can be skipped when its sphere is
// farther than the best distance known (upper bounds come from patch centres, which are
// surface points) or when its normal cone cannot contain the direction to p. Newton runs
// from the surviving patches in order of their lower bound; the search stops as soon as a
// foot point is certified by the reach (Federer: a stationary foot point with |z| below the
// reach on its side is the unique closest point) or when every remaining lower bound exceeds
// the best distance. Details and the tie rule: docs/analytic-surfaces.md.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "strata/geometry/error.hpp"
#include "strata/geometry/surface.hpp"
#include "surface_search.hpp"

namespace strata {
namespace detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2;

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

/// Patch [u0, u1] x [v0, v1] from (m + 1)^2 samples. The radius adds the interpolation
/// error bound h^2/8 |c''| of the sample spacing (times 1.5), the cone the largest angle
/// between neighbouring sampled normals, so the bounds hold between samples too.
SearchPatch make_patch(const Surface& s, double u0, double u1, double v0, double v1) {
  constexpr int m = 6;
  SearchPatch p;
  p.u = 0.5 * (u0 + u1);
  p.v = 0.5 * (v0 + v1);
  const SurfaceFrame mid = s.frame(p.u, p.v);
  p.centre = mid.c;
  p.axis = mid.n;
  const double hu = (u1 - u0) / m, hv = (v1 - v0) / m;
  Vec3 normals[m + 1][m + 1];
  double radius = 0, interp = 0, cone = 0, neighbour = 0;
  for (int i = 0; i <= m; ++i) {
    for (int j = 0; j <= m; ++j) {
      const double u = u0 + i * hu, v = v0 + j * hv;
      const SurfaceDerivatives d = s.derivatives(u, v);
      normals[i][j] = s.frame(u, v).n;
      radius = std::max(radius, (d.c - p.centre).norm());
      interp = std::max(interp, (hu * hu * d.c_uu.norm() + 2 * hu * hv * d.c_uv.norm() + hv * hv * d.c_vv.norm()) / 8);
      cone = std::max(cone, angle_between(p.axis, normals[i][j]));
      if (i > 0) neighbour = std::max(neighbour, angle_between(normals[i][j], normals[i - 1][j]));
      if (j > 0) neighbour = std::max(neighbour, angle_between(normals[i][j], normals[i][j - 1]));
    }
  }
  p.radius = radius + 1.5 * interp;
  p.half_angle = cone + neighbour;
  return p;
}

void set_cone_trig(SearchPatch& p) {
  const double a = std::min(p.half_angle, std::numbers::pi / 2);
  p.cos_half = std::cos(a);
  p.sin_half = std::sin(a);
}

}  // namespace

void wrap_chart(double& u, double& v) {
  if (u > kHalfPi) {
    u = kPi - u;
    v += kPi;
  } else if (u < -kHalfPi) {
    u = -kPi - u;
    v += kPi;
  }
  v = std::remainder(v, 2 * kPi);  // [-pi, pi]
  if (v <= -kPi) v += 2 * kPi;     // (-pi, pi]
}

std::shared_ptr<const Surface::SearchIndex> build_search_index(const Surface& s, double scale) {
  auto idx = std::make_shared<Surface::SearchIndex>();
  idx->n_super_u = 6;
  idx->n_super_v = 12;
  idx->n_child_u = 4;
  idx->n_child_v = 4;
  idx->scale = scale;
  const int nu = idx->n_super_u * idx->n_child_u, nv = idx->n_super_v * idx->n_child_v;
  auto uu = [&](int i) { return -kHalfPi + kPi * i / nu; };
  auto vv = [&](int j) { return -kPi + 2 * kPi * j / nv; };
  for (int I = 0; I < idx->n_super_u; ++I) {
    for (int J = 0; J < idx->n_super_v; ++J) {
      const int i0 = I * idx->n_child_u, j0 = J * idx->n_child_v;
      const double su0 = uu(i0), su1 = uu(i0 + idx->n_child_u), sv0 = vv(j0), sv1 = vv(j0 + idx->n_child_v);
      SearchPatch sup;
      sup.u = 0.5 * (su0 + su1);
      sup.v = 0.5 * (sv0 + sv1);
      const SurfaceFrame mid = s.frame(sup.u, sup.v);
      sup.centre = mid.c;
      sup.axis = mid.n;
      for (int a = 0; a < idx->n_child_u; ++a) {
        for (int b = 0; b < idx->n_child_v; ++b) {
          SearchPatch c = make_patch(s, uu(i0 + a), uu(i0 + a + 1), vv(j0 + b), vv(j0 + b + 1));
          set_cone_trig(c);
          // The super-patch encloses its children's spheres and cones.
          sup.radius = std::max(sup.radius, (c.centre - sup.centre).norm() + c.radius);
          sup.half_angle = std::max(sup.half_angle, angle_between(sup.axis, c.axis) + c.half_angle);
          idx->children.push_back(c);
        }
      }
      set_cone_trig(sup);
      idx->supers.push_back(sup);
    }
  }
  for (int k = 0; k < 2; ++k) {
    const SurfaceFrame f = s.frame(k == 0 ? -kHalfPi : kHalfPi, 0);
    idx->pole[k] = f.c;
    idx->pole_normal[k] = f.n;
  }
  return idx;
}

FootPoint refine_foot(const Surface& s, const Vec3& p, double u, double v, double scale) {
  wrap_chart(u, v);
  SurfaceDerivatives d = s.derivatives(u, v);
  Vec3 r = d.c - p;
  double f = r.squaredNorm();
  FootPoint out;
  for (int it = 0; it < 100; ++it) {
    const double E = d.c_u.dot(d.c_u), F = d.c_u.dot(d.c_v), G = d.c_v.dot(d.c_v);
    const double g0 = r.dot(d.c_u), g1 = r.dot(d.c_v);
    const double h00 = E + r.dot(d.c_uu), h01 = F + r.dot(d.c_uv), h11 = G + r.dot(d.c_vv);
    // Damping in the metric of the surface (so a step near a pole may turn v a lot);
    // floored so that the system stays solvable at a pole where c_v = 0.
    const double m00 = E, m11 = std::max(G, 1e-12 * E);
    double lambda = 0;
    bool accepted = false;
    double un = u, vn = v, step3 = 0, fn = f;
    SurfaceDerivatives dn;
    for (int attempt = 0; attempt < 40 && !accepted; ++attempt) {
      const double a00 = h00 + lambda * m00, a11 = h11 + lambda * m11, a01 = h01;
      const double det = a00 * a11 - a01 * a01;
      if (a00 > 0 && a11 > 0 && det > 1e-300) {
        double du = -(a11 * g0 - a01 * g1) / det;
        double dv = -(a00 * g1 - a01 * g0) / det;
        step3 = std::sqrt(std::max(0.0, E * du * du + 2 * F * du * dv + G * dv * dv));
        // Trust region: at most a quarter of the object per step, at most 0.5 in u.
        double shrink = std::min(1.0, 0.25 * scale / std::max(step3, 1e-300));
        shrink = std::min(shrink, 0.5 / std::max(std::abs(du), 1e-300));
        du *= shrink;
        dv *= shrink;
        step3 *= shrink;
        un = u + du;
        vn = v + dv;
        wrap_chart(un, vn);
        dn = s.derivatives(un, vn);
        fn = (dn.c - p).squaredNorm();
        // Tiny undamped Newton steps are taken as they are: their decrease in f is below
        // the rounding of f, and they are what gives full double precision.
        if ((lambda == 0 && step3 < 1e-6 * scale) || fn <= f) accepted = true;
      }
      if (!accepted) lambda = lambda == 0 ? 1e-6 : lambda * 8;
    }
    if (!accepted) {  // no direction decreases f: stationary to rounding
      out.converged = true;
      break;
    }
    u = un;
    v = vn;
    d = dn;
    r = d.c - p;
    f = fn;
    if (step3 <= 1e-15 * scale) {
      out.converged = true;
      break;
    }
  }
  // Within 1e-12 of a pole, v is undefined to working precision: report the pole itself.
  if (kHalfPi - std::abs(u) < 1e-12) {
    u = u > 0 ? kHalfPi : -kHalfPi;
    v = 0;
  }
  const SurfaceFrame fr = s.frame(u, v);
  out.u = u;
  out.v = v;
  out.c = fr.c;
  out.n = fr.n;
  out.dist = (p - fr.c).norm();
  return out;
}

}  // namespace detail

namespace {

constexpr double kHalfPi = std::numbers::pi / 2;

/// Can patch P hold a stationary point of the distance to p whose distance is at most bound?
/// Lower bound from the sphere, direction test from the cone (p - c must be +-normal).
bool patch_may_hold(const SearchPatch& P, const Vec3& p, double dist_to_centre, double bound) {
  if (dist_to_centre - P.radius > bound) return false;
  if (dist_to_centre <= P.radius) return true;
  // |cos angle(p - centre, axis)| >= cos(half_angle + beta), sin beta = radius / distance;
  // the right side is <= 0 (always true) once half_angle + beta reaches pi/2.
  const double sin_b = P.radius / dist_to_centre, cos_b = std::sqrt(1 - sin_b * sin_b);
  const double cos_sum = P.cos_half * cos_b - P.sin_half * sin_b;
  return std::abs((p - P.centre).dot(P.axis)) >= cos_sum * dist_to_centre;
}

Projection make_projection(const detail::FootPoint& fp, const Vec3& p, int ties) {
  Projection out;
  const double side = (p - fp.c).dot(fp.n);
  out.coords = {fp.u, fp.v, std::copysign(fp.dist, side)};
  out.has_uv = true;
  out.point = fp.c;
  out.normal = fp.n;
  out.face = -1;
  out.ties = ties;
  return out;
}

/// Federer's certificate: a stationary foot point with |z| below the reach of its side is the
/// unique closest point. The 1e-6 margin covers the sampling error of the computed reach.
bool certified(const detail::FootPoint& fp, const Vec3& p, const Reach& reach, double scale) {
  if (!fp.converged) return false;
  const Vec3 r = p - fp.c;
  const double z = r.dot(fp.n);
  const double tangential = (r - z * fp.n).norm();
  if (tangential > 1e-10 * (scale + fp.dist)) return false;
  const double limit = z >= 0 ? reach.outside : reach.inside;
  return std::abs(z) < limit * (1 - 1e-6);
}

}  // namespace

Projection Surface::project(const Vec3& p, ProjectionMode) const {
  if (!p.allFinite()) throw Error("cannot project a point with non-finite coordinates onto " + name());
  const SearchIndex& idx = *index_;
  const double scale = idx.scale;

  // Level 0: upper bound from super-patch centres, then filter super-patches and children.
  const int n_super = static_cast<int>(idx.supers.size());
  const int per = idx.n_child_u * idx.n_child_v;
  std::vector<double> dsup(n_super);
  double ub = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n_super; ++k) {
    dsup[k] = (p - idx.supers[k].centre).norm();
    ub = std::min(ub, dsup[k]);
  }
  struct Entry {
    double lb, d;
    int child;
  };
  std::vector<Entry> queue;
  queue.reserve(64);
  for (int k = 0; k < n_super; ++k) {
    if (!patch_may_hold(idx.supers[k], p, dsup[k], ub)) continue;
    for (int c = k * per; c < (k + 1) * per; ++c) {
      const SearchPatch& P = idx.children[c];
      const double d = (p - P.centre).norm();
      ub = std::min(ub, d);
      if (patch_may_hold(P, p, d, ub)) queue.push_back({std::max(0.0, d - P.radius), d, c});
    }
  }
  std::vector<char> queued(idx.children.size(), 0);
  for (const Entry& e : queue) queued[e.child] = 1;
  std::sort(queue.begin(), queue.end(), [](const Entry& a, const Entry& b) {
    return a.lb != b.lb ? a.lb < b.lb : (a.d != b.d ? a.d < b.d : a.child < b.child);
  });

  std::vector<detail::FootPoint> found;
  double best = ub;
  auto tie_tol = [&](double d) { return 1e-12 * (scale + d); };
  auto add = [&](const detail::FootPoint& fp) {
    for (auto& q : found) {
      if ((q.c - fp.c).norm() <= 1e-7 * scale) {
        if (fp.dist < q.dist) q = fp;
        return;
      }
    }
    found.push_back(fp);
  };
  // Newton runs from the surviving patches that are discrete local minima of the sampled
  // distance (centre distances over the surviving ones of the 8 neighbours, v periodic): one seed per
  // basin instead of one per patch. The global minimum's basin holds such a patch as long as
  // the basins are wider than a patch; the brute-force tests check this on hard cases.
  const int n_u = idx.n_super_u * idx.n_child_u, n_v = idx.n_super_v * idx.n_child_v;
  auto child_at = [&](int i, int j) {
    j = ((j % n_v) + n_v) % n_v;
    const int k = (i / idx.n_child_u) * idx.n_super_v + j / idx.n_child_v;
    return k * per + (i % idx.n_child_u) * idx.n_child_v + j % idx.n_child_v;
  };
  for (const Entry& e : queue) {
    if (e.lb > best + tie_tol(best)) break;
    const int k = e.child / per, r = e.child % per;
    const int i = (k / idx.n_super_v) * idx.n_child_u + r / idx.n_child_v;
    const int j = (k % idx.n_super_v) * idx.n_child_v + r % idx.n_child_v;
    bool local_min = true;
    for (int di = -1; di <= 1 && local_min; ++di)
      for (int dj = -1; dj <= 1 && local_min; ++dj) {
        if ((di == 0 && dj == 0) || i + di < 0 || i + di >= n_u) continue;
        // Only a surviving neighbour can take over the seed: a filtered one holds no minimum.
        const int nb = child_at(i + di, j + dj);
        if (queued[nb] && (p - idx.children[nb].centre).norm() < e.d) local_min = false;
      }
    if (!local_min) continue;
    const SearchPatch& P = idx.children[e.child];
    const detail::FootPoint fp = detail::refine_foot(*this, p, P.u, P.v, scale);
    if (certified(fp, p, reach_, scale)) return make_projection(fp, p, 1);
    add(fp);
    best = std::min(best, fp.dist);
  }
  // A pole is a stationary point exactly when p is on its normal line; add it explicitly,
  // because Newton's v is arbitrary there.
  for (int k = 0; k < 2; ++k) {
    const Vec3 w = p - idx.pole[k];
    if (w.cross(idx.pole_normal[k]).norm() <= 1e-12 * (scale + w.norm())) {
      detail::FootPoint fp;
      fp.u = k == 0 ? -kHalfPi : kHalfPi;
      fp.v = 0;
      fp.c = idx.pole[k];
      fp.n = idx.pole_normal[k];
      fp.dist = w.norm();
      fp.converged = true;
      add(fp);
      best = std::min(best, fp.dist);
    }
  }
  if (found.empty()) {
    // Unreachable in exact arithmetic (the patch holding the minimum always survives the
    // filters); a guard against rounding: Newton from the nearest child centre.
    int nearest = 0;
    for (int c = 1; c < static_cast<int>(idx.children.size()); ++c)
      if ((p - idx.children[c].centre).norm() < (p - idx.children[nearest].centre).norm()) nearest = c;
    add(detail::refine_foot(*this, p, idx.children[nearest].u, idx.children[nearest].v, scale));
  }

  // Deterministic choice among the equally close: smallest u, then smallest v.
  double dmin = std::numeric_limits<double>::infinity();
  for (const auto& q : found) dmin = std::min(dmin, q.dist);
  const double tol = tie_tol(dmin);
  std::vector<detail::FootPoint> tied;
  for (const auto& q : found)
    if (q.dist <= dmin + tol) tied.push_back(q);
  std::sort(tied.begin(), tied.end(), [](const detail::FootPoint& a, const detail::FootPoint& b) {
    if (std::abs(a.u - b.u) > 1e-9) return a.u < b.u;
    return a.v < b.v;
  });
  int ties = static_cast<int>(tied.size());
  // A ring of equally close points (p on a symmetry axis): same distance a fifth of a turn
  // apart. Then ties is a continuum and, on the chosen ring, v = 0.
  auto on_ring = [&](const detail::FootPoint& q) {
    if (kHalfPi - std::abs(q.u) < 1e-12) return false;
    for (int k = 1; k < 5; ++k)
      if (std::abs((p - evaluate(q.u, q.v + 2 * std::numbers::pi * k / 5)).norm() - q.dist) > tol) return false;
    return true;
  };
  detail::FootPoint choice = tied.front();
  for (const auto& q : tied)
    if (on_ring(q)) ties = kTiesContinuum;
  if (on_ring(choice)) {
    const SurfaceFrame fr = frame(choice.u, 0);
    choice.v = 0;
    choice.c = fr.c;
    choice.n = fr.n;
    choice.dist = (p - fr.c).norm();
  }
  return make_projection(choice, p, ties);
}

Projection Surface::project_near(const Vec3& p, const Projection& previous, ProjectionMode mode) const {
  if (!p.allFinite()) throw Error("cannot project a point with non-finite coordinates onto " + name());
  if (previous.has_uv && std::isfinite(previous.coords.u) && std::isfinite(previous.coords.v)) {
    const double u = std::clamp(previous.coords.u, -kHalfPi, kHalfPi);
    const detail::FootPoint fp = detail::refine_foot(*this, p, u, previous.coords.v, index_->scale);
    if (certified(fp, p, reach_, index_->scale)) return make_projection(fp, p, 1);
  }
  return project(p, mode);
}

}  // namespace strata
