#include "strata/planner/grasp_quality.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/SVD>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "strata/geometry/error.hpp"

namespace strata {
namespace {

// qhull reports precision problems of degenerate (flat) inputs on its error stream;
// those are expected here (they mean "no force closure"), so they go to /dev/null.
FILE* quiet_stream() {
  static FILE* sink = std::fopen("/dev/null", "w");
  return sink;
}

// Any unit vector orthogonal to n.
Vec3 orthogonal(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  return n.cross(a).normalized();
}

// Epsilon from qhull's hull of the columns of W with these options: min over facets of
// -offset (clamped at 0). ok = false on a qhull error, or (validate) if some point lies
// outside some facet by more than rounding (a wrong, non-convex unmerged hull).
struct HullEpsilon {
  bool ok = false;
  double epsilon = 0;
};

HullEpsilon hull_epsilon(const Eigen::MatrixXd& W, const char* options, bool validate) {
  std::vector<coordT> points(W.data(), W.data() + W.size());  // column-major: one point per column
  qhT qh_storage;
  qhT* qh = &qh_storage;
  QHULL_LIB_CHECK
  qh_zero(qh, quiet_stream());
  char flags[32];
  std::snprintf(flags, sizeof flags, "%s", options);
  const int exitcode = qh_new_qhull(qh, 6, static_cast<int>(W.cols()), points.data(), False, flags,
                                    nullptr, quiet_stream());
  HullEpsilon out;
  if (exitcode == 0) {
    // Facet hyperplanes: normal . x + offset = 0 with the hull on the negative side,
    // so the origin is strictly inside iff every offset is negative, and -offset is its distance.
    out.ok = true;
    out.epsilon = std::numeric_limits<double>::infinity();
    constexpr double kInsideTol = 1e-10;  // wrenches are O(1); rounding is ~1e-15
    facetT* facet;
    FORALLfacets {
      out.epsilon = std::min(out.epsilon, -facet->offset);
      if (!validate || !out.ok) continue;
      if (!facet->normal) {
        out.ok = false;
        continue;
      }
      const Eigen::Map<const Eigen::Matrix<double, 6, 1>> n(facet->normal);
      if (((n.transpose() * W).array() + facet->offset).maxCoeff() > kInsideTol) out.ok = false;
    }
    if (!(out.epsilon > 0)) out.epsilon = 0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return out;
}

// Cheap proof of "no force closure": a direction w with w . p < 0 for every wrench p puts the
// hull in an open half-space that misses the origin, so epsilon is exactly 0 without building
// the hull. Searched (it is found for most such grasps, never wrongly) by a normalised
// perceptron with decreasing steps, started at minus the mean wrench.
bool separating_direction(const Eigen::MatrixXd& W) {
  Eigen::Matrix<double, 6, 1> w = -W.rowwise().mean();
  for (int it = 0; it < 256; ++it) {
    const double wn = w.norm();
    if (!(wn > 0)) return false;
    Eigen::Index j = 0;
    if ((w.transpose() * W).maxCoeff(&j) < 0) return true;
    w = w / wn - W.col(j).normalized() / std::sqrt(it + 1.0);
  }
  return false;
}

}  // namespace

Eigen::MatrixXd contact_wrenches(const std::vector<GraspContact>& contacts, const Vec3& center,
                                 const GraspQualityOptions& options) {
  require(std::isfinite(options.friction) && options.friction > 0,
          "friction coefficient must be a finite number > 0");
  require(options.cone_edges >= 3, "the linearised friction cone needs at least 3 edges");
  require(std::isfinite(options.torque_scale) && options.torque_scale > 0,
          "torque scale must be a finite length > 0");
  const int k = options.cone_edges;
  Eigen::MatrixXd W(6, static_cast<Eigen::Index>(contacts.size()) * k);
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const Vec3& x = contacts[c].position;
    require(x.allFinite() && center.allFinite() && contacts[c].normal.allFinite(),
            "grasp contact positions and normals must be finite");
    const double nn = contacts[c].normal.norm();
    require(nn > 0, "grasp contact normal must be non-zero");
    const Vec3 n = contacts[c].normal / nn;
    const Vec3 t1 = orthogonal(n), t2 = n.cross(t1);
    for (int e = 0; e < k; ++e) {
      const double a = 2 * std::numbers::pi * e / k;
      // The finger pushes: unit normal force along the inward normal -n.
      const Vec3 f = -n + options.friction * (std::cos(a) * t1 + std::sin(a) * t2);
      const Eigen::Index col = static_cast<Eigen::Index>(c) * k + e;
      W.col(col).head<3>() = f;
      W.col(col).tail<3>() = (x - center).cross(f) / options.torque_scale;
    }
  }
  return W;
}

namespace {

// The cheap tests of ferrari_canny_epsilon that prove epsilon = 0 without a hull.
bool zero_without_hull(const Eigen::MatrixXd& W, const GraspQualityOptions& options) {
  if (W.cols() < 7) return true;  // a 6-D hull with the origin inside needs >= 7 points
  if (!options.merged_hull && separating_direction(W)) return true;
  // Flat wrench sets (rank < 6) cannot contain the origin in their interior. The scale
  // of the wrenches is about 1, so an absolute threshold is meaningful.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(W);
  return svd.singularValues()(5) < 1e-9;
}

}  // namespace

bool epsilon_is_zero_without_hull(const std::vector<GraspContact>& contacts, const Vec3& center,
                                  const GraspQualityOptions& options) {
  return zero_without_hull(contact_wrenches(contacts, center, options), options);
}

double ferrari_canny_epsilon(const std::vector<GraspContact>& contacts, const Vec3& center,
                             const GraspQualityOptions& options) {
  const Eigen::MatrixXd W = contact_wrenches(contacts, center, options);
  if (zero_without_hull(W, options)) return 0;

  // Fast path: qhull without pre-merging ('Q0'), about 3x faster than the default 6-D
  // exact pre-merges ('Qx'). Unmerged hulls may go wrong on nearly degenerate input, so the
  // result is accepted only if every point lies on the inner side of every facet (within
  // rounding); otherwise (or on a qhull precision error) the default merged hull decides.
  // Both give the same facet hyperplanes, so epsilon agrees to rounding (tested).
  if (!options.merged_hull) {
    const HullEpsilon fast = hull_epsilon(W, "qhull Q0", true);
    if (fast.ok) return fast.epsilon;
  }
  const HullEpsilon merged = hull_epsilon(W, "qhull", false);
  return merged.ok ? merged.epsilon : 0;
}

}  // namespace strata
