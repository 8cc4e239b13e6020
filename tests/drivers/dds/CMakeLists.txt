plumbline_test(NAME dds_tests LABEL integration
  SOURCES message_codec_test.cpp dds_endpoints_test.cpp
  DEPS plumbline::drivers_dds)
