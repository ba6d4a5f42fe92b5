# The strata command line: parses arguments, calls the library, writes files.
find_package(CLI11 REQUIRED)
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The viewer page is its own file (app/viewer/viewer.html), compiled into the tool as a string.
set(viewer_header ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_template.hpp)
add_custom_command(OUTPUT ${viewer_header}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html -DOUTPUT=${viewer_header}
          -DNAME=viewer_template -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.html ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding app/viewer/viewer.html")
add_executable(strata ${app_sources} ${viewer_header})
target_include_directories(strata PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(strata PRIVATE strata::planner strata::geometry CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(strata PRIVATE -Wall -Wextra)
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(EXISTS "${STRATA_MESH_DIR}/armadillo.off" OR STRATA_CGAL_DATA_TARBALL)
  target_compile_definitions(strata PRIVATE STRATA_DEFAULT_MESH="${STRATA_MESH_DIR}/armadillo.off")
endif()
