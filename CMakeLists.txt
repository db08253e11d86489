cmake_minimum_required(VERSION 3.18)
project(costate VERSION 0.1.0 LANGUAGES C CXX)

# costate: indirect optimal control from a model file (docs/architecture.md has the flow of data).
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(COSTATE_BUILD_TESTS "Build the Catch2 test suite" ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CostateModel)

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
find_package(yaml-cpp REQUIRED)
find_package(SuiteSparseKLU REQUIRED)   # cmake/FindSuiteSparseKLU.cmake: SuiteSparse 5.12 ships no config
find_package(Threads REQUIRED)

add_subdirectory(plugin)
add_subdirectory(symbolic)
add_subdirectory(adapters)
add_subdirectory(cli)

if(COSTATE_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED)
  include(CTest)
  include(Catch)
  enable_testing()
  add_subdirectory(tests)
endif()
