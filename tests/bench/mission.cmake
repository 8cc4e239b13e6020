# Whole lock-step missions (bench_mission.cpp).
target_link_libraries(plumbline-bench PRIVATE plumbline::service_runtime plumbline::scenario_config
                                              plumbline::plumbline_config plumbline::missions_plan)
