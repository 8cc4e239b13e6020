plumbline_test(NAME drivers_sim_host_tests LABEL unit
  SOURCES service_loss_failsafe_test.cpp wall_clock_pacer_test.cpp
  DEPS plumbline::drivers_sim_host)

# The mock robot as a process over DDS on loopback.
plumbline_test(NAME mock_robot_process_tests LABEL integration LOCK dds_domain TIMEOUT 60
  SOURCES mock_robot_process_test.cpp
  DEPS plumbline::drivers_dds plumbline_child_process)
target_compile_definitions(mock_robot_process_tests PRIVATE
  PLUMBLINE_MOCK_ROBOT_BIN="$<TARGET_FILE:plumbline-mock-robot>")
add_dependencies(mock_robot_process_tests plumbline-mock-robot)
