# costate::idas — verification of a collocated solution by IDAS shooting (method.md section 7).
# Optional: with COSTATE_WITH_IDAS=OFF, or without SUNDIALS 6.4 (idas, nvecserial, sunmatrixsparse,
# sunlinsolklu), the target is not built, and `costate verify --shooting` says so.
option(COSTATE_WITH_IDAS "Build the IDAS shooting verification (needs SUNDIALS >= 6.4 with KLU)" ON)
if(NOT COSTATE_WITH_IDAS)
  message(STATUS "costate: IDAS shooting verification disabled (COSTATE_WITH_IDAS=OFF)")
  return()
endif()
find_package(SUNDIALS 6.4 CONFIG QUIET COMPONENTS idas nvecserial sunmatrixsparse sunlinsolklu)
if(NOT SUNDIALS_FOUND)
  message(STATUS "costate: SUNDIALS 6.4 with idas, nvecserial, sunmatrixsparse and sunlinsolklu not found: "
                 "no IDAS shooting verification (Debian: libsundials-dev)")
  return()
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(costate_idas
  src/point_model.cpp
  src/shooting_verification.cpp)
add_library(costate::idas ALIAS costate_idas)
target_include_directories(costate_idas
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(costate_idas
  PUBLIC costate::plugin
  PRIVATE SUNDIALS::idas SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu Eigen3::Eigen)
target_compile_features(costate_idas PUBLIC cxx_std_17)
costate_package_dependency("find_dependency(SUNDIALS 6.4 CONFIG COMPONENTS idas nvecserial sunmatrixsparse sunlinsolklu)")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(costate_idas PRIVATE -Wall -Wextra -Wpedantic)
endif()
