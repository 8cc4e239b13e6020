include(GoogleTest)

# Shared test support: seeded samplers and numerical differentiation (header-only).
add_library(plumbline_test_support INTERFACE)
target_include_directories(plumbline_test_support INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(plumbline_test_support INTERFACE Eigen3::Eigen)
add_subdirectory(support)

# The tests mirror the source tree; folders of later issues join as they land.
foreach(dir core/geometry core/estimation core/rmp core/control config missions drivers service cli integration e2e
            fuzz load)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# One benchmark binary, build/bin/plumbline-bench: every bench_*.cpp in tests/bench.
file(GLOB PLUMBLINE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
add_executable(plumbline-bench ${PLUMBLINE_BENCH_SOURCES})
target_link_libraries(plumbline-bench PRIVATE benchmark::benchmark benchmark::benchmark_main plumbline_warnings
                                              plumbline_test_support)
# Each module's benchmarks declare what they link in tests/bench/<module>.cmake.
file(GLOB PLUMBLINE_BENCH_DEPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cmake)
foreach(deps ${PLUMBLINE_BENCH_DEPS})
  include(${deps})
endforeach()
