# Riemannian Motion Policies: policy values, natural-form resolution, the attractor, the five policies.
plumbline_module(NAME core_rmp
  SOURCES policies.cpp
  PUBLIC_DEPS plumbline::core_geometry plumbline::core_common Eigen3::Eigen)
