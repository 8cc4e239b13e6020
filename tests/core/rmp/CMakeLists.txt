plumbline_test(NAME rmp_tests LABEL unit
  SOURCES rmp_test.cpp attractor_test.cpp policies_test.cpp closed_loop_test.cpp fast_atan2_test.cpp
  DEPS plumbline::core_rmp plumbline_test_support)
