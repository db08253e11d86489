# The `costate` command: gen, build, solve, plot.
add_executable(costate main.cpp solve_command.cpp other_commands.cpp verify_command.cpp)
target_compile_definitions(costate PRIVATE COSTATE_VERSION="${PROJECT_VERSION}")
target_link_libraries(costate PRIVATE costate::symbolic costate::plugin costate::newton costate::adapters)
if(TARGET costate::idas)  # verify --shooting (adapters/idas, optional)
  target_link_libraries(costate PRIVATE costate::idas)
  target_compile_definitions(costate PRIVATE COSTATE_WITH_IDAS=1)
endif()
install(TARGETS costate RUNTIME DESTINATION bin)
