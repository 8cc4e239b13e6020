# config: JSON loaders for the plain parameter structs of core/ (core stays free of JSON and I/O).
plumbline_module(NAME plumbline_config
  SOURCES json_fields.cpp robot_config.cpp policies_config.cpp estimator_config.cpp
  PUBLIC_DEPS plumbline::core_geometry plumbline::core_control nlohmann_json::nlohmann_json)
