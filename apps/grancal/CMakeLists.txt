# The `grancal` command line: a thin client of the library, one file per subcommand.
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(grancal_cli ${cli_srcs})
set_target_properties(grancal_cli PROPERTIES OUTPUT_NAME grancal RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(grancal_cli PRIVATE grancal::grancal CLI11::CLI11)
