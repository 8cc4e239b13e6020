plumbline_test(NAME config_tests LABEL unit
  SOURCES robot_config_test.cpp estimator_config_test.cpp
  DEPS plumbline::plumbline_config)

plumbline_test(NAME policies_config_tests LABEL unit
  SOURCES policies_config_test.cpp
  DEPS plumbline::plumbline_config)

plumbline_test(NAME scenario_config_tests LABEL unit
  SOURCES scenario_config_test.cpp
  DEPS plumbline::scenario_config)
