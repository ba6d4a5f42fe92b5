// Shell half-thickness of the smooth shell map (docs/smooth-shell.md, "The shell"):
//  - Jacobian bound: det(dx/db1, dx/db2, dx/dz) is linear in b for fixed z, so it is
//    positive on a prism iff det(E1 + zN1, E2 + zN2, n_k) > 0 for k = 0, 1, 2, three
//    quadratics in z; the smallest |root| over all faces bounds local injectivity.
//  - Overlap bound: prisms of faces sharing no vertex must stay disjoint; each prism
//    lies in the convex hull of its six corner points, hull disjointness is decided by
//    GJK and the largest disjoint thickness is found by bisection (hulls grow with t).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include <mutex>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "smooth_shell_detail.hpp"

namespace strata::smooth_detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kJacobianSafety = 0.5;  // keep the Jacobian away from 0: well-conditioned inverse
constexpr double kOverlapSafety = 0.9;   // the hull test is already conservative (hull contains prism)
constexpr double kCapFraction = 0.05;    // never more than 5 % of the bounding-box diagonal
constexpr double kDefectFraction = 0.01; // pairs touching below 1 % of their edge length are defects

// Shortest edge of a face: the length scale of "nearly touching".
double edge_scale(const FaceFrame& f) {
  return std::min({f.E1.norm(), f.E2.norm(), (f.E2 - f.E1).norm()});
}

