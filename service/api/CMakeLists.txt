# service/api: configuration, authentication and rate limits of the service's network side, and the
# HTTP/WebSocket server (Boost.Beast stays inside this folder's .cpp files).
plumbline_module(NAME service_api
  SOURCES service_config.cpp authenticator.cpp
  PUBLIC_DEPS plumbline::service_store plumbline::plumbline_config nlohmann_json::nlohmann_json)
