# The Python package (python/) under pytest: results equal to the command's, the error mapping,
# numpy shapes and names, warm starts, tracks, save and load, verification, Ctrl-C and the GIL.
if(TARGET costate_python)
  add_test(NAME python_package
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python_package PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;COSTATE_EXECUTABLE=$<TARGET_FILE:costate>;COSTATE_SOURCE_DIR=${PROJECT_SOURCE_DIR};COSTATE_CACHE_DIR=${CMAKE_BINARY_DIR}/plugin-cache")
endif()
