plumbline_test(NAME config_tests LABEL unit
  SOURCES robot_config_test.cpp
  DEPS plumbline::plumbline_config)
