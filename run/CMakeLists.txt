# costate::run — the run API (a model file solved end to end into a Solution and a Summary, its
# output folder written and loaded back, the direct check). cli/ is argument parsing over it.
add_library(costate_run
  src/data_tables.cpp
  src/model.cpp
  src/output.cpp
  src/run.cpp
  src/summary.cpp
  src/verify.cpp)
add_library(costate::run ALIAS costate_run)
target_include_directories(costate_run PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(costate_run PUBLIC costate::symbolic costate::plugin costate::continuation costate::adapters
                                  PRIVATE Threads::Threads)
target_compile_features(costate_run PUBLIC cxx_std_17)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(costate_run PRIVATE -Wall -Wextra -Wpedantic)
endif()
