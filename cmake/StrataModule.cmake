# strata_add_module(<name> [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per module: sources are <name>/src/**/*.cpp, public headers
# <name>/include/strata/<name>/*.hpp. Exported as strata::<name>.
function(strata_add_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  if(NOT sources)
    # A module still being written: header-only until its first .cpp lands.
    add_library(strata_${name} INTERFACE)
    add_library(strata::${name} ALIAS strata_${name})
    target_include_directories(strata_${name} INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
    target_link_libraries(strata_${name} INTERFACE ${ARG_PUBLIC_DEPS})
    return()
  endif()
  add_library(strata_${name} ${sources})
  add_library(strata::${name} ALIAS strata_${name})
  set_target_properties(strata_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME strata_${name})
  target_include_directories(strata_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Private headers are included from the module's src/ root ("internal/edge_sides.hpp"), so
  # that sources can be grouped in subfolders by concept.
  target_include_directories(strata_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(strata_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  target_compile_options(strata_${name} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  install(TARGETS strata_${name} EXPORT strataTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
