# One sub-folder per source folder, each owning its CMakeLists (tests mirror the source tree).
# COSTATE_TEST_DIRS restricts the suite to some folders (e.g. -DCOSTATE_TEST_DIRS="symbolic;examples").
set(COSTATE_TEST_DIRS "symbolic;plugin;roads;newton;idas;ipopt;adapters;run;cli;package;examples;multibody;laps;literature;fuzz;python" CACHE STRING "Test folders to build")
foreach(dir ${COSTATE_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
