# The `plumbline` command-line tool: one file per subcommand.
add_executable(plumbline main.cpp plan_command.cpp)
target_link_libraries(plumbline PRIVATE plumbline::missions_plan CLI11::CLI11 plumbline_warnings plumbline_sanitizers)
target_include_directories(plumbline PRIVATE ${CMAKE_SOURCE_DIR})
