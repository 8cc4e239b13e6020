# core/estimation benchmarks (bench_estimation.cpp) use the synthetic flight generator.
target_link_libraries(plumbline-bench PRIVATE plumbline::core_estimation plumbline_synthetic)
