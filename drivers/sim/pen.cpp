#include "drivers/sim/pen.hpp"

namespace plumbline::drivers::sim {

void Pen::command(bool extend, TimeNs now) {
  if (extend == commanded_) return;
  commanded_ = extend;
  effective_at_ = now + from_seconds(params_.actuation_delay);
}

void Pen::update(TimeNs now, const Eigen::Vector3d& tip_B, double ceiling_z) {
  if (effective_at_ >= 0 && now >= effective_at_) {
    effective_at_ = -1;
    if (commanded_) {
      ++extensions_;
      const bool jam_now = (params_.jam_after_actuations >= 0 && extensions_ > params_.jam_after_actuations) ||
                           (params_.jam_probability > 0.0 && random_.bernoulli(params_.jam_probability));
      if (jam_now) jammed_ = true;
      extended_ = !jammed_;
      marked_this_extension_ = false;
    } else {
      extended_ = false;
    }
  }
  if (extended_ && !marked_this_extension_ && tip_B.z() >= ceiling_z - params_.contact_tolerance) {
    Mark mark;
    mark.t_ns = now;
    mark.p_B = Eigen::Vector3d(tip_B.x() + random_.normal(params_.scatter_sigma),
                               tip_B.y() + random_.normal(params_.scatter_sigma), ceiling_z);
    marks_.push_back(mark);
    marked_this_extension_ = true;
  }
}

}  // namespace plumbline::drivers::sim
