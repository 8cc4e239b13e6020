# The hybrid wait, the arrival predictor, the threads made real-time and the idle pollers (drivers/realtime).
plumbline_test(NAME drivers_realtime_tests LABEL unit
  SOURCES hybrid_wait_test.cpp arrival_predictor_test.cpp realtime_priority_test.cpp idle_poller_test.cpp
  DEPS plumbline::drivers_realtime plumbline::core_common Threads::Threads)
