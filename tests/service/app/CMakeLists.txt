plumbline_test(NAME service_control_loop_tests LABEL integration TIMEOUT 60
  SOURCES control_loop_test.cpp
  DEPS plumbline::service_app)
plumbline_test(NAME service_stream_messages_tests LABEL unit
  SOURCES stream_messages_test.cpp
  DEPS plumbline::service_app)
plumbline_test(NAME service_runtime_config_tests LABEL unit
  SOURCES runtime_config_test.cpp
  DEPS plumbline::service_app plumbline::plumbline_config)
target_compile_definitions(service_runtime_config_tests PRIVATE PLUMBLINE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
