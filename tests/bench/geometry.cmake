# The modules the benchmarks measure (one line per module as they land).
target_link_libraries(plumbline-bench PRIVATE plumbline::core_geometry)
