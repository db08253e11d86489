# The Ipopt direct transcription (adapters/ipopt), tag [adapter], ctest label adapter (one label:
# catch_discover_tests splits a list); ctest -R ipopt or the executables select these alone.
add_executable(ipopt_test direct_transcription_test.cpp)
target_link_libraries(ipopt_test PRIVATE costate::ipopt costate::adapters costate::symbolic costate::plugin costate::newton
                                         Catch2::Catch2WithMain)
target_compile_definitions(ipopt_test PRIVATE COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache")
catch_discover_tests(ipopt_test PROPERTIES LABELS adapter)

# The command line (verify --direct, --guess direct, --solver ipopt), when the costate command and
# Ipopt are both built.
get_property(costate_ipopt_real GLOBAL PROPERTY COSTATE_IPOPT_REAL)
if(TARGET costate AND costate_ipopt_real)
  add_executable(ipopt_cli_test direct_cli_test.cpp)
  target_link_libraries(ipopt_cli_test PRIVATE Catch2::Catch2WithMain)
  add_dependencies(ipopt_cli_test costate)
  target_compile_definitions(ipopt_cli_test PRIVATE COSTATE_EXE="$<TARGET_FILE:costate>"
    COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples" COSTATE_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/work"
    COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache")
  catch_discover_tests(ipopt_cli_test PROPERTIES LABELS adapter)
endif()
