# The installed CMake package: `cmake --install build --prefix P` puts the headers, the libraries,
# the `costate` command and lib/cmake/costate/costateConfig.cmake in P, so that a project can do
#
#   find_package(costate REQUIRED)
#   target_link_libraries(app PRIVATE costate::costate)     # run API, roads, every backend
#   costate_add_model(pendulum_plugin MODEL pendulum.yaml)  # a plugin compiled at build time
#
# (examples/cpp/). The libraries are static, so the package finds again what they link privately.

# A find call costateConfig.cmake repeats (recorded where the build finds an optional dependency).
function(costate_package_dependency call)
  set_property(GLOBAL APPEND PROPERTY COSTATE_PACKAGE_DEPENDENCIES "${call}")
endfunction()

function(costate_install_package)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/costate)
  # costate::costate: everything a program needs (the executable is the target `costate`).
  add_library(costate_package INTERFACE)
  set_target_properties(costate_package PROPERTIES EXPORT_NAME costate)
  target_link_libraries(costate_package INTERFACE costate_run costate_roads costate_idas)
  target_include_directories(costate_package INTERFACE $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set(targets costate_package costate_abi costate_plugin costate_roads costate_symbolic costate_newton costate_continuation costate_backend
              costate_kinsol costate_ceres costate_ipopt costate_idas costate_adapters costate_run)
  foreach(target IN LISTS targets)
    if(NOT target STREQUAL "costate_package")
      string(REGEX REPLACE "^costate_" "" short ${target})
      set_target_properties(${target} PROPERTIES EXPORT_NAME ${short})
    endif()
  endforeach()
  install(TARGETS ${targets} EXPORT costateTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT costateTargets NAMESPACE costate:: DESTINATION ${config_dir})
  # The public headers of every folder (ocp.hpp is GiNaC-level, for tests and tools: not installed).
  foreach(dir plugin roads symbolic adapters/newton adapters/continuation adapters/registry adapters/kinsol adapters/ceres adapters/ipopt
              adapters/idas run)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
            PATTERN "ocp.hpp" EXCLUDE)
  endforeach()
  get_property(COSTATE_PACKAGE_DEPENDENCIES GLOBAL PROPERTY COSTATE_PACKAGE_DEPENDENCIES)
  list(JOIN COSTATE_PACKAGE_DEPENDENCIES "\n" COSTATE_PACKAGE_DEPENDENCIES)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/costateConfig.cmake.in
                                ${CMAKE_CURRENT_BINARY_DIR}/costateConfig.cmake INSTALL_DESTINATION ${config_dir}
                                PATH_VARS CMAKE_INSTALL_BINDIR)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/costateConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/costateConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/costateConfigVersion.cmake
                ${PROJECT_SOURCE_DIR}/cmake/CostateModel.cmake ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparseKLU.cmake
                ${PROJECT_SOURCE_DIR}/cmake/FindSuiteSparseSPQR.cmake
          DESTINATION ${config_dir})
endfunction()
