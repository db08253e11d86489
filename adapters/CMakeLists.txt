# One sub-folder per backend; each is a library seeing only plugin/'s Problem and NonlinearSystem.
add_subdirectory(newton)
