cmake_minimum_required(VERSION 3.25)
project(strata VERSION 0.1.0 LANGUAGES CXX)

# strata: finger-relocation planning on a (u, v, z) projection kernel.
# Module graph (one target each, dependencies point one way):
#   geometry <- fictitious <- planner ;  kinematics <- planner ;  app -> planner ;  python -> planner

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRATA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STRATA_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(STRATA_BUILD_APP "Build the strata command-line tool" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(StrataModule)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

include(StrataData)
include(StrataPython)

add_subdirectory(geometry)
add_subdirectory(fictitious)
add_subdirectory(kinematics)
add_subdirectory(planner)
if(STRATA_BUILD_APP)
  add_subdirectory(app)
endif()

if(STRATA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STRATA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(STRATA_PYTHON)
  add_subdirectory(python)  # after enable_testing(): registers its pytest files with CTest
endif()

include(StrataInstall)
