# The Python package strata: the compiled module strata._core (pybind11) plus the pure-Python
# files of python/strata, laid out together in <build>/python/strata so that
# PYTHONPATH=<build>/python imports the build tree's package.
set(STRATA_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(strata_python ${binding_sources})
target_link_libraries(strata_python PRIVATE strata::planner strata::geometry)
target_link_options(strata_python PRIVATE -Wl,--exclude-libs,ALL)
target_compile_options(strata_python PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(strata_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${STRATA_PYTHON_DIR}/strata)

# The .py files are copied (not linked) so that the build tree is self-contained; edits are
# picked up by the next build.
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/strata/*.py ${CMAKE_CURRENT_SOURCE_DIR}/strata/*.pyi
  ${CMAKE_CURRENT_SOURCE_DIR}/strata/py.typed)
set(copied)
foreach(file ${package_files})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${STRATA_PYTHON_DIR}/strata/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${file} ${STRATA_PYTHON_DIR}/strata/${name}
    DEPENDS ${file})
  list(APPEND copied ${STRATA_PYTHON_DIR}/strata/${name})
endforeach()
add_custom_target(strata_python_files ALL DEPENDS ${copied})
add_dependencies(strata_python strata_python_files)

# Installed into the interpreter's own package directory under the prefix ("lib", never the
# multiarch libdir: Python does not search that; Debian:
# <prefix>/lib/python3.X/dist-packages, which /usr/bin/python3 searches for prefix /usr/local).
if(Python3_SITEARCH MATCHES "dist-packages")
  set(site_dir dist-packages)
else()
  set(site_dir site-packages)
endif()
set(STRATA_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${site_dir}"
  CACHE STRING "Where cmake --install puts the package strata (relative to the prefix, or absolute)")
install(TARGETS strata_python LIBRARY DESTINATION ${STRATA_PYTHON_INSTALL_DIR}/strata)
install(FILES ${package_files} DESTINATION ${STRATA_PYTHON_INSTALL_DIR}/strata)

# pytest, one CTest test per file (they run in parallel under ctest -j). They compare with the
# command line, so they need it.
if(STRATA_BUILD_TESTS AND TARGET strata)
  # Built with AddressSanitizer (scripts/sanitize.sh), the extension module needs the sanitizer
  # runtimes loaded before any other library of the process, and the unsanitized python3 does
  # not load them: ASan stops at import ("ASan runtime does not come first in initial library
  # list"). Such builds give the pytest tests LD_PRELOAD of the compiler's own libasan (and
  # libubsan under -fsanitize=undefined), and PYTHONMALLOC=malloc so that ASan also sees the
  # Python objects the bindings hand out. Every other build's test environment is unchanged.
  set(python_test_env "PYTHONPATH=${STRATA_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;STRATA_EXE=$<TARGET_FILE:strata>;STRATA_MESH_DIR=${STRATA_MESH_DIR}")
  set(sanitizer_preload)
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
    list(APPEND sanitizer_preload asan)
  endif()
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
    list(APPEND sanitizer_preload ubsan)
  endif()
  if(sanitizer_preload)
    set(preload_paths)
    foreach(runtime ${sanitizer_preload})
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${runtime}.so
        OUTPUT_VARIABLE runtime_path OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(NOT IS_ABSOLUTE "${runtime_path}" OR NOT EXISTS "${runtime_path}")
        message(FATAL_ERROR "strata: sanitized build, but ${CMAKE_CXX_COMPILER} does not name lib${runtime}.so for the Python tests")
      endif()
      list(APPEND preload_paths ${runtime_path})
    endforeach()
    list(JOIN preload_paths ":" preload_paths)
    string(APPEND python_test_env ";LD_PRELOAD=${preload_paths};PYTHONMALLOC=malloc")
    message(STATUS "strata: the Python tests preload ${preload_paths} (sanitized build)")
  endif()
  file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(file ${test_files})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python_${name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${file}
      WORKING_DIRECTORY ${STRATA_PYTHON_DIR})
    set_tests_properties(python_${name} PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "${python_test_env}")
  endforeach()
endif()
