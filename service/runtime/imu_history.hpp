#pragma once
// ImuHistory: the newest IMU samples in a fixed ring, and the propagation of a NavState over them to the
// newest stamp: each sample held until the next one, exactly the steps of Estimator::latest()
// (LocalSmoother::propagate_to), so a state propagated here equals the estimator's own. Allocates only
// at construction; for the 200 Hz control thread.

#include <cstddef>
#include <vector>

#include "core/common/measurements.hpp"
#include "core/estimation/nav_state.hpp"

namespace plumbline::runtime {

class ImuHistory {
 public:
  /// Keeps the newest `capacity` samples (at least 2); `gravity` [m/s^2] as the estimator's.
  ImuHistory(std::size_t capacity, double gravity);

  /// Appends a sample (stamps increasing; an older or repeated stamp is ignored).
  void push(const ImuSample& sample);
  std::size_t size() const { return size_; }
  /// The newest sample (requires size() > 0).
  const ImuSample& newest() const { return at(size_ - 1); }

  /// Carries `nav` from its stamp to the newest sample's. False, and `nav` unchanged, when the history
  /// no longer reaches back to nav.t_ns (the samples since are forgotten). A state at or after the
  /// newest stamp is returned as it is.
  bool propagate_to_newest(estimation::NavState& nav) const;

 private:
  const ImuSample& at(std::size_t k) const { return ring_[(oldest() + k) % ring_.size()]; }
  std::size_t oldest() const { return (head_ + ring_.size() - size_) % ring_.size(); }

  std::vector<ImuSample> ring_;
  double gravity_;
  std::size_t head_ = 0;  // next slot to write
  std::size_t size_ = 0;
};

}  // namespace plumbline::runtime
