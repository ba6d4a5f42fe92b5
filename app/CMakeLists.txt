# The strata command line: parses arguments, calls the library, writes files.
find_package(CLI11 REQUIRED)
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(strata ${app_sources})
target_link_libraries(strata PRIVATE strata::planner strata::geometry CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(strata PRIVATE -Wall -Wextra)
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
