# Every example model solved end to end and compared with its known optimum (tag [example]).
add_executable(examples_test examples_test.cpp)
target_link_libraries(examples_test PRIVATE costate::symbolic costate::plugin costate::continuation Catch2::Catch2WithMain)
target_compile_definitions(examples_test PRIVATE COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache")
catch_discover_tests(examples_test PROPERTIES LABELS example)
