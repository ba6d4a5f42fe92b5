# planner: flows, time scaling, relocation, grasp quality, realisation (Algorithm 1).
find_package(Qhull REQUIRED)
strata_add_module(planner
  PUBLIC_DEPS strata::fictitious strata::kinematics strata::geometry Eigen3::Eigen
  PRIVATE_DEPS Qhull::qhull_r TBB::tbb nlohmann_json::nlohmann_json)
