# core/rmp and core/control: BM_RmpCycle, the 200 Hz navigation cycle.
target_link_libraries(plumbline-bench PRIVATE plumbline::core_control plumbline::core_rmp)
