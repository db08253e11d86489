# The Ipopt direct transcription (adapters/ipopt), tag [adapter], ctest labels adapter and ipopt.
add_executable(ipopt_test direct_transcription_test.cpp)
target_link_libraries(ipopt_test PRIVATE costate::ipopt costate::symbolic costate::plugin costate::newton Catch2::Catch2WithMain)
if(TARGET costate::adapters)
  target_link_libraries(ipopt_test PRIVATE costate::adapters)
endif()
target_compile_definitions(ipopt_test PRIVATE COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache")
catch_discover_tests(ipopt_test PROPERTIES LABELS "adapter;ipopt")
