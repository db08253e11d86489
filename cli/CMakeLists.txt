# The `costate` command: argument parsing and printing over the run API (run/).
add_executable(costate main.cpp solve_command.cpp other_commands.cpp track_command.cpp verify_command.cpp direct_command.cpp)
target_compile_definitions(costate PRIVATE COSTATE_VERSION="${PROJECT_VERSION}")
target_link_libraries(costate PRIVATE costate::roads)  # costate track (track_command.cpp)
target_link_libraries(costate PRIVATE costate::run costate::idas)  # verify --shooting: IDAS, or a stub saying why not
install(TARGETS costate RUNTIME DESTINATION bin)
