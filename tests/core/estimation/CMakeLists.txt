plumbline_test(NAME estimation_tests LABEL unit
  SOURCES imu_preintegration_test.cpp factors_test.cpp
  DEPS plumbline::core_estimation plumbline_test_support)
