# costate_symbolic: model file -> GiNaC -> necessary conditions -> generated C++ -> compiled plugin.
file(READ ${PROJECT_SOURCE_DIR}/plugin/include/costate/abi.h COSTATE_ABI_HEADER_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plugin/include/costate/abi.h)
configure_file(abi_header.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/abi_header.cpp @ONLY)

add_library(costate_symbolic STATIC
  model_file.cpp
  derive.cpp
  emit.cpp
  build.cpp
  settings.cpp
  symbolic_util.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/abi_header.cpp)
add_library(costate::symbolic ALIAS costate_symbolic)
target_include_directories(costate_symbolic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(costate_symbolic PUBLIC PkgConfig::GINAC PRIVATE costate::abi yaml-cpp Threads::Threads)
