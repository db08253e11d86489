# costate_plugin: the C ABI, the loader, Problem and the discretisation.
add_library(costate_abi INTERFACE)
target_include_directories(costate_abi INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
add_library(costate::abi ALIAS costate_abi)
