# kinematics: hand model (JSON), forward kinematics, Jacobians, inverse kinematics.
strata_add_module(kinematics PUBLIC_DEPS strata::geometry Eigen3::Eigen PRIVATE_DEPS nlohmann_json::nlohmann_json)
# Where default_hand_path() looks for data/hands/default.json (installed copy, then source tree).
if(TARGET strata_kinematics)
  get_target_property(_kin_type strata_kinematics TYPE)
  if(NOT _kin_type STREQUAL "INTERFACE_LIBRARY")
    target_compile_definitions(strata_kinematics PRIVATE
      STRATA_HAND_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/strata/hands"
      STRATA_HAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}/data/hands")
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/hands DESTINATION ${CMAKE_INSTALL_DATADIR}/strata)
  endif()
endif()
