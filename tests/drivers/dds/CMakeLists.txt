plumbline_test(NAME dds_tests LABEL integration LOCK dds_domain
  SOURCES message_codec_test.cpp dds_endpoints_test.cpp dds_robot_link_test.cpp
  DEPS plumbline::drivers_dds)
