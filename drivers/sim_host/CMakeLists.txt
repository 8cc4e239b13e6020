# drivers/sim_host: the mock robot as its own process (plumbline-mock-robot) on the robot link's DDS
# topics, paced to the wall clock, with the robot's own failsafe for a lost service.
plumbline_module(NAME drivers_sim_host
  SOURCES service_loss_failsafe.cpp mock_robot_process.cpp
  PUBLIC_DEPS plumbline::drivers_sim plumbline::drivers_dds
  PRIVATE_DEPS plumbline::scenario_config plumbline::drivers_realtime nlohmann_json::nlohmann_json spdlog::spdlog)

add_executable(plumbline-mock-robot main.cpp)
target_link_libraries(plumbline-mock-robot PRIVATE plumbline::drivers_sim_host CLI11::CLI11 spdlog::spdlog
                                                    plumbline_warnings plumbline_sanitizers)
