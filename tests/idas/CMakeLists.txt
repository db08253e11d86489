# [adapter] tests of adapters/idas: shooting verification of collocated solutions (method.md
# section 7) and the `costate verify --shooting` command. Only when costate::idas is built for real.
get_property(costate_idas_real GLOBAL PROPERTY COSTATE_IDAS_REAL)
if(NOT costate_idas_real)
  message(STATUS "costate: tests/idas skipped (the IDAS shooting verification is a stub)")
  return()
endif()
add_executable(idas_test shooting_verification_test.cpp)
target_link_libraries(idas_test PRIVATE costate::idas costate::symbolic costate::plugin costate::newton Catch2::Catch2WithMain)
set(idas_test_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${idas_test_tmp})
target_compile_definitions(idas_test PRIVATE
  COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_IDAS_FIXTURES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache"
  COSTATE_TEST_TMP="${idas_test_tmp}")
catch_discover_tests(idas_test TEST_PREFIX "idas: " PROPERTIES LABELS adapter)  # select with ctest -L adapter -R "^idas"

# `costate verify --shooting` end to end: runs the costate executable (built first).
add_executable(idas_cli_test verify_command_test.cpp)
target_link_libraries(idas_cli_test PRIVATE Catch2::Catch2WithMain)
add_dependencies(idas_cli_test costate)
target_compile_definitions(idas_cli_test PRIVATE
  COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache"
  COSTATE_TEST_TMP="${idas_test_tmp}"
  COSTATE_EXECUTABLE="$<TARGET_FILE:costate>")
catch_discover_tests(idas_cli_test TEST_PREFIX "idas.cli: " PROPERTIES LABELS adapter)
