plumbline_module(NAME missions_report
  SOURCES rigid_alignment.cpp stakeout_report.cpp
  PUBLIC_DEPS plumbline::missions_plan plumbline::missions_sequencer
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
