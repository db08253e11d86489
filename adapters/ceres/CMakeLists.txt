# costate_ceres: Ceres Solver 2.1 behind SolverBackend, or a stub reporting why it is not built.
# Ceres headers (and glog's CHECK) stay inside src/ceres_backend.cpp.
find_package(Ceres QUIET)
costate_optional_backend(ceres FOUND ${Ceres_FOUND}
  DESCRIPTION "Ceres backend" REQUIRES "Ceres (find_package(Ceres))"
  SOURCES src/ceres_options.cpp REAL src/ceres_backend.cpp STUB src/ceres_backend_stub.cpp
  LINK Ceres::ceres PACKAGE_DEPENDENCY "find_dependency(Ceres)")
