# costate's Python package: the extension module costate._costate (pybind11 over run/ and roads/)
# and python/costate/__init__.py, laid out as build/python/costate/ (PYTHONPATH=build/python) and
# installed into <prefix>/${COSTATE_PYTHON_INSTALL_DIR}.
pybind11_add_module(costate_python MODULE NO_EXTRAS src/module.cpp src/tracks.cpp)
set_target_properties(costate_python PROPERTIES
  OUTPUT_NAME _costate
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/costate)
target_link_libraries(costate_python PRIVATE costate::run costate::roads costate::idas)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(costate_python PRIVATE -Wall -Wextra)
endif()
configure_file(costate/__init__.py ${CMAKE_BINARY_DIR}/python/costate/__init__.py COPYONLY)

set(COSTATE_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the costate Python package, relative to the prefix")
install(TARGETS costate_python LIBRARY DESTINATION ${COSTATE_PYTHON_INSTALL_DIR}/costate)
install(FILES costate/__init__.py DESTINATION ${COSTATE_PYTHON_INSTALL_DIR}/costate)
