# costate_plugin: the C ABI, the loader, Problem and the discretisation.
add_library(costate_abi INTERFACE)
target_include_directories(costate_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
add_library(costate::abi ALIAS costate_abi)

# Eigen stays out of the public headers (dense work inside the discretisation and data tables).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(costate_plugin
  src/control_solver.cpp
  src/csv.cpp
  src/data_table.cpp
  src/did_you_mean.cpp
  src/discretisation.cpp
  src/loader.cpp
  src/local_pattern.cpp
  src/mesh.cpp
  src/mesh_data.cpp
  src/output_file.cpp
  src/problem.cpp
  src/solution.cpp)
add_library(costate::plugin ALIAS costate_plugin)
target_include_directories(costate_plugin PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
# The least-squares costates (Discretisation::EstimateCostates) are a sparse QR: SuiteSparseQR.
target_link_libraries(costate_plugin PUBLIC costate::abi ${CMAKE_DL_LIBS} PRIVATE Eigen3::Eigen SuiteSparseSPQR::SPQR)
# The intervals of a residual or Jacobian are evaluated in parallel (Discretisation::ForEachInterval);
# OMP_NUM_THREADS=1 makes it serial. Without OpenMP the loop is serial and nothing else changes.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(costate_plugin PRIVATE OpenMP::OpenMP_CXX)
endif()
target_compile_options(costate_plugin PRIVATE -Wall -Wextra)
