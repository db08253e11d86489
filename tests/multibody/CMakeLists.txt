# Multibody modelling in the model file: der() of expressions and the lagrangian: section.
add_executable(multibody_test lagrangian_test.cpp)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
target_link_libraries(multibody_test PRIVATE costate::run Eigen3::Eigen Catch2::Catch2WithMain)
target_compile_definitions(multibody_test PRIVATE COSTATE_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
  COSTATE_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugin-cache" COSTATE_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}")
catch_discover_tests(multibody_test PROPERTIES LABELS multibody)
