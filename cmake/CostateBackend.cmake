# costate_optional_backend(<name> FOUND <bool> DESCRIPTION <text> REQUIRES <text>
#                          SOURCES <always> REAL <with the library> STUB <without it>
#                          [LINK <private libraries of the real one>] [DEFINITIONS <private ones of the real one>]
#                          [PUBLIC_LINK <libraries>] [PACKAGE_DEPENDENCY <find call for costateConfig.cmake>])
#
# One scheme for every optional backend (adapters/kinsol, ceres, ipopt): option COSTATE_WITH_<NAME>
# (default: whether the library was FOUND), and the library costate_<name> (alias costate::<name>)
# built either for real (COSTATE_HAVE_<NAME>=1, public) or as a stub whose backend reports why it
# is unavailable (COSTATE_<NAME>_UNAVAILABLE_REASON, private), so the registry always links.
# Sets costate_<name>_real in the caller's scope.
function(costate_optional_backend name)
  cmake_parse_arguments(ARG "" "FOUND;DESCRIPTION;REQUIRES;PACKAGE_DEPENDENCY"
                        "SOURCES;REAL;STUB;LINK;DEFINITIONS;PUBLIC_LINK" ${ARGN})
  string(TOUPPER ${name} upper)
  option(COSTATE_WITH_${upper} "Build the ${ARG_DESCRIPTION} (needs ${ARG_REQUIRES})" ${ARG_FOUND})
  set(target costate_${name})
  if(COSTATE_WITH_${upper} AND ARG_FOUND)
    set(real ON)
    add_library(${target} ${ARG_SOURCES} ${ARG_REAL})
    target_link_libraries(${target} PRIVATE ${ARG_LINK})
    target_compile_definitions(${target} PRIVATE ${ARG_DEFINITIONS} PUBLIC COSTATE_HAVE_${upper}=1)
    if(ARG_PACKAGE_DEPENDENCY)
      costate_package_dependency("${ARG_PACKAGE_DEPENDENCY}")
    endif()
  else()
    set(real OFF)
    add_library(${target} ${ARG_SOURCES} ${ARG_STUB})
    if(NOT COSTATE_WITH_${upper})
      set(reason "costate was configured with -DCOSTATE_WITH_${upper}=OFF")
    else()
      set(reason "${ARG_REQUIRES} was not found when costate was configured")
      message(WARNING "COSTATE_WITH_${upper} is ON but ${ARG_REQUIRES} was not found: the ${name} backend is a stub")
    endif()
    target_compile_definitions(${target} PRIVATE COSTATE_${upper}_UNAVAILABLE_REASON="${reason}")
  endif()
  add_library(costate::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(${target} PUBLIC costate::backend ${ARG_PUBLIC_LINK})
  target_compile_features(${target} PUBLIC cxx_std_17)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra)
  endif()
  message(STATUS "costate: ${ARG_DESCRIPTION} ${real}")
  set(costate_${name}_real ${real} PARENT_SCOPE)
endfunction()