double det3(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

// Smallest |z| > 0 with q0 + q1 z + q2 z^2 = 0 (q0 > 0), +inf if none.
double smallest_abs_root(double q0, double q1, double q2) {
  const double scale = std::max(std::abs(q1), std::abs(q2));
  if (!(scale > 0)) return kInf;
  if (std::abs(q2) <= 1e-15 * std::abs(q1)) return std::abs(q0 / q1);
  const double disc = q1 * q1 - 4 * q2 * q0;
  if (disc < 0) return kInf;
  const double q = -0.5 * (q1 + std::copysign(std::sqrt(disc), q1));
  double best = kInf;
  if (q != 0) {
    best = std::min(best, std::abs(q / q2));
    best = std::min(best, std::abs(q0 / q));
  }
  return best;
}

bool share_vertex(const std::array<int, 3>& a, const std::array<int, 3>& b) {
  for (int x : a)
    for (int y : b)
      if (x == y) return true;
  return false;
}

bool boxes_overlap(const Box3& a, const Box3& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

}  // namespace

ThicknessLimits compute_thickness(const TriangleMesh& mesh, const std::vector<FaceFrame>& frames,
                                  const std::vector<Vec3>& normals, double diagonal) {
  ThicknessLimits out;
  const int nf = static_cast<int>(frames.size());
  const auto skipped = [&](int f) { return frames[f].degenerate || frames[f].folded; };

  // Jacobian bound of each face, then the smallest over the faces sharing a vertex with it: a
  // face's thickness stays below the Jacobian limit of every neighbour, so that two adjacent
  // prisms, each at its own height, lie inside the pair at the larger height, where both
  // Jacobians are positive (docs/smooth-shell.md, "Per-face thickness").
  std::vector<double> jac(nf, kInf);
  for (int f = 0; f < nf; ++f) {
    const FaceFrame& fr = frames[f];
    if (fr.folded) ++out.folded_faces;
    if (skipped(f)) continue;
    for (int k = 0; k < 3; ++k) {
      const Vec3& n = normals[mesh.faces[f][k]];
      const double q0 = det3(fr.E1, fr.E2, n);  // > 0: checked when the face was marked
      const double q1 = det3(fr.N1, fr.E2, n) + det3(fr.E1, fr.N2, n);
      const double q2 = det3(fr.N1, fr.N2, n);
      jac[f] = std::min(jac[f], smallest_abs_root(q0, q1, q2));
    }
  }
  out.jacobian = nf > 0 ? *std::min_element(jac.begin(), jac.end()) : kInf;
  std::vector<double> vertex_jac(mesh.vertices.size(), kInf);
  for (int f = 0; f < nf; ++f)
    for (int v : mesh.faces[f]) vertex_jac[v] = std::min(vertex_jac[v], jac[f]);
  std::vector<double> cap(nf, 0);
  for (int f = 0; f < nf; ++f) {
    if (skipped(f)) continue;
    double star = kInf;
    for (int v : mesh.faces[f]) star = std::min(star, vertex_jac[v]);
    cap[f] = std::min(kJacobianSafety * star, kCapFraction * diagonal);
  }

  // Overlap bound of each face: the smallest height at which its prism's hull meets the hull of a
  // vertex-disjoint face's prism at the same height, searched up to the face's cap / safety
  // (beyond it the bound does not matter). Faces are found through a BVH of the face boxes
  // queried with the prism box grown by the height (the other prism lies within it of its face).
  std::vector<Box3> boxes(nf);
  for (int f = 0; f < nf; ++f) boxes[f] = prism_box(frames[f], 0);
  BoxBvh bvh;
  bvh.build(boxes);
  const double eps = 1e-12 * diagonal;
  std::vector<double> face_limit(nf, 0);
  std::mutex defect_mutex;
  std::vector<std::pair<int, int>> defect_pairs;
  tbb::parallel_for(tbb::blocked_range<int>(0, nf), [&](const tbb::blocked_range<int>& range) {
    for (int i = range.begin(); i != range.end(); ++i) {
      if (skipped(i)) continue;
      double t = cap[i] / kOverlapSafety;
      Box3 query = prism_box(frames[i], t);
      query.lo.array() -= t;
      query.hi.array() += t;
      bvh.overlapping(query, [&](int j) {
        if (j == i || skipped(j) || share_vertex(mesh.faces[i], mesh.faces[j])) return;
        if (!boxes_overlap(prism_box(frames[i], t), prism_box(frames[j], t))) return;
        if (!hulls_intersect(prism_points(frames[i], t), prism_points(frames[j], t), eps)) return;
        // Defect pair: the triangles intersect or nearly touch (self-intersecting mesh,
        // closer than kDefectFraction of their edge length). No useful thickness exists
        // there; the pair is recorded, its faces reported, and it is left out of the bound.
        const double t_defect = kDefectFraction * std::min(edge_scale(frames[i]), edge_scale(frames[j]));
        if (t_defect >= t || hulls_intersect(prism_points(frames[i], t_defect), prism_points(frames[j], t_defect), eps)) {
          const std::lock_guard<std::mutex> lock(defect_mutex);
          defect_pairs.emplace_back(std::min(i, j), std::max(i, j));
          return;
        }
        double lo = t_defect, hi = t;
        for (int it = 0; it < 40; ++it) {
          const double mid = 0.5 * (lo + hi);
          if (hulls_intersect(prism_points(frames[i], mid), prism_points(frames[j], mid), eps))
            hi = mid;
          else
            lo = mid;
        }
        t = lo;
      });
      face_limit[i] = t;
    }
  });
  std::sort(defect_pairs.begin(), defect_pairs.end());
  defect_pairs.erase(std::unique(defect_pairs.begin(), defect_pairs.end()), defect_pairs.end());
  out.intersecting_pairs = static_cast<long>(defect_pairs.size());
  for (const auto& [a, b] : defect_pairs) out.defect_faces.push_back(a), out.defect_faces.push_back(b);
  std::sort(out.defect_faces.begin(), out.defect_faces.end());
  out.defect_faces.erase(std::unique(out.defect_faces.begin(), out.defect_faces.end()), out.defect_faces.end());

  out.face_thickness.assign(nf, 0);
  out.overlap = kInf;
  out.thickness = kInf;
  for (int f = 0; f < nf; ++f) {
    if (skipped(f)) continue;
    out.overlap = std::min(out.overlap, face_limit[f]);
    out.face_thickness[f] = std::min(cap[f], kOverlapSafety * face_limit[f]);
    out.thickness = std::min(out.thickness, out.face_thickness[f]);
  }
  if (out.thickness == kInf) out.thickness = 0;  // every face degenerate or folded
  return out;
}

// ---- boolean GJK on two point sets (support of the Minkowski difference a - b) ----
namespace {

struct Gjk {
  const std::array<Vec3, 6>& a;
  const std::array<Vec3, 6>& b;
  Vec3 support(const Vec3& d) const {
    int ia = 0, ib = 0;
    double ba = -kInf, bb = kInf;
    for (int k = 0; k < 6; ++k) {
      const double x = a[k].dot(d), y = b[k].dot(d);
      if (x > ba) { ba = x; ia = k; }
      if (y < bb) { bb = y; ib = k; }
    }
    return a[ia] - b[ib];
  }
};

bool same_dir(const Vec3& x, const Vec3& y) { return x.dot(y) > 0; }

// Simplex cases, newest point first (s[0]). Return true if the origin is enclosed.
bool do_line(std::array<Vec3, 4>& s, int& n, Vec3& d) {
  const Vec3 ab = s[1] - s[0], ao = -s[0];
  if (same_dir(ab, ao)) {
    d = ab.cross(ao).cross(ab);
    if (d.squaredNorm() == 0) return true;  // origin on the segment
  } else {
    n = 1;
    d = ao;
  }
  return false;
}

bool do_triangle(std::array<Vec3, 4>& s, int& n, Vec3& d) {
  const Vec3 a = s[0], b = s[1], c = s[2];
  const Vec3 ab = b - a, ac = c - a, ao = -a;
  const Vec3 abc = ab.cross(ac);
  if (same_dir(abc.cross(ac), ao)) {
    if (same_dir(ac, ao)) {
      s = {a, c, Vec3::Zero(), Vec3::Zero()};
      n = 2;
      d = ac.cross(ao).cross(ac);
      if (d.squaredNorm() == 0) return true;
      return false;
    }
    s = {a, b, Vec3::Zero(), Vec3::Zero()};
    n = 2;
    return do_line(s, n, d);
  }
  if (same_dir(ab.cross(abc), ao)) {
    s = {a, b, Vec3::Zero(), Vec3::Zero()};
    n = 2;
    return do_line(s, n, d);
  }
  const double side = abc.dot(ao);
  if (side > 0) {
    d = abc;
  } else if (side < 0) {
    s = {a, c, b, Vec3::Zero()};
    d = -abc;
  } else {
    return true;  // origin in the triangle
  }
  return false;
}

bool do_tetra(std::array<Vec3, 4>& s, int& n, Vec3& d) {
  const Vec3 a = s[0], b = s[1], c = s[2], e = s[3];
  const Vec3 ab = b - a, ac = c - a, ae = e - a, ao = -a;
  const Vec3 abc = ab.cross(ac), ace = ac.cross(ae), aeb = ae.cross(ab);
  if (same_dir(abc, ao)) {
    s = {a, b, c, Vec3::Zero()};
    n = 3;
    return do_triangle(s, n, d);
  }
  if (same_dir(ace, ao)) {
    s = {a, c, e, Vec3::Zero()};
    n = 3;
    return do_triangle(s, n, d);
  }
  if (same_dir(aeb, ao)) {
    s = {a, e, b, Vec3::Zero()};
    n = 3;
    return do_triangle(s, n, d);
  }
  return true;
}

}  // namespace

bool hulls_intersect(const std::array<Vec3, 6>& a, const std::array<Vec3, 6>& b, double eps) {
  const Gjk g{a, b};
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (int k = 0; k < 6; ++k) {
    ca += a[k];
    cb += b[k];
  }
  Vec3 d = ca - cb;
  if (d.squaredNorm() == 0) d = Vec3::UnitX();
  std::array<Vec3, 4> s;
  s[0] = g.support(d);
  int n = 1;
  d = -s[0];
  for (int it = 0; it < 64; ++it) {
    const double dn = d.norm();
    if (!(dn > 0)) return true;  // origin on the simplex: touching counts as intersecting
    d /= dn;
    const Vec3 p = g.support(d);
    // A support point that does not pass the origin by more than eps separates the hulls.
    if (p.dot(d) < -eps) return false;
    for (int k = n; k > 0; --k) s[k] = s[k - 1];
    s[0] = p;
    ++n;
    bool enclosed = false;
    if (n == 2) enclosed = do_line(s, n, d);
    else if (n == 3) enclosed = do_triangle(s, n, d);
    else enclosed = do_tetra(s, n, d);
    if (enclosed) return true;
  }
  return true;  // not proven disjoint: conservative
}

}  // namespace strata::smooth_detail
