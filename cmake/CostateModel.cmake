# costate_add_model(<target> MODEL <file.yaml>)
#
# Generates the necessary conditions of a model file at build time and compiles them into a plugin
# (a shared library implementing costate/abi.h). The plugin's path is the target property
# COSTATE_PLUGIN; the rule reruns when the model file or the costate command changes.
#
#   include(CostateModel)
#   costate_add_model(pendulum_plugin MODEL ${CMAKE_CURRENT_SOURCE_DIR}/pendulum.yaml)
#   get_target_property(plugin pendulum_plugin COSTATE_PLUGIN)
function(costate_add_model target)
  cmake_parse_arguments(ARG "" "MODEL" "" ${ARGN})
  if(NOT ARG_MODEL)
    message(FATAL_ERROR "costate_add_model(${target}): MODEL <file.yaml> is required")
  endif()
  get_filename_component(model "${ARG_MODEL}" ABSOLUTE)
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/${target}_generated")
  set(library "${dir}/lib${target}.so")
  if(TARGET costate)
    set(generator $<TARGET_FILE:costate>)
    set(generator_dependency costate)
  else()
    find_program(COSTATE_EXECUTABLE costate REQUIRED)
    set(generator "${COSTATE_EXECUTABLE}")
    set(generator_dependency "${COSTATE_EXECUTABLE}")
  endif()
  add_custom_command(OUTPUT "${library}"
    COMMAND "${generator}" gen "${model}" -o "${dir}"
    COMMAND make -s -C "${dir}" "TARGET=lib${target}.so" "CXX=${CMAKE_CXX_COMPILER}"
    DEPENDS "${model}" ${generator_dependency}
    COMMENT "costate: generating and compiling ${ARG_MODEL}"
    VERBATIM)
  add_custom_target(${target} ALL DEPENDS "${library}")
  set_target_properties(${target} PROPERTIES COSTATE_PLUGIN "${library}")
endfunction()
