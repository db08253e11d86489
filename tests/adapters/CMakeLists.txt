# Tests of adapters/registry, kinsol, ceres (tag [adapter], ctest label adapter): the conformance
# suite over the example models, failure mapping, options and the registry; the stub backends;
# the CLI's --solver and --solver-option.
add_executable(adapters_test conformance_test.cpp failure_test.cpp registry_test.cpp)
target_link_libraries(adapters_test PRIVATE costate::run Catch2::Catch2WithMain)
target_compile_definitions(adapters_test PRIVATE COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache")
catch_discover_tests(adapters_test TEST_PREFIX "adapters: " PROPERTIES LABELS adapter)

# The stubs, compiled as a -DCOSTATE_WITH_KINSOL=OFF -DCOSTATE_WITH_CERES=OFF build would.
add_executable(adapters_stub_test stub_test.cpp
  ${PROJECT_SOURCE_DIR}/adapters/kinsol/src/kinsol_options.cpp
  ${PROJECT_SOURCE_DIR}/adapters/kinsol/src/kinsol_backend_stub.cpp
  ${PROJECT_SOURCE_DIR}/adapters/ceres/src/ceres_options.cpp
  ${PROJECT_SOURCE_DIR}/adapters/ceres/src/ceres_backend_stub.cpp)
target_include_directories(adapters_stub_test PRIVATE ${PROJECT_SOURCE_DIR}/adapters/kinsol/include
  ${PROJECT_SOURCE_DIR}/adapters/ceres/include)
target_link_libraries(adapters_stub_test PRIVATE costate::backend Catch2::Catch2WithMain)
set_source_files_properties(${PROJECT_SOURCE_DIR}/adapters/kinsol/src/kinsol_backend_stub.cpp PROPERTIES
  COMPILE_DEFINITIONS "COSTATE_KINSOL_UNAVAILABLE_REASON=\"costate was configured with -DCOSTATE_WITH_KINSOL=OFF\"")
set_source_files_properties(${PROJECT_SOURCE_DIR}/adapters/ceres/src/ceres_backend_stub.cpp PROPERTIES
  COMPILE_DEFINITIONS "COSTATE_CERES_UNAVAILABLE_REASON=\"costate was configured with -DCOSTATE_WITH_CERES=OFF\"")
catch_discover_tests(adapters_stub_test TEST_PREFIX "adapters: " PROPERTIES LABELS adapter)

# The CLI: an invalid backend option is exit code 2 with the suggestion; summary.json records the
# backend's own status; `costate solvers` lists the backends.
set(cli_work ${CMAKE_CURRENT_BINARY_DIR}/cli-work)
set(dadebo ${PROJECT_SOURCE_DIR}/examples/dadebo.yaml)
add_test(NAME "adapters_cli_unknown_solver_option_exit_2"
  COMMAND sh -c "\"$<TARGET_FILE:costate>\" solve \"${dadebo}\" --solver kinsol --solver-option max_iter=3 -o \"${cli_work}/bad\" --cache \"${CMAKE_CURRENT_BINARY_DIR}/plugin-cache\"; echo \"exit code $?\"")
set_tests_properties("adapters_cli_unknown_solver_option_exit_2" PROPERTIES LABELS adapter
  PASS_REGULAR_EXPRESSION "costate solve: unknown option 'max_iter' of solver 'kinsol' \\(did you mean 'max_iterations'\\?\\)\nexit code 2")
add_test(NAME "adapters_cli_unknown_solver_exit_2"
  COMMAND sh -c "\"$<TARGET_FILE:costate>\" solve \"${dadebo}\" --solver cerse -o \"${cli_work}/bad\"; echo \"exit code $?\"")
set_tests_properties("adapters_cli_unknown_solver_exit_2" PROPERTIES LABELS adapter
  PASS_REGULAR_EXPRESSION "costate solve: unknown solver 'cerse' \\(did you mean 'ceres'\\?\\)\nexit code 2")
add_test(NAME "adapters_cli_kinsol_summary_json"
  COMMAND sh -c "\"$<TARGET_FILE:costate>\" solve \"${dadebo}\" --solver kinsol --solver-option globalisation=none --quiet --force -o \"${cli_work}/kinsol\" --cache \"${CMAKE_CURRENT_BINARY_DIR}/plugin-cache\" && cat \"${cli_work}/kinsol/summary.json\"")
set_tests_properties("adapters_cli_kinsol_summary_json" PROPERTIES
  LABELS adapter PASS_REGULAR_EXPRESSION "\"name\": \"kinsol\",[^}]*\"backend_code_name\": \"KIN_SUCCESS\"[^}]*\"globalisation\": \"none\"")
add_test(NAME "adapters_cli_solvers_list"
  COMMAND "$<TARGET_FILE:costate>" solvers)
set_tests_properties("adapters_cli_solvers_list" PROPERTIES LABELS adapter
  PASS_REGULAR_EXPRESSION "newton +available[^\n]*\\[default\\]\nkinsol +(available|unavailable)[^\n]*\nceres +(available|unavailable)")
