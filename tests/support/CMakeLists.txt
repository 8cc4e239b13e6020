# plumbline_synthetic: the deterministic IMU/VIO/prism generator from a known trajectory (reused by the
# tests of later issues).
add_library(plumbline_synthetic STATIC synthetic_flight.cpp)
target_include_directories(plumbline_synthetic PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(plumbline_synthetic PUBLIC plumbline::core_geometry plumbline::core_common
                                          PRIVATE plumbline_warnings plumbline_sanitizers)

# plumbline_child_process: starting, signalling and waiting for the project's executables as separate
# processes (the mock robot, the service) in the integration tests.
add_library(plumbline_child_process STATIC child_process.cpp)
target_include_directories(plumbline_child_process PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(plumbline_child_process PRIVATE plumbline_warnings plumbline_sanitizers)
