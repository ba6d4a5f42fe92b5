// Ferrari-Canny epsilon: known force-closure / non-force-closure grasps, and the hull
// distance checked against the support function over densely sampled directions.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "strata/geometry/error.hpp"
#include "strata/planner/grasp_quality.hpp"

using namespace strata;

namespace {

// Contacts on the unit sphere at these unit directions (outward normal = position).
std::vector<GraspContact> on_sphere(const std::vector<Vec3>& dirs) {
  std::vector<GraspContact> c;
  for (const Vec3& d : dirs) c.push_back({d.normalized(), d.normalized()});
  return c;
}

std::vector<GraspContact> tetrahedron() {
  return on_sphere({Vec3(1, 1, 1), Vec3(1, -1, -1), Vec3(-1, 1, -1), Vec3(-1, -1, 1)});
}

// min over sampled unit directions d of max_k d . w_k: an upper bound on epsilon that
// converges to it, computed without any hull.
double sampled_support_min(const Eigen::MatrixXd& W, int samples, std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    Eigen::Matrix<double, 6, 1> d;
    for (int k = 0; k < 6; ++k) d[k] = g(rng);
    d.normalize();
    // Local refinement by random perturbations (cheap pattern search).
    double h = (d.transpose() * W).maxCoeff();
    for (double step = 0.3; step > 1e-4; step *= 0.7)
      for (int it = 0; it < 8; ++it) {
        Eigen::Matrix<double, 6, 1> e = d;
        for (int k = 0; k < 6; ++k) e[k] += step * g(rng);
        e.normalize();
        const double he = (e.transpose() * W).maxCoeff();
        if (he < h) h = he, d = e;
      }
    best = std::min(best, h);
  }
  return best;
}

}  // namespace

TEST(GraspQuality, TwoContactsAreNeverForceClosure) {
  GraspQualityOptions o;
  EXPECT_EQ(ferrari_canny_epsilon(on_sphere({Vec3(1, 0, 0), Vec3(-1, 0, 0)}), Vec3::Zero(), o), 0);
}

TEST(GraspQuality, ContactsOnOneSideAreNotForceClosure) {
  // Three contacts at latitude 60 degrees: their normal forces all push down more than
  // friction (mu = 0.5) can compensate, so nothing resists a downward pull.
  std::vector<Vec3> d;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3;
    d.emplace_back(0.5 * std::cos(a), 0.5 * std::sin(a), std::sqrt(3.0) / 2);
  }
  GraspQualityOptions o;
  EXPECT_EQ(ferrari_canny_epsilon(on_sphere(d), Vec3::Zero(), o), 0);
}

TEST(GraspQuality, TetrahedralGraspIsForceClosureAndMatchesSupportFunction) {
  GraspQualityOptions o;
  o.friction = 0.5;
  const auto c = tetrahedron();
  const double eps = ferrari_canny_epsilon(c, Vec3::Zero(), o);
  ASSERT_GT(eps, 0);
  const Eigen::MatrixXd W = contact_wrenches(c, Vec3::Zero(), o);
  std::mt19937 rng(11);
  // The ball of radius eps is inside the hull: the support in every direction is >= eps.
  std::normal_distribution<double> g(0, 1);
  for (int s = 0; s < 20000; ++s) {
    Eigen::Matrix<double, 6, 1> d;
    for (int k = 0; k < 6; ++k) d[k] = g(rng);
    d.normalize();
    EXPECT_GE((d.transpose() * W).maxCoeff(), eps - 1e-12);
  }
  // And it touches the boundary: the smallest support found is eps (within the search accuracy).
  const double upper = sampled_support_min(W, 400, rng);
  EXPECT_GE(upper, eps - 1e-12);
  EXPECT_LT(upper, eps * 1.02);
}

