# The run API (run/): a run equals the command's, its folder loads back, bad input and stops.
add_executable(run_api_test run_api_test.cpp)
target_link_libraries(run_api_test PRIVATE costate::run Catch2::Catch2WithMain)
target_compile_definitions(run_api_test PRIVATE COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache" COSTATE_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
catch_discover_tests(run_api_test PROPERTIES LABELS run)
