// The planner on real meshes whose chart is a disk parameterisation (CGAL mean-value map of the
// seam-cut mesh, docs/mesh-charts.md): `strata plan --object cow.off --angle 90` used to fail
// with "no initial grasp found". Cause: the chart's cell-centred (u, v) grid put its candidate
// contacts on a small part of the surface (the map squeezes most of a closed mesh into little
// of [0, 1]^2), and the initial-grasp ascent saw epsilon 0 everywhere. Now the candidates are
// spread over the surface itself and the graded search finds the grasp (docs/planner.md).
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>

#include "../../planner/src/planner_context.hpp"
#include "plan_checks.hpp"
#include "planner_fixture.hpp"
#include "strata/geometry/mesh.hpp"
#include "strata/geometry/mesh_object.hpp"
#include "physical_checks.hpp"
#include "time_limit.hpp"
#include "everyday_shapes.hpp"
#include <unistd.h>
#include "strata/planner/object_scaling.hpp"
#include "strata/planner/plan_job.hpp"
#include "strata/planner/planner.hpp"
#include "strata/planner/space_chart.hpp"

using namespace strata;

namespace {

// The CLI's set-up for a mesh file (app/plan_command.cpp): fitted to the egg's size, the default
// lift height.
struct MeshTask {
  std::unique_ptr<Object> object;
  PlanRequest request;
  Plan plan;
  Trajectory trajectory;
};

// file: in the CGAL data set, or an absolute path. chart: as make_object's ("auto": a disk
// parameterisation on a closed genus-0 mesh, an atlas on every other; "auto-atlas": what
// `strata plan --chart auto` builds first, texture, radial, else an atlas).
const MeshTask& mesh_task(const std::string& file, double angle_deg, const std::string& chart = "auto") {
  static std::map<std::string, std::unique_ptr<MeshTask>> cache;
  auto& slot = cache[file + "@" + std::to_string(angle_deg) + "@" + chart];
  if (!slot) {
    auto t = std::make_unique<MeshTask>();
    const std::string path = file.front() == '/' ? file : std::string(STRATA_MESH_DIR) + "/" + file;
    t->object = fit_to_egg(make_object(path, chart));
    t->request.angle = angle_deg * std::numbers::pi / 180;
    t->request.lift_height = default_lift_height(*t->object);
    t->request.time_limit = strata::test::test_time_limit();
    t->plan = plan_manipulation(*t->object, strata::test::test_hand(), t->request);
    t->trajectory = realise(t->plan, *t->object, strata::test::test_hand(), 0.002);
    slot = std::move(t);
  }
  return *slot;
}

// `kind`: what the object's name must say about its chart.
void expect_planned(const std::string& file, double angle_deg, const std::string& chart = "auto",
                    const std::string& kind = "chart parameterization") {
  const MeshTask& t = mesh_task(file, angle_deg, chart);
  ASSERT_NE(t.object->name().find(kind), std::string::npos) << t.object->name();
  const Plan& p = t.plan;
  EXPECT_GE(p.summary.relocations, 1);
  const auto m = strata::test::check_plan_invariants(p, t.trajectory, *t.object, strata::test::test_hand(), t.request, 3);
  const auto phys = strata::test::check_physical(p, t.trajectory, *t.object, strata::test::test_hand(), 3);
  std::printf("%s %g deg: physical: min link clearance %.3g, peak lift %.3g, leg clearance %.3g, min move %.3g, "
              "finger separation %.3g\n", file.c_str(), angle_deg, phys.min_link_clearance, phys.min_peak_lift,
              phys.min_leg_clearance, phys.min_move, phys.min_finger_separation);
  // Free fingertips move continuously and not faster than the planner's cap (kMaxFreeTipSpeed
  // at the peak of each chart flow), even where the chart squeezes the surface: measured
  // between consecutive realised samples, with 5 % for the sampled stretch.
  int chart_flows = 0;
  for (const Segment& s : p.segments)
    chart_flows += s.coordinate >= StateLayout::kPoseDim && StateLayout::which_of_index(s.coordinate) != 2;
  double tip_speed = 0;
  for (std::size_t k = 0; k + 1 < t.trajectory.samples.size(); ++k) {
    const TrajectorySample& a = t.trajectory.samples[k];
    const TrajectorySample& b = t.trajectory.samples[k + 1];
    if (b.t <= a.t) continue;
    for (std::size_t i = 0; i < a.fingers.size(); ++i)
      if (!a.fingers[i].contact && !b.fingers[i].contact)
        tip_speed = std::max(tip_speed, (b.fingers[i].tip - a.fingers[i].tip).norm() / (b.t - a.t));
  }
  EXPECT_LT(tip_speed, 1.05 * detail::kMaxFreeTipSpeed);
  std::printf("%s %.0f deg: %d relocations, %zu segments, duration %.2f s, eps_min %.4g (recomputed %.4g), "
              "margin_min %.4g rad, final error %.2g rad, max free tip speed %.2f, planning %.0f ms, %d chart flows\n",
              file.c_str(), angle_deg, p.summary.relocations, p.segments.size(), p.summary.duration,
              p.summary.min_epsilon, m.min_hold_epsilon, p.summary.min_joint_margin, m.final_rotation_error, tip_speed,
              1e3 * p.summary.planning_time, chart_flows);
}

// Relabellings in a plan: a finger's chart changing between two segments.
int relabellings(const Plan& p) {
  int count = 0;
  for (std::size_t k = 0; k + 1 < p.segments.size(); ++k)
    for (std::size_t i = 0; i < p.segments[k].charts.size(); ++i)
      count += p.segments[k].charts[i] != p.segments[k + 1].charts[i];
  return count;
}

// Whether the invariant check of `plan` (t's trajectory) reports a failure containing `message`.
bool invariant_failure_contains(const Plan& plan, const MeshTask& t, const std::string& message) {
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
    strata::test::check_plan_invariants(plan, t.trajectory, *t.object, strata::test::test_hand(), t.request, 1000);
  }
  for (int k = 0; k < failures.size(); ++k)
    if (std::string(failures.GetTestPartResult(k).message()).find(message) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(PlanParameterisedMesh, CowQuarterTurn) { expect_planned("cow.off", 90); }

// The issue's task on cow.off: 360 degrees about [1 1 1], on the atlas that `strata plan` uses
// (on the disk parameterisation the search runs out of budget since legs may no longer leave
// the chart's image). Chart legs are cut into flows timed by their own stretch where that saves
// time (on the disk chart the plan lasted 7669 s when each leg was one flow timed by its
// largest stretch).
TEST(PlanParameterisedMesh, CowFullTurn) {
  expect_planned("cow.off", 360, "atlas", "atlas of");
  const Plan& p = mesh_task("cow.off", 360, "atlas").plan;
  EXPECT_LT(p.summary.duration, 300.0);
  // Every flow of a cut leg is one input, and its pieces follow on without a jump.
  int cut = 0;
  for (std::size_t k = 0; k + 1 < p.segments.size(); ++k) {
    const Segment &a = p.segments[k], &b = p.segments[k + 1];
    if (a.coordinate == b.coordinate && a.relocation >= 0 && a.relocation == b.relocation &&
        StateLayout::which_of_index(a.coordinate) != 2) {
      ++cut;
      EXPECT_EQ(b.start, a.start + a.delta);
    }
  }
  EXPECT_GT(cut, 0);
}

// fandisk.off at 90 degrees is not planned since the fingers are kept out of the object (stuck
// at 79-82 %; docs/planner.md, "Known limitations"); cow.off at 180 degrees is again (since the
// gait search), and 360 is the test above.

// 75k triangles (its chart takes ~3 s to build); its relocations need the staircase paths.
// bunny00.off turned by 180 degrees gets stuck at 58 % since the fingers are kept out of the
// object (docs/planner.md, "Known limitations"); 90 degrees is planned.
TEST(PlanParameterisedMesh, BunnyQuarterTurn) { expect_planned("bunny00.off", 90); }

TEST(PlanParameterisedMesh, SurfaceSpreadCandidatesCoverTheSurface) {
  // The evidence for the cause, measured: on cow.off the chart grid leaves much of the surface
  // without a candidate nearby, the surface-spread candidates do not. Reference: 4000 seeded
  // area-weighted random points of the mesh's own triangles (fitted as fit_to_egg does); for
  // each, the distance to the nearest candidate.
  const std::string file = std::string(STRATA_MESH_DIR) + "/cow.off";
  const MeshObject raw(file);
  const double scale = egg_fit_scale(raw);
  const Vec3 centre = raw.bounds().center();
  const auto cow = fit_to_egg(make_object(file));
  PlanRequest r;
  const detail::PlannerContext grid(*cow, strata::test::test_hand(), r, detail::CandidateSource::chart_grid);
  const detail::PlannerContext spread(*cow, strata::test::test_hand(), r, detail::CandidateSource::surface_spread);
  ASSERT_EQ(detail::preferred_candidates(cow->domain()), detail::CandidateSource::surface_spread);
  const TriangleMesh& mesh = raw.mesh();
  std::vector<double> cumulative;
  double area = 0;
  for (const auto& f : mesh.faces) {
    const Vec3 &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]], &c = mesh.vertices[f[2]];
    area += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(area);
  }
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Vec3> pts;
  for (int k = 0; k < 4000; ++k) {
    const std::size_t f = static_cast<std::size_t>(
        std::lower_bound(cumulative.begin(), cumulative.end(), unit(rng) * area) - cumulative.begin());
    double s = unit(rng), t = unit(rng);
    if (s + t > 1) s = 1 - s, t = 1 - t;
    const auto& tri = mesh.faces[std::min(f, mesh.faces.size() - 1)];
    const Vec3 x = mesh.vertices[tri[0]] + s * (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]) +
                   t * (mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
    pts.push_back(scale * (x - centre));
  }
  auto gaps = [&](const std::vector<detail::SurfaceSample>& cands) {
    std::vector<double> d;
    for (const Vec3& x : pts) {
      double best = INFINITY;
      for (const auto& c : cands) best = std::min(best, (c.point - x).norm());
      d.push_back(best);
    }
    std::sort(d.begin(), d.end());
    return std::make_pair(d.back(), d[d.size() * 95 / 100]);  // worst and 95th percentile
  };
  const auto [grid_worst, grid_p95] = gaps(grid.candidates);
  const auto [spread_worst, spread_p95] = gaps(spread.candidates);
  std::printf("cow.off (surface area %.2f) candidates to 4000 area-weighted points: chart grid %zu, worst %.3f, "
              "95%% %.3f; surface spread %zu, worst %.3f, 95%% %.3f\n",
              area * scale * scale, grid.candidates.size(), grid_worst, grid_p95, spread.candidates.size(),
              spread_worst, spread_p95);
  EXPECT_LT(spread_p95, 0.5 * grid_p95);
  EXPECT_LT(spread_worst, grid_worst);
  // Every surface-spread candidate lies on the surface, at its own (u, v).
  for (const auto& s : spread.candidates) {
    const Projection pr = cow->project(s.point);
    EXPECT_LT(std::abs(pr.coords.z), 1e-9);
    const Lifted l = cow->lift({s.uv.x(), s.uv.y(), 0}, ProjectionMode::smooth);
    EXPECT_LT((l.point - s.point).norm(), 1e-12);
  }
  // The latitude/longitude grid stays the first choice on the egg (its plan is unchanged).
  EXPECT_EQ(detail::preferred_candidates(make_object("egg")->domain()), detail::CandidateSource::chart_grid);
}

