# kinematics: hand model (JSON), forward kinematics, Jacobians, inverse kinematics.
strata_add_module(kinematics PUBLIC_DEPS strata::geometry Eigen3::Eigen PRIVATE_DEPS nlohmann_json::nlohmann_json)
