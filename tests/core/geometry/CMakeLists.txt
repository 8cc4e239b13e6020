plumbline_test(NAME geometry_tests LABEL unit
  SOURCES so3_test.cpp se3_test.cpp ceres_manifolds_test.cpp frame_chain_test.cpp
  DEPS plumbline::core_geometry plumbline_test_support GTest::gmock)
