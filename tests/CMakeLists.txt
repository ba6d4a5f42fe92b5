# One GoogleTest executable per module folder (tests/<module>/*.cpp), registered with CTest.
find_package(GTest REQUIRED)
include(GoogleTest)

function(strata_add_test_suite folder)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp")
  if(NOT sources)
    return()
  endif()
  set(target strata_${folder}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    STRATA_MESH_DIR="${STRATA_MESH_DIR}"
    STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STRATA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 1500)  # CTest's default
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${folder} TIMEOUT ${ARG_TIMEOUT})
endfunction()

strata_add_test_suite(geometry LIBS strata::geometry CGAL::CGAL embree TBB::tbb)
strata_add_test_suite(fictitious LIBS strata::fictitious)
strata_add_test_suite(kinematics LIBS strata::kinematics)
strata_add_test_suite(planner LIBS strata::planner)
if(STRATA_BUILD_APP)
  strata_add_test_suite(cli LIBS strata::planner nlohmann_json::nlohmann_json)
  if(TARGET strata_cli_tests)
    add_dependencies(strata_cli_tests strata)
    target_compile_definitions(strata_cli_tests PRIVATE STRATA_EXE="$<TARGET_FILE:strata>")
  endif()
  # The viewer in a real browser (chromium-headless-shell) and its PNGs (read with libpng).
  find_package(PNG REQUIRED)
  strata_add_test_suite(viewer LIBS nlohmann_json::nlohmann_json PNG::PNG)
  if(TARGET strata_viewer_tests)
    add_dependencies(strata_viewer_tests strata)
    target_compile_definitions(strata_viewer_tests PRIVATE STRATA_EXE="$<TARGET_FILE:strata>")
  endif()
  # The data-set sweeps (issue 10): every CGAL mesh through `strata project` (label sweep, one
  # test per file, part of the normal suite) and `strata plan` (label sweep_plan, longer; select
  # or exclude it with ctest -L / -LE sweep_plan).
  strata_add_test_suite(sweep LIBS strata::geometry TIMEOUT 120)
  strata_add_test_suite(sweep_plan LIBS nlohmann_json::nlohmann_json TIMEOUT 400)
  foreach(target strata_sweep_tests strata_sweep_plan_tests)
    add_dependencies(${target} strata)
    target_compile_definitions(${target} PRIVATE STRATA_EXE="$<TARGET_FILE:strata>")
  endforeach()
endif()

# The installed package works for another project: install into the build tree,
# then configure and build tests/consumer against it.
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DSTRATA_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
set_tests_properties(consumer_find_package PROPERTIES LABELS install TIMEOUT 600)

# Fuzzing (scripts/fuzz.sh): the seed corpus and the inputs fuzzers found problems with are
# replayed by strata_fuzz_tests in every build; the libFuzzer targets themselves need clang
# (-fsanitize=fuzzer) and are built only with STRATA_BUILD_FUZZERS=ON.
strata_add_test_suite(fuzz LIBS strata::planner)
option(STRATA_BUILD_FUZZERS "Build the libFuzzer targets (clang; see scripts/fuzz.sh)" OFF)
if(STRATA_BUILD_FUZZERS)
  file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/targets/fuzz_*.cpp")
  add_custom_target(strata_fuzzers)
  foreach(src ${fuzz_sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE strata::planner)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(strata_fuzzers ${name})
  endforeach()
endif()
