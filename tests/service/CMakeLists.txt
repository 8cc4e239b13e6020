plumbline_test(NAME service_store_tests LABEL unit
  SOURCES store_test.cpp
  DEPS plumbline::service_store)
plumbline_test(NAME service_auth_tests LABEL unit
  SOURCES service_config_test.cpp authenticator_test.cpp
  DEPS plumbline::service_api)
