#pragma once
// The ceiling the end-effector rolls on: a horizontal plane at the scenario's height plus an optional
// unevenness of a few sinusoids (sized within DIN 18202 flatness tolerances), and the material under
// a point (concrete by default, patches such as paper sheets with their own friction).
//
// The contact normal is taken as vertical: the unevenness' slopes stay below 1e-2 rad, so the error in
// the normal force's direction is below 1%.

#include "drivers/sim/scenario.hpp"

namespace plumbline::drivers::sim {

class CeilingSurface {
 public:
  explicit CeilingSurface(const CeilingParams& params);

  /// Height of the ceiling's underside in B at (x, y) [m].
  double height(double x, double y) const;
  /// The material at (x, y): the first patch containing the point, else the ceiling's own.
  const SurfaceParams& surface_at(double x, double y) const;
  /// Name of the material at (x, y).
  const std::string& material_at(double x, double y) const;

 private:
  struct Wave {
    double amplitude, kx, ky, phase;
  };
  CeilingParams params_;
  std::vector<Wave> waves_;
};

}  // namespace plumbline::drivers::sim
