# Google Benchmark suites: one executable per bench_*.cpp. Comparisons with the tools a
# user would pick instead (CGAL AABB tree, raw Embree, Open3D, KDL) are built when found.
find_package(benchmark REQUIRED)
find_package(Open3D QUIET)
find_package(orocos_kdl QUIET)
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
