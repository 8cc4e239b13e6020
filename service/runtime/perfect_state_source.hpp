#pragma once
// Ground truth from the mock robot as the state: the paper's motion-capture setup of the design
// validation (E1), and the way to test navigation apart from estimation. Zero uncertainty.

#include "drivers/sim/mock_robot.hpp"
#include "service/runtime/state_source.hpp"

namespace plumbline::runtime {

class PerfectStateSource final : public StateSource {
 public:
  explicit PerfectStateSource(const drivers::sim::MockRobot& robot) : robot_(robot) {}
  void add(const drivers::SensorBatch&) override {}
  StateEstimate estimate(TimeNs, const geometry::RigidTransform&) override {
    StateEstimate s;
    s.X_BO = robot_.X_BO();
    s.X_OI = robot_.X_OI();
    s.v_OI_O = robot_.v_OI_O();
    s.w_OI_I = robot_.base_state().w_BI_I;
    return s;
  }

 private:
  const drivers::sim::MockRobot& robot_;
};

}  // namespace plumbline::runtime
