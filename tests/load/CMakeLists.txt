# plumbline-load: the load figures of issue 7 against a running service and mock robot (a measuring
# tool, run by hand or by deploy/load.sh; not a test).
add_executable(plumbline-load plumbline_load.cpp)
target_link_libraries(plumbline-load PRIVATE service_test_client plumbline::drivers_dds CLI11::CLI11 Threads::Threads
                                             plumbline_warnings)
target_include_directories(plumbline-load PRIVATE ${CMAKE_SOURCE_DIR})
set_target_properties(plumbline-load PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
