# Header-only vocabulary of core: time stamps and sensor samples.
add_library(core_common INTERFACE)
add_library(plumbline::core_common ALIAS core_common)
target_include_directories(core_common INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(core_common INTERFACE Eigen3::Eigen)