TEST(GraspQuality, InscribedConeGivesALowerBoundAndFrictionHelps) {
  const auto c = tetrahedron();
  GraspQualityOptions o4, o8;
  o4.cone_edges = 4;
  o8.cone_edges = 8;
  const double e4 = ferrari_canny_epsilon(c, Vec3::Zero(), o4), e8 = ferrari_canny_epsilon(c, Vec3::Zero(), o8);
  EXPECT_GT(e4, 0);
  EXPECT_LE(e4, e8 + 1e-12);
  GraspQualityOptions lo = o8;
  lo.friction = 0.2;
  EXPECT_LT(ferrari_canny_epsilon(c, Vec3::Zero(), lo), e8);
}

TEST(GraspQuality, InvariantUnderTranslationNearlyUnderRotation) {
  // Translating the grasp with the object leaves epsilon unchanged exactly; rotating it also
  // turns the friction pyramids about the normals (their edges are fixed to the frame), so
  // epsilon changes only within the pyramid's inscription error (cos(pi/8) for 8 edges).
  const auto c = tetrahedron();
  GraspQualityOptions o;
  const double e0 = ferrari_canny_epsilon(c, Vec3::Zero(), o);
  const Vec3 p(0.3, -1, 2);
  std::vector<GraspContact> shifted, turned;
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (const auto& k : c) {
    shifted.push_back({p + k.position, k.normal});
    turned.push_back({p + R * k.position, R * k.normal});
  }
  EXPECT_NEAR(ferrari_canny_epsilon(shifted, p, o), e0, 1e-12);
  EXPECT_NEAR(ferrari_canny_epsilon(turned, p, o), e0, e0 * (1 - std::cos(std::numbers::pi / 8)));
}

TEST(GraspQuality, BadOptionsThrow) {
  GraspQualityOptions o;
  o.friction = 0;
  EXPECT_THROW(ferrari_canny_epsilon(tetrahedron(), Vec3::Zero(), o), Error);
  o.friction = 0.5;
  o.cone_edges = 2;
  EXPECT_THROW(ferrari_canny_epsilon(tetrahedron(), Vec3::Zero(), o), Error);
  o.cone_edges = 8;
  auto bad = tetrahedron();
  bad[0].position.x() = NAN;
  EXPECT_THROW(ferrari_canny_epsilon(bad, Vec3::Zero(), o), Error);
}

TEST(GraspQuality, FastPathAgreesWithMergedHullOnRandomGrasps) {
  // The default path (separating-direction shortcut, unmerged 'Q0' hull checked to contain
  // every point) against qhull's default merged hull, on seeded random grasps of 3 and 4
  // contacts on an ellipsoid (outward normals), both cone sizes: same force-closure verdict
  // and the same epsilon to rounding.
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> lat(-1.4, 1.4), lon(-std::numbers::pi, std::numbers::pi);
  const Vec3 axes(0.7, 1.0, 1.5);
  int closure = 0, none = 0;
  double worst = 0;
  for (int g = 0; g < 240; ++g) {
    std::vector<GraspContact> c;
    const int contacts = 3 + g % 2;
    for (int k = 0; k < contacts; ++k) {
      const double u = lat(rng), v = lon(rng);
      const Vec3 s(std::cos(u) * std::cos(v), std::cos(u) * std::sin(v), std::sin(u));
      c.push_back({axes.cwiseProduct(s), s.cwiseQuotient(axes).normalized()});
    }
    GraspQualityOptions fast;
    fast.cone_edges = g % 4 < 2 ? 8 : 4;
    fast.torque_scale = 1.5;
    GraspQualityOptions merged = fast;
    merged.merged_hull = true;
    const double ef = ferrari_canny_epsilon(c, Vec3::Zero(), fast), em = ferrari_canny_epsilon(c, Vec3::Zero(), merged);
    EXPECT_NEAR(ef, em, 1e-12) << "grasp " << g;
    worst = std::max(worst, std::abs(ef - em));
    if (em > 1e-9) {
      ++closure;
      EXPECT_GT(ef, 0) << "grasp " << g;
    } else {
      ++none;
    }
  }
  // Both kinds occur, so both paths were exercised.
  EXPECT_GT(closure, 20);
  EXPECT_GT(none, 20);
  std::printf("fast vs merged hull: %d force-closure, %d not, max |d eps| %.3g\n", closure, none, worst);
}
