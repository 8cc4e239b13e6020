#include "drivers/sim/ceiling_surface.hpp"

#include <cmath>

namespace plumbline::drivers::sim {

CeilingSurface::CeilingSurface(const CeilingParams& params) : params_(params) {
  for (const CeilingWave& w : params_.waves) {
    const double k = 2.0 * M_PI / w.wavelength;
    waves_.push_back({w.amplitude, k * std::cos(w.direction), k * std::sin(w.direction), w.phase});
  }
}

double CeilingSurface::height(double x, double y) const {
  double z = params_.height;
  for (const Wave& w : waves_) z += w.amplitude * std::sin(w.kx * x + w.ky * y + w.phase);
  return z;
}

const SurfaceParams& CeilingSurface::surface_at(double x, double y) const {
  for (const SurfacePatch& p : params_.patches) {
    if (x >= p.x_min && x <= p.x_max && y >= p.y_min && y <= p.y_max) return p.surface;
  }
  return params_.surface;
}

const std::string& CeilingSurface::material_at(double x, double y) const {
  for (const SurfacePatch& p : params_.patches) {
    if (x >= p.x_min && x <= p.x_max && y >= p.y_min && y <= p.y_max) return p.material;
  }
  return params_.material;
}

}  // namespace plumbline::drivers::sim
