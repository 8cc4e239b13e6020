plumbline_test(NAME drivers_sim_tests LABEL unit
  SOURCES physics_test.cpp sensors_test.cpp determinism_test.cpp
  DEPS plumbline::drivers_sim plumbline_test_support)
