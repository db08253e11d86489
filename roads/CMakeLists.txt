# costate_roads: roads for the lap-time examples (method.md section 8): segment tracks, centre-line
# fits, the embedded default circuit, and the data tables (kappa, wL, wR) a model reads.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The embedded tracks are the example files themselves, compiled in (one source of truth).
set(COSTATE_EMBEDDED_TRACKS costate_ring u_curve)
set(COSTATE_EMBEDDED_TRACK_ENTRIES "")
foreach(track IN LISTS COSTATE_EMBEDDED_TRACKS)
  set(file ${PROJECT_SOURCE_DIR}/examples/tracks/${track}.yaml)
  file(READ ${file} text)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  string(APPEND COSTATE_EMBEDDED_TRACK_ENTRIES "      {\"${track}\", R\"costate_track(${text})costate_track\"},\n")
endforeach()
configure_file(embedded_tracks.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_tracks.cpp @ONLY)

add_library(costate_roads STATIC
  src/road.cpp
  src/periodic_spline.cpp
  src/centreline_fit.cpp
  src/segment_track.cpp
  src/speed_profile.cpp
  src/track.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_tracks.cpp)
add_library(costate::roads ALIAS costate_roads)
target_include_directories(costate_roads PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(costate_roads PUBLIC costate::plugin PRIVATE yaml-cpp Eigen3::Eigen)
target_compile_options(costate_roads PRIVATE -Wall -Wextra)
