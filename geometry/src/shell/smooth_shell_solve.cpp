// Per-face inverse of the smooth shell map: p = v0 + b1 E1 + b2 E2 + z (n0 + b1 N1 + b2 N2).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "smooth_shell_detail.hpp"

namespace strata::smooth_detail {
namespace {

double det3(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

double horner(double c0, double c1, double c2, double c3, double s) {
  return ((c3 * s + c2) * s + c1) * s + c0;
}

// Root of a monotone cubic piece on [a, b] with f(a), f(b) of opposite sign:
// Newton steps, falling back to bisection whenever Newton leaves the bracket.
double bracketed_root(double c0, double c1, double c2, double c3, double a, double b, double fa) {
  double s = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    const double f = horner(c0, c1, c2, c3, s);
    if (f == 0) return s;
    if ((f < 0) == (fa < 0)) {
      a = s;
      fa = f;
    } else {
      b = s;
    }
    const double df = (3 * c3 * s + 2 * c2) * s + c1;
    double next = df != 0 ? s - f / df : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - s) <= 1e-16 * (1 + std::abs(s)) || b - a <= 1e-16) return next;
    s = next;
  }
  return s;
}

}  // namespace

std::vector<double> cubic_roots_unit(double c0, double c1, double c2, double c3) {
  // Split [-1, 1] at the critical points so that each piece is monotone; a root of a
  // piece is then bracketed by a sign change (a double root without sign change is a
  // tangency, i.e. a vanishing Jacobian, which lies outside the shell anyway).
  std::vector<double> breaks{-1.0};
  const double qa = 3 * c3, qb = 2 * c2, qc = c1;
  const double scale = std::max({std::abs(qa), std::abs(qb), std::abs(qc)});
  if (scale > 0) {
    if (std::abs(qa) > 1e-14 * scale) {
      const double disc = qb * qb - 4 * qa * qc;
      if (disc > 0) {
        const double sq = std::sqrt(disc);
        const double q = -0.5 * (qb + std::copysign(sq, qb));  // stable quadratic roots
        const double r1 = q / qa, r2 = q != 0 ? qc / q : r1;
        for (double r : {r1, r2})
          if (r > -1 && r < 1) breaks.push_back(r);
      }
    } else if (std::abs(qb) > 1e-14 * scale) {
      const double r = -qc / qb;
      if (r > -1 && r < 1) breaks.push_back(r);
    }
  }
  breaks.push_back(1.0);
  std::sort(breaks.begin(), breaks.end());
  std::vector<double> roots;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double a = breaks[i], b = breaks[i + 1];
    const double fa = horner(c0, c1, c2, c3, a), fb = horner(c0, c1, c2, c3, b);
    if (fa == 0) {
      if (roots.empty() || roots.back() != a) roots.push_back(a);
    } else if (fb == 0) {
      roots.push_back(b);
    } else if ((fa < 0) != (fb < 0)) {
      roots.push_back(bracketed_root(c0, c1, c2, c3, a, b, fa));
    }
  }
  return roots;
}

