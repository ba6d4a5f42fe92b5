# geometry: analytic surfaces, triangle meshes, (u, v, z) projection and lift, charts.
# CGAL and Embree stay private: public headers depend on Eigen only.
strata_add_module(geometry
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS CGAL::CGAL embree TBB::tbb)

# The caches of built projectors and of disk parameterisations (src/mesh/projector_cache.cpp,
# src/charts/chart_cache.cpp) read back only what this very code would compute: their files carry
# a hash of the module's sources, the compiler, its flags and the libraries' versions, and a file
# with another is a miss. CMake re-runs (and the hash changes) when one of the sources changes.
file(GLOB_RECURSE strata_cache_sources CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/src/*.hpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp")
list(SORT strata_cache_sources)
string(TOUPPER "${CMAKE_BUILD_TYPE}" strata_build_type)
set(strata_cache_text "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${strata_build_type}}
  CGAL ${CGAL_VERSION} Eigen ${Eigen3_VERSION} Embree ${embree_VERSION} TBB ${TBB_VERSION}")
foreach(f IN LISTS strata_cache_sources)
  file(SHA256 "${f}" h)
  string(APPEND strata_cache_text " ${h}")
endforeach()
string(SHA256 strata_cache_fingerprint "${strata_cache_text}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${strata_cache_sources})
set_source_files_properties(src/mesh/projector_cache.cpp src/charts/chart_cache.cpp PROPERTIES
  COMPILE_DEFINITIONS "STRATA_CACHE_FINGERPRINT=\"${strata_cache_fingerprint}\"")
