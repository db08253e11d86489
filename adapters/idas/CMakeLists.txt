# costate::idas — verification of a collocated solution by IDAS shooting (method.md section 7),
# built for real with SUNDIALS 6.4 (idas, nvecserial, sunmatrixsparse, sunlinsolklu), else as a stub
# whose ShootingAvailable() says why (the scheme of the optional backends, cmake/CostateBackend.cmake).
find_package(SUNDIALS 6.4 CONFIG QUIET COMPONENTS idas nvecserial sunmatrixsparse sunlinsolklu)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
costate_optional_backend(idas FOUND ${SUNDIALS_FOUND}
  DESCRIPTION "IDAS shooting verification" REQUIRES "SUNDIALS 6.4 (idas, nvecserial, sunmatrixsparse, sunlinsolklu)"
  SOURCES src/shooting_report.cpp REAL src/point_model.cpp src/shooting_verification.cpp STUB src/shooting_verification_stub.cpp
  LINK SUNDIALS::idas SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu Eigen3::Eigen
  PUBLIC_LINK costate::plugin
  PACKAGE_DEPENDENCY "find_dependency(SUNDIALS 6.4 CONFIG COMPONENTS idas nvecserial sunmatrixsparse sunlinsolklu)")
target_include_directories(costate_idas PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_property(GLOBAL PROPERTY COSTATE_IDAS_REAL ${costate_idas_real})  # for tests/idas
