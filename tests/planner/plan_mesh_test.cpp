// The planner on a meshed object (a tessellated egg) through the mesh's smooth chart.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numbers>

#include "planner_fixture.hpp"
#include "strata/geometry/analytic_surfaces.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "strata/geometry/tessellate.hpp"
#include "strata/kinematics/finger.hpp"
#include "strata/planner/palm_flows.hpp"

using namespace strata;

TEST(PlanMesh, TessellatedEggQuarterTurn) {
  const Egg egg;
  MeshObject mesh(tessellate(egg, 48, 96), "tessellated egg");
  ASSERT_TRUE(mesh.has_chart());
  PlanRequest r;
  r.axis = Vec3(0, 0, 1);
  r.angle = std::numbers::pi / 2;
  r.lift_height = 0.8 * mesh.reach(ProjectionMode::smooth).outside;  // the smooth shell is thin
  const Plan p = plan_manipulation(mesh, strata::test::test_hand(), r);
  const Trajectory t = realise(p, mesh, strata::test::test_hand());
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
