# CGAL's mesh data set. Debian ships it in the package libcgal-demo (not libcgal-dev), installed
# as /usr/share/doc/libcgal-dev/data.tar.gz. The tests and benchmarks read real meshes from it, so
# it is unpacked once into the build tree; STRATA_MESH_DIR points at them.
set(STRATA_CGAL_DATA_TARBALL "" CACHE FILEPATH "CGAL data.tar.gz (auto-detected)")
if(NOT STRATA_CGAL_DATA_TARBALL OR NOT EXISTS "${STRATA_CGAL_DATA_TARBALL}")
  unset(STRATA_CGAL_DATA_TARBALL CACHE)
  foreach(candidate /usr/share/doc/libcgal-dev/data.tar.gz /usr/share/doc/libcgal-demo/data.tar.gz)
    if(EXISTS ${candidate})
      set(STRATA_CGAL_DATA_TARBALL ${candidate} CACHE FILEPATH "CGAL data.tar.gz" FORCE)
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
    message(FATAL_ERROR "strata: could not unpack ${STRATA_CGAL_DATA_TARBALL} (${rc}); "
                        "reinstall the Debian package libcgal-demo")
  endif()
endif()
if(NOT EXISTS "${STRATA_MESH_DIR}/armadillo.off" AND (STRATA_BUILD_TESTS OR STRATA_BUILD_BENCHMARKS))
  message(FATAL_ERROR "strata: CGAL's mesh data set was not found; the tests and benchmarks need it. "
                      "Install the Debian package libcgal-demo (apt-get install libcgal-demo, or run "
                      "scripts/setup-debian.sh), pass -DSTRATA_CGAL_DATA_TARBALL=/path/to/data.tar.gz, or "
                      "configure with -DSTRATA_BUILD_TESTS=OFF -DSTRATA_BUILD_BENCHMARKS=OFF.")
endif()
