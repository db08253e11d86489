# Tests of roads/ (tag [roads]). The real-circuit test reads ../shared/tracks (outside the project)
# and skips with a warning when it is absent.
add_executable(costate_roads_tests
  road_test.cpp
  segment_track_test.cpp
  centreline_fit_test.cpp
  track_test.cpp
  speed_profile_test.cpp)
target_link_libraries(costate_roads_tests PRIVATE costate::roads Catch2::Catch2WithMain)
set(roads_test_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${roads_test_tmp})
target_compile_definitions(costate_roads_tests PRIVATE
  COSTATE_TRACKS_DIR="${PROJECT_SOURCE_DIR}/examples/tracks"
  COSTATE_SHARED_TRACKS_DIR="${PROJECT_SOURCE_DIR}/../shared/tracks"
  COSTATE_TEST_TMP="${roads_test_tmp}"
  COSTATE_CLI="$<TARGET_FILE:costate>")  # `costate track` export and show
add_dependencies(costate_roads_tests costate)
target_compile_options(costate_roads_tests PRIVATE -Wall -Wextra)
catch_discover_tests(costate_roads_tests TEST_PREFIX "roads: " PROPERTIES LABELS roads)
