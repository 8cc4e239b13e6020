# plumbline_synthetic: the deterministic IMU/VIO/prism generator from a known trajectory (reused by the
# tests of later issues).
add_library(plumbline_synthetic STATIC synthetic_flight.cpp)
target_include_directories(plumbline_synthetic PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(plumbline_synthetic PUBLIC plumbline::core_geometry plumbline::core_common
                                          PRIVATE plumbline_warnings plumbline_sanitizers)
