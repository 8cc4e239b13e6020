plumbline_test(NAME estimation_tests LABEL unit
  SOURCES imu_preintegration_test.cpp imu_covariance_step_test.cpp factors_test.cpp marginalization_test.cpp
  DEPS plumbline::core_estimation plumbline_test_support)
plumbline_test(NAME estimation_flight_tests LABEL integration
  SOURCES local_smoother_test.cpp local_smoother_solve_test.cpp estimator_flight_test.cpp global_graph_test.cpp
  DEPS plumbline::core_estimation plumbline_synthetic plumbline_test_support)
