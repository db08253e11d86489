# SuiteSparseQR (the sparse QR of SuiteSparse 5.12, Debian 12: no CMake config or pkg-config file),
# for the least-squares costates (plugin/src/discretisation.cpp) through Eigen's SPQRSupport.
# Its target is SuiteSparseSPQR::SPQR: Ceres's FindSuiteSparse module defines SuiteSparse::SPQR.
find_path(SuiteSparseSPQR_INCLUDE_DIR SuiteSparseQR.hpp PATH_SUFFIXES suitesparse)
find_library(SuiteSparseSPQR_SPQR_LIBRARY spqr)
find_library(SuiteSparseSPQR_CHOLMOD_LIBRARY cholmod)
find_library(SuiteSparseSPQR_CONFIG_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseSPQR REQUIRED_VARS SuiteSparseSPQR_INCLUDE_DIR
  SuiteSparseSPQR_SPQR_LIBRARY SuiteSparseSPQR_CHOLMOD_LIBRARY SuiteSparseSPQR_CONFIG_LIBRARY)
if(SuiteSparseSPQR_FOUND AND NOT TARGET SuiteSparseSPQR::SPQR)
  add_library(SuiteSparseSPQR::SPQR INTERFACE IMPORTED)
  set_target_properties(SuiteSparseSPQR::SPQR PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparseSPQR_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparseSPQR_SPQR_LIBRARY};${SuiteSparseSPQR_CHOLMOD_LIBRARY};${SuiteSparseSPQR_CONFIG_LIBRARY}")
endif()
