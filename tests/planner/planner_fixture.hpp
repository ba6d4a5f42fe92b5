#pragma once
// Shared by the planner tests: plans are made once per task and checked by many tests.
#include <map>
#include <memory>
#include <string>

#include "strata/geometry/object.hpp"
#include "strata/kinematics/hand.hpp"
#include "strata/planner/planner.hpp"
#include "strata/planner/trajectory.hpp"

namespace strata::test {

inline std::string default_hand_file() { return std::string(STRATA_SOURCE_DIR) + "/data/hands/default.json"; }

inline const Hand& test_hand() {
  static const Hand hand = load_hand(default_hand_file());
  return hand;
}

/// A planned and realised task.
struct Task {
  std::unique_ptr<Object> object;
  PlanRequest request;
  Plan plan;
  Trajectory trajectory;
};

/// Plans `request` on make_object(spec) with the default hand, once per name.
inline const Task& task(const std::string& name, const std::string& spec, const PlanRequest& request) {
  static std::map<std::string, std::unique_ptr<Task>> cache;
  auto& slot = cache[name];
  if (!slot) {
    auto t = std::make_unique<Task>();
    t->object = make_object(spec);
    t->request = request;
    t->plan = plan_manipulation(*t->object, test_hand(), request);
    t->trajectory = realise(t->plan, *t->object, test_hand());
    slot = std::move(t);
  }
  return *slot;
}

}  // namespace strata::test
