# costate_kinsol: SUNDIALS KINSOL 6.4 behind SolverBackend, or a stub reporting why it is not built.
find_package(SUNDIALS 6.4 CONFIG QUIET COMPONENTS kinsol nvecserial sunmatrixsparse sunlinsolklu)
costate_optional_backend(kinsol FOUND ${SUNDIALS_FOUND}
  DESCRIPTION "KINSOL backend" REQUIRES "SUNDIALS 6.4 (kinsol, nvecserial, sunmatrixsparse, sunlinsolklu)"
  SOURCES src/kinsol_options.cpp REAL src/kinsol_backend.cpp STUB src/kinsol_backend_stub.cpp
  LINK SUNDIALS::kinsol SUNDIALS::nvecserial SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu
  PACKAGE_DEPENDENCY "find_dependency(SUNDIALS 6.4 CONFIG COMPONENTS kinsol nvecserial sunmatrixsparse sunlinsolklu)")