FaceHit solve_face(const FaceFrame& f, const Vec3& p, double zmax) {
  FaceHit best;
  if (f.degenerate || f.folded || !(zmax > 0)) return best;
  // p lies in the plane of the offset triangle at height z iff
  // det(E1 + z N1, E2 + z N2, (p - v0) - z n0) = 0: a cubic in z (det is trilinear).
  const Vec3& a1 = f.E1; const Vec3& b1 = f.N1;
  const Vec3& a2 = f.E2; const Vec3& b2 = f.N2;
  const Vec3 a3 = p - f.v0; const Vec3 b3 = -f.n0;
  double c0 = det3(a1, a2, a3);
  double c1 = det3(b1, a2, a3) + det3(a1, b2, a3) + det3(a1, a2, b3);
  double c2 = det3(b1, b2, a3) + det3(b1, a2, b3) + det3(a1, b2, b3);
  double c3 = det3(b1, b2, b3);
  // Work in s = z / zmax in [-1, 1], normalised, so the tolerances are scale-free.
  c1 *= zmax; c2 *= zmax * zmax; c3 *= zmax * zmax * zmax;
  const double cs = std::max({std::abs(c0), std::abs(c1), std::abs(c2), std::abs(c3)});
  if (!(cs > 0) || !std::isfinite(cs)) return best;
  // Accept roots a hair beyond the shell, so |z| == zmax round-trips.
  constexpr double kSlack = 1e-9;
  const double ext = 1 + kSlack;
  std::vector<double> roots = cubic_roots_unit(c0 / cs, c1 * ext / cs, c2 * ext * ext / cs,
                                               c3 * ext * ext * ext / cs);
  for (double s : roots) {
    double z = s * ext * zmax;
    Vec3 e1 = f.E1 + z * f.N1, e2 = f.E2 + z * f.N2, d = p - f.v0 - z * f.n0;
    const Vec3 nrm = e1.cross(e2);
    const double n2 = nrm.squaredNorm();
    if (!(n2 > 0)) continue;
    double u = d.cross(e2).dot(nrm) / n2;
    double v = e1.cross(d).dot(nrm) / n2;
    // Newton on the full 3x3 system in double: removes the error of the cubic's
    // coefficients, so the round trip is at rounding level.
    for (int it = 0; it < 3; ++it) {
      const Vec3 N = f.n0 + u * f.N1 + v * f.N2;
      const Vec3 r = f.v0 + u * f.E1 + v * f.E2 + z * N - p;
      Mat3 J;
      J.col(0) = f.E1 + z * f.N1;
      J.col(1) = f.E2 + z * f.N2;
      J.col(2) = N;
      const Vec3 step = J.partialPivLu().solve(r);
      if (!step.allFinite()) break;
      u -= step[0];
      v -= step[1];
      z -= step[2];
      if (step.norm() <= 1e-17 * (1 + std::abs(u) + std::abs(v)) + 1e-17 * std::abs(z)) break;
    }
    if (!std::isfinite(u) || !std::isfinite(v) || !std::isfinite(z)) continue;
    // Newton must have converged to a solution, not wandered off (scale-relative residual).
    const Vec3 res = f.v0 + u * f.E1 + v * f.E2 + z * (f.n0 + u * f.N1 + v * f.N2) - p;
    const double len = f.E1.norm() + f.E2.norm() + (p - f.v0).norm();
    if (res.norm() > 1e-9 * len) continue;
    if (std::abs(z) > zmax * ext) continue;
    const Vec3 b(1 - u - v, u, v);
    const double mb = b.minCoeff();
    // Most interior root first, then the smaller |z| (a second valid root would mean
    // the shell is not a bijection here; the rule keeps the choice deterministic).
    if (!best.found || mb > best.min_b || (mb == best.min_b && std::abs(z) < std::abs(best.z))) {
      best.found = true;
      best.b = b;
      best.z = z;
      best.min_b = mb;
    }
  }
  return best;
}

double min_dot(const Vec3& n, const std::vector<Vec3>& normals) {
  double m = 1e300;
  for (const Vec3& x : normals) m = std::min(m, n.dot(x));
  return m;
}

Vec3 most_visible_direction(const std::vector<Vec3>& normals, const Vec3& fallback) {
  // The optimum of max_n min_k n . n_k on the sphere is the centre of the smallest cap
  // containing the n_k: determined by one, two or three of them. Valences are small, so
  // all O(k^3) candidates are tried.
  Vec3 best = fallback;
  double best_val = fallback.norm() > 0 ? min_dot(fallback, normals) : -1e300;
  auto consider = [&](Vec3 c) {
    const double len = c.norm();
    if (!(len > 0)) return;
    c /= len;
    const double val = min_dot(c, normals);
    if (val > best_val) {
      best_val = val;
      best = c;
    }
  };
  const std::size_t k = normals.size();
  for (std::size_t a = 0; a < k; ++a) {
    consider(normals[a]);
    for (std::size_t b = a + 1; b < k; ++b) {
      consider(normals[a] + normals[b]);
      for (std::size_t c = b + 1; c < k; ++c) {
        Vec3 d = (normals[a] - normals[b]).cross(normals[a] - normals[c]);
        if (d.dot(normals[a]) < 0) d = -d;
        consider(d);
      }
    }
  }
  return best;
}

std::array<Vec3, 6> prism_points(const FaceFrame& f, double t) {
  const Vec3 v1 = f.v0 + f.E1, v2 = f.v0 + f.E2;
  const Vec3 n1 = f.n0 + f.N1, n2 = f.n0 + f.N2;
  return {f.v0 - t * f.n0, v1 - t * n1, v2 - t * n2, f.v0 + t * f.n0, v1 + t * n1, v2 + t * n2};
}

Box3 prism_box(const FaceFrame& f, double t) {
  // The prism {x(b, z): |z| <= t} lies in the convex hull of these six points, because
  // every z-slice is the triangle of three points on the segments v_k +- t n_k.
  Box3 box;
  for (const Vec3& q : prism_points(f, t)) {
    box.lo = box.lo.cwiseMin(q);
    box.hi = box.hi.cwiseMax(q);
  }
  return box;
}

}  // namespace strata::smooth_detail