// Atlases (docs/planner.md, "Atlases"): every finger's (u, v) carry their chart, and a free
// finger is relabelled into another chart of the atlas while lifted. check_plan_invariants checks
// that a relabelling is only of a free finger and keeps its point (1e-9 of the diagonal), and
// check_physical that the links stay out of the object.
// elephant.off has genus 3: no single chart, an atlas of 82 (docs/mesh-charts.md).
TEST(PlanAtlas, GenusThreeElephantQuarterTurn) {
  expect_planned("elephant.off", 90, "auto", "atlas of");
  const MeshTask& t = mesh_task("elephant.off", 90);
  EXPECT_GT(t.plan.chart_count, 1);
  // The realised samples carry the plan's labels: the initial charts first, the last segment's last.
  const auto charts_of = [](const TrajectorySample& s) {
    std::vector<int> c;
    for (const FingerSample& f : s.fingers) c.push_back(f.chart);
    return c;
  };
  EXPECT_EQ(charts_of(t.trajectory.samples.front()), t.plan.initial_charts);
  EXPECT_EQ(charts_of(t.trajectory.samples.back()), t.plan.segments.back().charts);
  // A copy keeps the chart count (trajectory.csv's chart columns depend on it).
  const Trajectory copy = t.trajectory;
  EXPECT_EQ(copy.chart_count, t.plan.chart_count);
}

