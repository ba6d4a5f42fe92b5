#include "strata/planner/plan_request.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "strata/geometry/error.hpp"

namespace strata {
namespace {

void positive(double value, const char* name, const char* meaning) {
  require(std::isfinite(value) && value > 0,
          std::string(name) + " must be a finite number > 0 (" + meaning + "), got " + std::to_string(value));
}

// The goal motion is cut into local steps of at most max_step_angle and max_step_length
// (planner.cpp); each costs IK and grasp checks, so a goal that needs more steps than this
// cannot be planned in reasonable time (--translate 1e300 used to run without end). The
// default task plans at ~2 ms a step (docs/planner.md), so 10^4 steps is tens of seconds to
// minutes; docs/planner.md, "Request limits".
constexpr double kMaxLocalSteps = 1e4;

std::string g(double x) {  // short form for messages: 1e+300, not 301 digits
  std::ostringstream s;
  s << x;
  return s.str();
}

}  // namespace

void validate_request(const PlanRequest& r) {
  require(r.axis.allFinite(), "rotation axis must have finite components");
  require(r.axis.norm() > 1e-12, "rotation axis must be non-zero (e.g. --axis 1,1,1)");
  require(std::isfinite(r.angle), "rotation angle must be a finite number");
  require(r.translation.allFinite(), "translation must have finite components");
  positive(r.lift_height, "lift height h", "fingertips lift to z = h while relocating");
  positive(r.max_distance_queries, "max distance queries", "the planner's search budget");
  positive(r.time_limit, "time limit", "seconds the planner may search");
  positive(r.friction, "friction coefficient mu", "Coulomb friction of the fingertips");
  require(r.cone_edges >= 3 && r.cone_edges <= 64, "friction cone edges must be between 3 and 64");
  require(std::isfinite(r.joint_margin) && r.joint_margin >= 0, "joint margin must be a finite number >= 0 (radians)");
  require(std::isfinite(r.min_epsilon) && r.min_epsilon > 0, "minimum epsilon must be a finite number > 0");
  positive(r.max_step_angle, "max step angle", "largest rotation of one local step, radians");
  require(r.max_step_angle <= 1.4, "max step angle must be at most 1.4 rad (80 degrees) so that the palm-axis "
                                   "decomposition of a step stays well conditioned");
  positive(r.max_step_length, "max step length", "largest translation of one local step");
  const double angle_steps = std::abs(r.angle) / r.max_step_angle;
  require(angle_steps <= kMaxLocalSteps,
          "rotation angle " + g(r.angle) + " rad needs " + g(std::ceil(angle_steps)) +
              " local steps of at most " + g(r.max_step_angle) +
              " rad; the planner takes at most 10000 (|angle| <= 10000 x max step angle)");
  const double length_steps = r.translation.stableNorm() / r.max_step_length;
  require(length_steps <= kMaxLocalSteps,
          "translation of length " + g(r.translation.stableNorm()) + " needs " +
              g(std::ceil(length_steps)) + " local steps of at most " +
              g(r.max_step_length) +
              "; the planner takes at most 10000 (|translation| <= 10000 x max step length)");
  positive(r.angular_speed, "angular speed", "peak rad/s of rotation flows");
  positive(r.linear_speed, "linear speed", "peak speed of translation and lift flows");
  positive(r.chart_speed, "chart speed", "peak speed of u and v flows");
  positive(r.min_segment_duration, "minimum segment duration", "seconds");
  positive(r.dt, "dt", "sampling period in seconds");
  for (std::size_t i = 0; i < r.initial_contacts.size(); ++i)
    require(r.initial_contacts[i].allFinite(),
            "initial contact of finger " + std::to_string(i + 1) + " must be finite (u, v)");
}

}  // namespace strata
