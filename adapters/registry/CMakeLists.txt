# The backend interface (costate::backend: SolveStatus, SolveResult, SolverBackend, OptionTable)
# and the registry picking a backend by name at run time (costate::adapters: newton, kinsol,
# ceres). kinsol/ and ceres/ build either the real backend or a stub that reports why it is
# unavailable, so the registry always links.
add_library(costate_backend
  src/backend.cpp
  src/option_table.cpp)
add_library(costate::backend ALIAS costate_backend)
target_include_directories(costate_backend PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(costate_backend PUBLIC costate::plugin)
target_compile_features(costate_backend PUBLIC cxx_std_17)

add_library(costate_adapters src/registry.cpp)
add_library(costate::adapters ALIAS costate_adapters)
target_link_libraries(costate_adapters PUBLIC costate::backend costate::newton costate_kinsol costate_ceres costate_ipopt)

foreach(target costate_backend costate_adapters)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
endforeach()