// fandisk.off on its atlas turns fully round (on its disk parameterisation the search stops at
// 75.5 %: docs/planner.md); its relocations change charts.
TEST(PlanAtlas, FandiskFullTurn) {
  expect_planned("fandisk.off", 360, "atlas", "atlas of");
  const Plan& p = mesh_task("fandisk.off", 360, "atlas").plan;
  EXPECT_GT(relabellings(p), 0);
  std::printf("fandisk.off 360 deg on its atlas: %d relabellings\n", relabellings(p));
}

// bunny00.off turns fully round (issue 11's reach list). On the surface it stopped at 33.3 %: the
// finger that could not follow reaches its better contacts only lifted, in islands that no move
// over the surface joins (docs/planner.md, "Known limitations"). Now such a relocation moves
// through the space chart (space_chart.hpp), under every rule the other relocations follow:
// expect_planned checks the invariants (the relabellings into and out of the space chart keep
// the fingertip where it is), the physical rules on the rebuilt links and the free tip speed.
TEST(PlanAtlas, Bunny00FullTurnThroughSpace) {
  expect_planned("bunny00.off", 360, "atlas", "atlas of");
  const MeshTask& t = mesh_task("bunny00.off", 360, "atlas");
  int space_flows = 0;
  for (const Segment& s : t.plan.segments)
    if (s.coordinate >= StateLayout::kPoseDim &&
        s.charts[static_cast<std::size_t>(StateLayout::finger_of_index(s.coordinate))] == kSpaceChart) {
      EXPECT_GE(s.relocation, 0) << "a space-chart flow outside a relocation";
      ++space_flows;
    }
  EXPECT_GT(space_flows, 0);
  // A fingertip in the space chart sits at o + (u, v, z) in the object frame (its joints' FK), in
  // every sample, away from the surface.
  const SpaceChart space(*t.object);
  const double diag = t.object->bounds().diagonal();
  const Hand& hand = strata::test::test_hand();
  int samples = 0;
  double worst = 0;
  for (const TrajectorySample& s : t.trajectory.samples)
    for (std::size_t i = 0; i < s.fingers.size(); ++i)
      if (const FingerSample& f = s.fingers[i]; f.chart == kSpaceChart) {
        EXPECT_FALSE(f.contact);
        const Vec3 tip = s.R.transpose() * (fingertip(hand.fingers[i], f.q) - s.p);
        worst = std::max(worst, (tip - space.point(Vec3(f.u, f.v, f.z))).norm());
        ++samples;
      }
  EXPECT_GT(samples, 0);
  EXPECT_LT(worst, 1e-9 * diag);
  std::printf("bunny00.off 360 deg: %d space-chart flows, %d samples in the space chart\n", space_flows, samples);
}

