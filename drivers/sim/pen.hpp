#pragma once
// The retractable marker pen at the center of the platform (pen tip T).
//
// A command takes actuation_delay to take effect. The extended tip lies in T's xy plane, so it touches
// the ceiling exactly when the platform does; it leaves one mark per extension, at the moment it first
// touches (within contact_tolerance), at the true tip position plus a Gaussian scatter. A jammed pen
// stays retracted whatever is commanded, and its feedback says so (the sequencer's pen-state check).

#include <vector>

#include <Eigen/Core>

#include "core/common/time.hpp"
#include "drivers/sim/physics_params.hpp"
#include "drivers/sim/random.hpp"

namespace plumbline::drivers::sim {

/// A mark on the ceiling with its true position in B.
struct Mark {
  TimeNs t_ns = 0;
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  ///< [m]
};

class Pen {
 public:
  Pen(const PenParams& params, Random random) : params_(params), random_(random) {}

  /// A new command at time `now` (repeats of the current command change nothing).
  void command(bool extend, TimeNs now);
  /// Advances to `now`; `tip_B` is the true tip position, `ceiling_z` the ceiling's height above it.
  void update(TimeNs now, const Eigen::Vector3d& tip_B, double ceiling_z);

  bool extended() const { return extended_; }
  bool jammed() const { return jammed_; }
  const std::vector<Mark>& marks() const { return marks_; }

 private:
  PenParams params_;
  Random random_;
  bool commanded_ = false;
  TimeNs effective_at_ = -1;  // when the pending command takes effect; -1 none pending
  bool extended_ = false;
  bool jammed_ = false;
  bool marked_this_extension_ = false;
  int extensions_ = 0;
  std::vector<Mark> marks_;
};

}  // namespace plumbline::drivers::sim
