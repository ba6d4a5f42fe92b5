# Google Benchmark suites: one executable per bench_*.cpp. Comparisons with the tools a
# user would pick instead (CGAL AABB tree, raw Embree, Open3D, KDL) are built when found; FCPW when
# STRATA_FCPW_DIR points at its headers.
find_package(benchmark REQUIRED)
find_package(Open3D QUIET)
find_package(orocos_kdl QUIET)

# FCPW (issue #15), optional and never required: its rows in bench_projection are built only with
# -DSTRATA_FCPW_DIR=<a directory holding FCPW's include/ and its vendored deps/enoki/include>, as
# benchmarks/fetch-fcpw.sh leaves them. FCPW is compiled into its own shared library with its SIMD
# flags and hidden symbols (support/fcpw_scene.hpp); the rest of the benchmark keeps the project's flags.
set(STRATA_FCPW_DIR "" CACHE PATH "FCPW headers (include/, deps/enoki/include) for bench_projection's FCPW rows; empty: no FCPW rows")
set(STRATA_FCPW_FLAGS "-march=native" CACHE STRING "Compiler flags of the FCPW library only (FCPW's own build uses -march=native)")
set(STRATA_FCPW_SIMD_WIDTH "8" CACHE STRING "FCPW_SIMD_WIDTH: triangles per MBVH leaf, tested together (8: AVX/AVX2, 16: AVX-512)")
option(STRATA_FCPW_EIGHT_WIDE_BRANCHING "FCPW MBVH with 8 children per node (MBVH8) instead of 4" ON)
option(STRATA_FCPW_USE_ENOKI "Vectorised FCPW (MBVH, Enoki); OFF: FCPW's scalar BVH" ON)
if(STRATA_FCPW_DIR)
  if(NOT EXISTS "${STRATA_FCPW_DIR}/include/fcpw/fcpw.h")
    message(FATAL_ERROR "STRATA_FCPW_DIR=${STRATA_FCPW_DIR} has no include/fcpw/fcpw.h (run benchmarks/fetch-fcpw.sh)")
  endif()
  separate_arguments(fcpw_flags UNIX_COMMAND "${STRATA_FCPW_FLAGS}")
  add_library(strata_bench_fcpw SHARED ${CMAKE_CURRENT_SOURCE_DIR}/fcpw/fcpw_scene.cpp)
  target_include_directories(strata_bench_fcpw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/geometry/include
                                                       "${STRATA_FCPW_DIR}/include")
  target_link_libraries(strata_bench_fcpw PRIVATE Eigen3::Eigen)
  target_compile_options(strata_bench_fcpw PRIVATE ${fcpw_flags})
  target_compile_definitions(strata_bench_fcpw PRIVATE "STRATA_FCPW_FLAGS=\"${STRATA_FCPW_FLAGS}\"")
  set_target_properties(strata_bench_fcpw PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(STRATA_FCPW_USE_ENOKI)
    if(NOT EXISTS "${STRATA_FCPW_DIR}/deps/enoki/include/enoki/array.h")
      message(FATAL_ERROR "STRATA_FCPW_DIR=${STRATA_FCPW_DIR} has no deps/enoki/include (set STRATA_FCPW_USE_ENOKI=OFF for FCPW's scalar BVH)")
    endif()
    target_include_directories(strata_bench_fcpw PRIVATE "${STRATA_FCPW_DIR}/deps/enoki/include")
    target_compile_definitions(strata_bench_fcpw PRIVATE FCPW_USE_ENOKI FCPW_SIMD_WIDTH=${STRATA_FCPW_SIMD_WIDTH})
    if(STRATA_FCPW_EIGHT_WIDE_BRANCHING)
      target_compile_definitions(strata_bench_fcpw PRIVATE FCPW_USE_EIGHT_WIDE_BRANCHING)
    endif()
  endif()
  message(STATUS "bench_projection: FCPW rows from ${STRATA_FCPW_DIR} (${STRATA_FCPW_FLAGS})")
endif()

file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE strata::planner strata::geometry CGAL::CGAL embree TBB::tbb benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/*.hpp
  target_compile_definitions(${name} PRIVATE STRATA_MESH_DIR="${STRATA_MESH_DIR}" STRATA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             STRATA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(Open3D_FOUND)
    target_link_libraries(${name} PRIVATE Open3D::Open3D)
    target_compile_definitions(${name} PRIVATE STRATA_HAVE_OPEN3D=1)
  endif()
  if(name STREQUAL "bench_projection" AND TARGET strata_bench_fcpw)
    target_link_libraries(${name} PRIVATE strata_bench_fcpw)
    target_compile_definitions(${name} PRIVATE STRATA_HAVE_FCPW=1)
  endif()
  if(orocos_kdl_FOUND)
    target_include_directories(${name} PRIVATE ${orocos_kdl_INCLUDE_DIRS})
    target_link_libraries(${name} PRIVATE ${orocos_kdl_LIBRARIES})
    target_compile_definitions(${name} PRIVATE STRATA_HAVE_KDL=1)
  endif()
endforeach()

# The baseline of benchmarks/cli_throughput.sh: the raw-Embree command-line tool a user would write
# instead of `strata project` (not a Google Benchmark; timed as a whole process by the script).
add_executable(raw_embree_project ${CMAKE_CURRENT_SOURCE_DIR}/cli/raw_embree_project.cpp)
target_link_libraries(raw_embree_project PRIVATE embree TBB::tbb Eigen3::Eigen)
target_include_directories(raw_embree_project PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
