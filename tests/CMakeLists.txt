# One sub-folder per source folder, each owning its CMakeLists (tests mirror the source tree).
foreach(dir symbolic plugin newton cli examples)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
