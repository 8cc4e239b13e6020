# Actuator mapping of the resolved policies: base reference integration, end-effector wheels, and the
# 200 Hz navigation cycle that ties them to core/rmp.
plumbline_module(NAME core_control
  SOURCES omni_wheel_kinematics.cpp base_reference_integrator.cpp end_effector_integrator.cpp navigation_cycle.cpp
          tool_pose_predictor.cpp
  PUBLIC_DEPS plumbline::core_rmp plumbline::core_geometry plumbline::core_common Eigen3::Eigen)
