# SuiteSparse 5.12 (Debian 12) has neither a CMake config nor a pkg-config file: find KLU by hand.
find_path(SuiteSparseKLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
find_library(SuiteSparseKLU_KLU_LIBRARY klu)
find_library(SuiteSparseKLU_AMD_LIBRARY amd)
find_library(SuiteSparseKLU_COLAMD_LIBRARY colamd)
find_library(SuiteSparseKLU_BTF_LIBRARY btf)
find_library(SuiteSparseKLU_CONFIG_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(SuiteSparseKLU REQUIRED_VARS SuiteSparseKLU_INCLUDE_DIR
  SuiteSparseKLU_KLU_LIBRARY SuiteSparseKLU_AMD_LIBRARY SuiteSparseKLU_COLAMD_LIBRARY
  SuiteSparseKLU_BTF_LIBRARY SuiteSparseKLU_CONFIG_LIBRARY)
if(SuiteSparseKLU_FOUND AND NOT TARGET SuiteSparse::KLU)
  add_library(SuiteSparse::KLU INTERFACE IMPORTED)
  set_target_properties(SuiteSparse::KLU PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SuiteSparseKLU_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SuiteSparseKLU_KLU_LIBRARY};${SuiteSparseKLU_BTF_LIBRARY};${SuiteSparseKLU_AMD_LIBRARY};${SuiteSparseKLU_COLAMD_LIBRARY};${SuiteSparseKLU_CONFIG_LIBRARY}")
endif()
