# The costate command end to end: exit codes, files written, error messages (tag [cli]).
add_executable(cli_test cli_test.cpp)
target_link_libraries(cli_test PRIVATE Catch2::Catch2WithMain)
add_dependencies(cli_test costate)
target_compile_definitions(cli_test PRIVATE COSTATE_EXE="$<TARGET_FILE:costate>"
  COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples" COSTATE_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache")
catch_discover_tests(cli_test PROPERTIES LABELS cli)

# costate_add_model(): a model compiled into a plugin at build time (cmake/CostateModel.cmake).
costate_add_model(dadebo_cmake_plugin MODEL ${PROJECT_SOURCE_DIR}/examples/dadebo.yaml)
add_dependencies(cli_test dadebo_cmake_plugin)
get_target_property(dadebo_cmake_plugin_path dadebo_cmake_plugin COSTATE_PLUGIN)
target_compile_definitions(cli_test PRIVATE COSTATE_CMAKE_PLUGIN="${dadebo_cmake_plugin_path}")
target_link_libraries(cli_test PRIVATE costate::plugin costate::symbolic)
