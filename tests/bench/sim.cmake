# The mock robot's benchmarks (bench_sim.cpp).
target_link_libraries(plumbline-bench PRIVATE plumbline::drivers_sim)
