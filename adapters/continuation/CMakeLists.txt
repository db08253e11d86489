# costate::continuation — parameter continuation (method.md section 5): the phases, the step
# control, and the driver that serves every backend through two callbacks (NewtonSolveFrom adapts
# costate's Newton to them).
add_library(costate_continuation src/continuation.cpp)
add_library(costate::continuation ALIAS costate_continuation)
target_include_directories(costate_continuation PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(costate_continuation PUBLIC costate::newton)
target_compile_features(costate_continuation PUBLIC cxx_std_17)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(costate_continuation PRIVATE -Wall -Wextra -Wpedantic)
endif()
