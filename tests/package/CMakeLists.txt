# The installed package (cmake/CostatePackage.cmake): install into a temporary prefix, build
# examples/cpp against it with find_package(costate), run it, and compare its objective with the
# costate command's on the same model and mesh.
add_test(NAME installed_package_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_example.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(installed_package_example PROPERTIES LABELS package
  ENVIRONMENT "COSTATE_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/plugin-cache;PATH=$ENV{PATH}")
