# costate_ipopt: the direct transcription (method.md section 7) solved by Ipopt 3.11 with MUMPS,
# and the registry's `ipopt` backend. Without Ipopt (COSTATE_WITH_IPOPT=OFF, or pkg-config ipopt
# not found) the NLP still builds and evaluates, and solving reports itself unavailable.
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
endif()
if(NOT IPOPT_FOUND)
  set(IPOPT_FOUND OFF)
endif()
# Ipopt's headers need HAVE_CSTDDEF (pkg-config passes it too; docs/architecture.md "Toolchain facts").
costate_optional_backend(ipopt FOUND ${IPOPT_FOUND}
  DESCRIPTION "Ipopt direct transcription" REQUIRES "Ipopt (coinor-libipopt-dev, pkg-config ipopt)"
  SOURCES src/direct_transcription.cpp src/ipopt_common.cpp src/ipopt_backend.cpp
  REAL src/ipopt_solve.cpp STUB src/ipopt_solve_stub.cpp
  LINK PkgConfig::IPOPT DEFINITIONS HAVE_CSTDDEF PUBLIC_LINK costate::plugin
  PACKAGE_DEPENDENCY "pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)")
set_property(GLOBAL PROPERTY COSTATE_IPOPT_REAL ${costate_ipopt_real})  # for tests/ipopt
