# costate::newton — the default affine-invariant Newton (method.md section 6) and its sparse linear
# algebra (section 4). Sees only plugin/'s NonlinearSystem.

# SuiteSparse 5.12 ships no CMake config: UMFPACK is found here beside the top level's KLU target.
find_path(COSTATE_UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
find_library(COSTATE_UMFPACK_LIBRARY umfpack)
if(NOT COSTATE_UMFPACK_INCLUDE_DIR OR NOT COSTATE_UMFPACK_LIBRARY)
  message(FATAL_ERROR "costate_newton needs UMFPACK (Debian: libsuitesparse-dev)")
endif()

add_library(costate_newton
  src/linear_solver.cpp
  src/klu_solver.cpp
  src/umfpack_solver.cpp
  src/newton_solver.cpp
  src/newton_backend.cpp)  # the solver behind SolverBackend (adapters/registry's interface)
add_library(costate::newton ALIAS costate_newton)
target_include_directories(costate_newton
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/plugin/include>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src
    ${COSTATE_UMFPACK_INCLUDE_DIR})
target_link_libraries(costate_newton PUBLIC costate::backend PRIVATE SuiteSparse::KLU ${COSTATE_UMFPACK_LIBRARY})
target_compile_features(costate_newton PUBLIC cxx_std_17)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(costate_newton PRIVATE -Wall -Wextra -Wpedantic)
endif()
