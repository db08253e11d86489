# Tests of plugin/ (tag [plugin]), against a hand-written fixture plugin (fixtures/dadebo.c)
# built in several variants, one per loader rejection and per model feature ("name|DEF1,DEF2").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

set(fixture_variants
  "dadebo|"
  "dadebo_newton|FIXTURE_NEWTON"
  "dadebo_barrier|FIXTURE_NEWTON,FIXTURE_BARRIER"
  "dadebo_data|FIXTURE_WITH_DATA"
  "dadebo_free_initial|FIXTURE_FREE_INITIAL"
  "dadebo_bad_abi|FIXTURE_BAD_ABI"
  "dadebo_short_struct|FIXTURE_SHORT_STRUCT"
  "dadebo_null_dg_du|FIXTURE_NULL_DG_DU"
  "dadebo_no_entry|FIXTURE_NO_ENTRY")
set(fixture_definitions "")
set(fixture_targets "")
foreach(variant IN LISTS fixture_variants)
  string(FIND "${variant}" "|" bar)
  string(SUBSTRING "${variant}" 0 ${bar} name)
  math(EXPR after "${bar} + 1")
  string(SUBSTRING "${variant}" ${after} -1 definitions)
  string(REPLACE "," ";" definitions "${definitions}")
  set(target costate_fixture_${name})
  # MODULE: loaded with dlopen only; a unique file name per variant (dlopen caches by path).
  add_library(${target} MODULE fixtures/dadebo.c)
  target_link_libraries(${target} PRIVATE costate::abi m)
  set_target_properties(${target} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden C_STANDARD 99)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(definitions)
    target_compile_definitions(${target} PRIVATE ${definitions})
  endif()
  string(TOUPPER ${name} upper)
  list(APPEND fixture_definitions "COSTATE_FIXTURE_${upper}=\"$<TARGET_FILE:${target}>\"")
  list(APPEND fixture_targets ${target})
endforeach()

# A second hand-written model: free final time (min_time.c).
add_library(costate_fixture_min_time MODULE fixtures/min_time.c)
target_link_libraries(costate_fixture_min_time PRIVATE costate::abi)
set_target_properties(costate_fixture_min_time PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden C_STANDARD 99)
target_compile_options(costate_fixture_min_time PRIVATE -Wall -Wextra)
list(APPEND fixture_definitions "COSTATE_FIXTURE_MIN_TIME=\"$<TARGET_FILE:costate_fixture_min_time>\"")
list(APPEND fixture_targets costate_fixture_min_time)

set(test_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${test_tmp})

add_executable(costate_plugin_tests
  loader_test.cpp
  problem_test.cpp
  mesh_test.cpp
  data_table_test.cpp
  discretisation_test.cpp
  solution_test.cpp)
target_link_libraries(costate_plugin_tests PRIVATE costate::plugin Eigen3::Eigen Catch2::Catch2WithMain)
target_compile_definitions(costate_plugin_tests PRIVATE ${fixture_definitions} COSTATE_TEST_TMP="${test_tmp}")
target_compile_options(costate_plugin_tests PRIVATE -Wall -Wextra)
add_dependencies(costate_plugin_tests ${fixture_targets})
catch_discover_tests(costate_plugin_tests TEST_PREFIX "plugin: ")
