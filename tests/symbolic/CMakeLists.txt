# Tests of symbolic/: derivation against hand-derived conditions, generated Jacobians against finite
# differences for every example model, and the exact messages of bad model files.
set(COSTATE_SYMBOLIC_TEST_DEFINITIONS
  COSTATE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")

add_library(costate_symbolic_test_support STATIC test_support.cpp)
target_link_libraries(costate_symbolic_test_support PUBLIC costate::symbolic costate::abi Catch2::Catch2 ${CMAKE_DL_LIBS})
target_compile_definitions(costate_symbolic_test_support PUBLIC ${COSTATE_SYMBOLIC_TEST_DEFINITIONS})

foreach(unit derivation jacobian model_errors)
  add_executable(${unit}_test ${unit}_test.cpp)
  target_link_libraries(${unit}_test PRIVATE costate_symbolic_test_support Catch2::Catch2WithMain)
  # Test cases tagged [slow] get the ctest label slow instead (left out of the default scripts/test;
  # Catch.cmake cannot give a discovered test two labels).
  catch_discover_tests(${unit}_test TEST_SPEC "~[slow]" TEST_PREFIX "symbolic.${unit}: " PROPERTIES LABELS symbolic)
  catch_discover_tests(${unit}_test TEST_SPEC "[slow]" TEST_PREFIX "symbolic.${unit}: " PROPERTIES LABELS slow)
endforeach()

# A tiny driver for bench/chain_generation.py: generate (and optionally build) one model file.
add_executable(symbolic_generate generate_driver.cpp)
target_link_libraries(symbolic_generate PRIVATE costate::symbolic)

# The determinism test runs the driver in separate processes.
add_dependencies(jacobian_test symbolic_generate)
target_compile_definitions(jacobian_test PRIVATE COSTATE_GENERATE_DRIVER="$<TARGET_FILE:symbolic_generate>")
