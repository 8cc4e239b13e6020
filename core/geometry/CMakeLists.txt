plumbline_module(NAME core_geometry
  SOURCES so3.cpp se3.cpp ceres_manifolds.cpp
  PUBLIC_DEPS plumbline::core_common Eigen3::Eigen Ceres::ceres)
