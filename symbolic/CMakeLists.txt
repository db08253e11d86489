# costate_symbolic: model file -> GiNaC -> necessary conditions -> generated C++ -> compiled plugin.
file(READ ${PROJECT_SOURCE_DIR}/plugin/include/costate/abi.h COSTATE_ABI_HEADER_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/plugin/include/costate/abi.h)
configure_file(abi_header.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/abi_header.cpp @ONLY)

set(costate_symbolic_sources model_file.cpp derive.cpp emit.cpp build.cpp settings.cpp symbolic_util.cpp)
# The generator's identity in the plugin cache key (generator_id.cmake), rewritten when a source changes.
set(costate_generator_id_inputs ${costate_symbolic_sources} emit.hpp symbolic_util.hpp include/costate/symbolic/ocp.hpp
  include/costate/symbolic/generator.hpp)
list(TRANSFORM costate_generator_id_inputs PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generator_id.cpp
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${costate_generator_id_inputs}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generator_id.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/generator_id.cmake
  DEPENDS ${costate_generator_id_inputs} ${CMAKE_CURRENT_SOURCE_DIR}/generator_id.cmake
  COMMENT "Hashing the generator's sources for the plugin cache key" VERBATIM)
add_library(costate_symbolic STATIC
  ${costate_symbolic_sources}
  ${CMAKE_CURRENT_BINARY_DIR}/generator_id.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/abi_header.cpp)
add_library(costate::symbolic ALIAS costate_symbolic)
target_include_directories(costate_symbolic PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(costate_symbolic PUBLIC PkgConfig::GINAC PRIVATE costate::abi yaml-cpp Threads::Threads)
if(COSTATE_SANITIZE)
  target_compile_definitions(costate_symbolic PRIVATE COSTATE_PLUGIN_SANITIZE="-fsanitize=${COSTATE_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all")
else()
  target_compile_definitions(costate_symbolic PRIVATE COSTATE_PLUGIN_SANITIZE="")
endif()
