# One sub-folder per backend; each is a library seeing only plugin/'s Problem and NonlinearSystem.
add_subdirectory(newton)
add_subdirectory(continuation)  # the continuation driver, for every backend
add_subdirectory(registry)  # SolverBackend, OptionTable, the registry by name (newton, kinsol, ceres)
add_subdirectory(kinsol)    # COSTATE_WITH_KINSOL, a stub without SUNDIALS
add_subdirectory(ceres)     # COSTATE_WITH_CERES, a stub without Ceres
add_subdirectory(idas)     # COSTATE_WITH_IDAS: shooting verification; a stub without SUNDIALS
add_subdirectory(ipopt)    # COSTATE_WITH_IPOPT: direct transcription; a stub solve without Ipopt
