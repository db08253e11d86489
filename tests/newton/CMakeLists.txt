# [newton] tests: linear solvers, the affine-invariant Newton, continuation (adapters/newton).
add_executable(costate_newton_tests
  linear_solver_test.cpp
  newton_solver_test.cpp
  continuation_test.cpp)
target_link_libraries(costate_newton_tests PRIVATE costate::continuation Catch2::Catch2WithMain)
target_include_directories(costate_newton_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
catch_discover_tests(costate_newton_tests PROPERTIES LABELS newton)
