# CGAL's mesh data set (Debian package libcgal-dev / libcgal-demo ships it as
# data.tar.gz). Real meshes for tests and benchmarks are unpacked once into the
# build tree; STRATA_MESH_DIR points at them.
set(STRATA_CGAL_DATA_TARBALL "" CACHE FILEPATH "CGAL data.tar.gz (auto-detected)")
if(NOT STRATA_CGAL_DATA_TARBALL)
  foreach(candidate /usr/share/doc/libcgal-dev/data.tar.gz /usr/share/doc/libcgal-demo/data.tar.gz)
    if(EXISTS ${candidate})
      set(STRATA_CGAL_DATA_TARBALL ${candidate} CACHE FILEPATH "" FORCE)
      break()
    endif()
  endforeach()
endif()
set(STRATA_MESH_DIR "${CMAKE_BINARY_DIR}/data/meshes")
if(STRATA_CGAL_DATA_TARBALL AND NOT EXISTS "${STRATA_MESH_DIR}/armadillo.off")
  message(STATUS "strata: unpacking CGAL meshes from ${STRATA_CGAL_DATA_TARBALL}")
  execute_process(COMMAND ${CMAKE_COMMAND} -E tar xzf ${STRATA_CGAL_DATA_TARBALL} data/meshes
                  WORKING_DIRECTORY ${CMAKE_BINARY_DIR} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(WARNING "strata: could not unpack ${STRATA_CGAL_DATA_TARBALL}")
  endif()
endif()
if(NOT EXISTS "${STRATA_MESH_DIR}/armadillo.off")
  message(WARNING "strata: CGAL mesh data set not found (install libcgal-dev); mesh tests will fail")
endif()
