plumbline_module(NAME missions_sequencer
  SOURCES phase.cpp mission_sequencer.cpp
  PUBLIC_DEPS plumbline::core_common plumbline::core_rmp Eigen3::Eigen)
