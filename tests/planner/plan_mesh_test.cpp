// The planner on a meshed object (a tessellated egg) through the mesh's smooth chart.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "plan_checks.hpp"
#include "planner_fixture.hpp"
#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/tessellate.hpp"
#include "strata/kinematics/finger.hpp"
#include "physical_checks.hpp"
#include "strata/planner/object_scaling.hpp"
#include "strata/planner/palm_flows.hpp"

using namespace strata;

TEST(PlanMesh, TessellatedEggQuarterTurn) {
  const Egg egg;
  MeshObject mesh(tessellate(egg, 48, 96), "tessellated egg");
  ASSERT_TRUE(mesh.has_chart());
  PlanRequest r;
  r.axis = Vec3(0, 0, 1);
  r.angle = std::numbers::pi / 2;
  r.lift_height = default_lift_height(mesh);
  const Plan p = plan_manipulation(mesh, strata::test::test_hand(), r);
  const Trajectory t = realise(p, mesh, strata::test::test_hand());
  strata::test::check_physical(p, t, mesh, strata::test::test_hand(), 7);
  const Mat3 goal = Eigen::AngleAxisd(r.angle, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_LT(rotation_distance(p.final_rotation, goal), 1e-9);
  EXPECT_LT(t.max_fk_error, 1e-9);
  EXPECT_GE(t.min_contacts, 3);
  EXPECT_GT(t.min_joint_margin, 0);
  EXPECT_LT(t.max_joint_step, 0.05);
  // Contact tips stay on the mesh surface (closest-mode distance ~ 0).
  for (std::size_t k = 0; k < t.samples.size(); k += 97)
    for (const FingerSample& f : t.samples[k].fingers)
      if (f.contact)
        EXPECT_LT(std::abs(mesh.project(t.samples[k].R.transpose() * (f.tip - t.samples[k].p)).coords.z), 1e-9);
}

namespace {

// The CLI's set-up for a mesh file (app/plan_command.cpp): fitted to the egg's size, the default
// lift height.
struct FittedMeshTask {
  std::unique_ptr<Object> object;
  PlanRequest request;
  Plan plan;
  Trajectory trajectory;
};

FittedMeshTask fitted_mesh_task(const std::string& file, double angle, double friction) {
  FittedMeshTask t;
  t.object = fit_to_egg(make_object(std::string(STRATA_MESH_DIR) + "/" + file));
  t.request.angle = angle;
  t.request.friction = friction;
  t.request.lift_height = default_lift_height(*t.object);
  t.plan = plan_manipulation(*t.object, strata::test::test_hand(), t.request);
  t.trajectory = realise(t.plan, *t.object, strata::test::test_hand(), 0.01);
  return t;
}

}  // namespace

TEST(PlanMesh, EllipsoidMeshFullTurn) {
  // `strata plan --object ellipsoid.off --angle 360` used to fail: first no initial grasp (the
  // room over a 120-degree lookahead left no force-closure grasp), then stuck relocations (no
  // finger removable with mu = 0.5). Planned now by the shorter initial lookahead and the
  // keep-relocatable retry (docs/planner.md); every invariant is checked here independently.
  // With the fingers kept out of the object (docs/planner.md, "Collision checks") mu = 0.5 leaves
  // no force-closure hold grasp halfway round (measured: stuck at 49.9 %); mu = 0.8 turns it fully.
  const FittedMeshTask t = fitted_mesh_task("ellipsoid.off", 2 * std::numbers::pi, 0.8);
  const Plan& p = t.plan;
  EXPECT_GE(p.summary.relocations, 2);
  EXPECT_LT(p.final_state.head<3>().norm(), 1e-9);
  EXPECT_GE(p.summary.min_epsilon, t.request.min_epsilon);
  strata::test::check_plan_invariants(p, t.trajectory, *t.object, strata::test::test_hand(), t.request);
  strata::test::check_physical(p, t.trajectory, *t.object, strata::test::test_hand(), 3);
  std::printf("ellipsoid.off 360 deg: %d relocations, %zu segments, eps_min %.4g, margin_min %.4g rad\n",
              p.summary.relocations, p.segments.size(), p.summary.min_epsilon, p.summary.min_joint_margin);
}

// A fitted mesh projects a batch through the mesh's own batch path: the same answers as one
// point at a time, bit for bit (seeded points around it; for smooth mode, points inside the
// shell: each closest point moved along its normal by up to half the shell's reach). 5000 points:
// more than MeshProjector::closest_each's 4096, so the batch runs in Morton order and adds each
// answer's chart and (u, v) on the worker threads. Smooth mode: the first 500 near points (of
// 5000, one lies outside the shell though closer to the mesh than its half-thickness, where the
// interpolated normal is shorter than 1: docs/smooth-shell.md, "The inverse", step 6).
TEST(ScaledObject, BatchProjectionEqualsOnePointAtATime) {
  const auto object = fit_to_egg(make_object(std::string(STRATA_MESH_DIR) + "/fandisk.off", "atlas"));
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<double> coord(-1.6, 1.6), unit(-1, 1);
  std::vector<Vec3> far(5000), near;
  for (Vec3& p : far) p = Vec3(coord(rng), coord(rng), coord(rng));
  const double reach = std::min(object->reach(ProjectionMode::smooth).outside, object->reach(ProjectionMode::smooth).inside);
  for (const Projection& p : object->project_all(far)) near.push_back(p.point + 0.5 * reach * unit(rng) * p.normal);
  near.resize(500);
  for (const auto& [points, mode] : {std::pair{far, ProjectionMode::closest}, std::pair{near, ProjectionMode::smooth}}) {
    const std::vector<Projection> batch = object->project_all(points, mode);
    ASSERT_EQ(batch.size(), points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const Projection one = object->project(points[k], mode);
      EXPECT_EQ(batch[k].coords.z, one.coords.z) << k;
      EXPECT_EQ(batch[k].coords.u, one.coords.u) << k;
      EXPECT_EQ(batch[k].coords.v, one.coords.v) << k;
      EXPECT_EQ(batch[k].coords.chart, one.coords.chart) << k;
      EXPECT_EQ(batch[k].point, one.point) << k;
      EXPECT_EQ(batch[k].face, one.face) << k;
      EXPECT_EQ(batch[k].normal, one.normal) << k;
      EXPECT_EQ(batch[k].has_uv, one.has_uv) << k;
      EXPECT_EQ(batch[k].barycentric, one.barycentric) << k;
      EXPECT_EQ(batch[k].ties, one.ties) << k;
    }
  }
}

// An object that counts its batch calls (and answers them as Object's default loop does).
class CountingSphere : public Object {
 public:
  mutable int batches = 0;
  std::string name() const override { return sphere_.name(); }
  Box3 bounds() const override { return sphere_.bounds(); }
  bool has_chart() const override { return true; }
  ChartDomain domain() const override { return sphere_.domain(); }
  Projection project(const Vec3& p, ProjectionMode mode) const override { return sphere_.project(p, mode); }
  void project_each(std::span<const Vec3> points, ProjectionMode mode, const ProjectionSink& sink) const override {
    ++batches;
    Object::project_each(points, mode, sink);
  }
  Lifted lift(const SurfaceCoords& c, ProjectionMode mode) const override { return sphere_.lift(c, mode); }
  Reach reach(ProjectionMode mode) const override { return sphere_.reach(mode); }

 private:
  Sphere sphere_{1.0};
};

// ScaledObject hands a batch to the inner object's own batch path, once, in the inner frame.
TEST(ScaledObject, BatchGoesToTheInnerBatchPath) {
  auto inner = std::make_unique<CountingSphere>();
  const CountingSphere& counter = *inner;
  const ScaledObject scaled(std::move(inner), 2.0, Vec3(0.5, 0, 0));
  const std::vector<Projection> out = scaled.project_all({Vec3(3, 0, 0), Vec3(-2, 0, 0)});
  EXPECT_EQ(counter.batches, 1);
  ASSERT_EQ(out.size(), 2u);
  // x' = 2 (x - c), c = (0.5, 0, 0): the unit sphere becomes one of radius 2 about (-1, 0, 0).
  EXPECT_NEAR(out[0].coords.z, 2.0, 1e-15);
  EXPECT_NEAR((out[0].point - Vec3(1, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(out[1].coords.z, -1.0, 1e-15);
  EXPECT_NEAR((out[1].point - Vec3(-3, 0, 0)).norm(), 0, 1e-15);
}
