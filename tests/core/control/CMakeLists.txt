plumbline_test(NAME control_tests LABEL unit
  SOURCES omni_wheel_kinematics_test.cpp integrators_test.cpp navigation_cycle_test.cpp
    navigation_cycle_regression_test.cpp tool_pose_predictor_test.cpp
  DEPS plumbline::core_control plumbline_test_support)