// armadillo.off turns fully round too (it stopped at 38.5 %: a finger that could not lift off,
// and IK with no branch inside the limits on the legs over the surface).
TEST(PlanAtlas, ArmadilloFullTurn) { expect_planned("armadillo.off", 360, "atlas", "atlas of"); }

// Everyday genus-0 shapes users bring (issue 11): a bottle (its radial chart), a bean (concave
// on one side) and a box with rounded edges (both on their atlas) turn fully round, with the
// chart `strata plan` picks. A box with sharper edges (superellipsoid exponent 0.2) does not:
// docs/planner.md, "Known limitations".
namespace {
// The shape's OFF file in this process's scratch folder (removed at exit).
std::string everyday_shape(const std::string& name, const strata::test::ShapeFunction& f) {
  struct Scratch {
    std::filesystem::path dir = std::filesystem::temp_directory_path() / ("strata-shapes-" + std::to_string(::getpid()));
    ~Scratch() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static const Scratch scratch;
  std::filesystem::create_directories(scratch.dir);
  const auto path = scratch.dir / (name + ".off");
  if (!std::filesystem::exists(path)) strata::test::write_shape_off(path, f);
  return path.string();
}
}  // namespace

// A goal out of reach is reported where the search got furthest, not where the greedy first
// attempt stopped: armadillo turned 720 degrees, the first attempt stops after 19.3 % of the
// motion, the searching one after 74.7 % (finger 4 cannot follow there).
TEST(PlanAtlas, ArmadilloTwoTurnsIsReportedWhereTheSearchGotFurthest) {
  const auto object = fit_to_egg(make_object(std::string(STRATA_MESH_DIR) + "/armadillo.off", "atlas"));
  PlanRequest r;
  r.angle = 4 * std::numbers::pi;
  r.lift_height = default_lift_height(*object);
  r.time_limit = strata::test::test_time_limit();
  try {
    plan_manipulation(*object, strata::test::test_hand(), r);
    FAIL() << "armadillo turned 720 degrees was expected to be out of reach (it was not in December 2026)";
  } catch (const Error& e) {
    const std::string m = e.what();
    const std::string head = "goal not reachable: after ";
    ASSERT_EQ(m.rfind(head, 0), 0u) << m;
    EXPECT_GT(std::stod(m.substr(head.size())), 50.0) << m;
    EXPECT_NE(m.find(") cannot follow the next local step"), std::string::npos) << m;
  }
}

TEST(PlanEveryday, BottleFullTurn) {
  expect_planned(everyday_shape("bottle", strata::test::bottle()), 360, "auto-atlas", "chart radial");
}
TEST(PlanEveryday, BeanFullTurn) {
  expect_planned(everyday_shape("bean", strata::test::bean()), 360, "auto-atlas", "atlas of");
}
TEST(PlanEveryday, RoundedBoxFullTurn) {
  expect_planned(everyday_shape("rounded_box", strata::test::rounded_box(0.35)), 360, "auto-atlas", "atlas of");
}

// The relabelling check covers the space chart: a finger whose space coordinates are off by 1 %
// of the diagonal where it enters the space chart is reported as moved.
TEST(PlanAtlas, PlantedSpaceRelabellingThatMovesTheFingerFails) {
  const MeshTask& t = mesh_task("bunny00.off", 360, "atlas");
  Plan bad = t.plan;
  bool planted = false;
  for (std::size_t k = 1; k < bad.segments.size() && !planted; ++k)
    for (std::size_t i = 0; i < bad.segments[k].charts.size() && !planted; ++i)
      if (bad.segments[k].charts[i] == kSpaceChart && bad.segments[k - 1].charts[i] != kSpaceChart) {
        bad.segments[k].x0[finger_coordinate(static_cast<int>(i), 0)] += 0.01 * t.object->bounds().diagonal();
        planted = true;
      }
  ASSERT_TRUE(planted);
  EXPECT_TRUE(invariant_failure_contains(bad, t, "relabelling moves finger"));
}

// The relabelling check is not vacuous: a relabelled finger whose (u, v) in the new chart are
// off by 1 % of the chart is reported as moved.
TEST(PlanAtlas, PlantedRelabellingThatMovesTheFingerFails) {
  const MeshTask& t = mesh_task("fandisk.off", 360, "atlas");
  Plan bad = t.plan;
  bool planted = false;
  for (std::size_t k = 0; k + 1 < bad.segments.size() && !planted; ++k)
    for (std::size_t i = 0; i < bad.segments[k].charts.size() && !planted; ++i)
      if (bad.segments[k].charts[i] != bad.segments[k + 1].charts[i]) {
        // From the relabelling on, the finger's u in its new chart is shifted (the state stays
        // continuous after it, so only the relabelling itself is wrong).
        const int u = finger_coordinate(static_cast<int>(i), 0);
        const double shift = bad.segments[k + 1].x0[u] > 0.5 ? -0.01 : 0.01;
        for (std::size_t j = k + 1; j < bad.segments.size() && bad.segments[j].charts[i] == bad.segments[k + 1].charts[i]; ++j) {
          bad.segments[j].x0[u] += shift;
          if (bad.segments[j].coordinate == u) bad.segments[j].start += shift;
        }
        planted = true;
      }
  ASSERT_TRUE(planted) << "the plan has no relabelling";
  EXPECT_TRUE(invariant_failure_contains(bad, t, "relabelling moves finger")) << "the planted relabelling was not reported";
}

TEST(PlanAtlas, PlantedWrongChartInARelocationRecordFails) {
  const MeshTask& t = mesh_task("fandisk.off", 360, "atlas");
  ASSERT_FALSE(t.plan.relocations.empty());
  Plan bad = t.plan;
  Relocation& r = bad.relocations.front();
  r.to_chart = (r.to_chart + 1) % t.object->chart_count();  // the same (u, v), read in another chart
  EXPECT_TRUE(invariant_failure_contains(bad, t, "does not end at its 'to' contact"))
      << "the planted chart label was not reported";
}

// Explicit initial contacts are (u, v) of one chart: on an atlas they are refused in one line
// rather than read as points of chart 0.
TEST(PlanAtlas, ExplicitInitialContactsOnAnAtlasAreRefused) {
  const auto elephant = fit_to_egg(make_object(std::string(STRATA_MESH_DIR) + "/elephant.off"));
  PlanRequest r;
  r.angle = std::numbers::pi / 2;
  r.lift_height = default_lift_height(*elephant);
  r.initial_contacts = {Vec2(0.5, 0.5), Vec2(0.5, 0.5), Vec2(0.5, 0.5), Vec2(0.5, 0.5)};
  try {
    plan_manipulation(*elephant, strata::test::test_hand(), r);
    FAIL() << "expected strata::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("explicit initial contacts are (u, v) of one chart"), std::string::npos)
        << e.what();
  }
}

// `strata plan --chart auto` on a mesh whose atlas finds no plan: bull's atlas gets stuck at
// 62 deg of a 90 deg turn (PlanNotFound; cactus's, used here before, plans since the planner
// relocates earlier and routes staircases over the surface); run_plan then plans on its disk
// parameterisation, and that plan holds every invariant and physical rule on the object it names.
TEST(PlanJob, AtlasThatFindsNoPlanFallsBackToTheDiskParameterisation) {
  PlanJob job;
  job.object = std::string(STRATA_MESH_DIR) + "/bull.off";
  job.angle_deg = 90;
  job.dt = 0.002;
  job.time_limit = strata::test::test_time_limit();
  const PlanRun run = run_plan(prepare_plan(job));
  EXPECT_EQ(run.first_try_failure.rfind("goal not reachable", 0), 0u) << run.first_try_failure;
  EXPECT_NE(run.plan.object_name.find("chart parameterization"), std::string::npos) << run.plan.object_name;
  EXPECT_NE(run.setup.object->name().find("chart parameterization"), std::string::npos);
  EXPECT_GE(run.plan.summary.relocations, 1);
  strata::test::check_plan_invariants(run.plan, run.trajectory, *run.setup.object, run.setup.hand, run.setup.request, 3);
  strata::test::check_physical(run.plan, run.trajectory, *run.setup.object, run.setup.hand, 3);
}

// A time limit is no reason for a second try: the search stops with a plain strata::Error.
TEST(PlanJob, TimeLimitOnTheAtlasIsNotRetried) {
  PlanJob job;
  job.object = std::string(STRATA_MESH_DIR) + "/cactus.off";
  job.angle_deg = 90;
  job.time_limit = 0.05;
  try {
    run_plan(prepare_plan(job));
    FAIL() << "expected strata::Error";
  } catch (const PlanNotFound& e) {
    FAIL() << "a time limit was reported as PlanNotFound: " << e.what();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("planning stopped: the time limit of 0.05 s", 0), 0u) << e.what();
  }
}

// A genus-1 mesh has no disk parameterisation: its atlas's reason is the error, unchanged.
TEST(PlanJob, NoDiskParameterisationLeavesTheAtlasReason) {
  PlanJob job;
  job.object = std::string(STRATA_MESH_DIR) + "/knot1.off";
  job.angle_deg = 90;
  job.time_limit = strata::test::test_time_limit();
  try {
    run_plan(prepare_plan(job));
    FAIL() << "expected PlanNotFound";
  } catch (const PlanNotFound& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("no initial grasp found on object 'mesh knot1.off", 0), 0u) << m;
    EXPECT_EQ(m.find("disk parameterisation"), std::string::npos) << m;
  }
}
