# Real-time scheduling of the threads that pace robot I/O (the service's control thread, the mock
# robot's wall-clock loop) and the idle pollers that keep their CPUs awake.
plumbline_module(NAME drivers_realtime
  SOURCES realtime_priority.cpp hybrid_wait.cpp idle_poller.cpp)
