// The service keeps one estimator for its whole life: a mission, a rest on the ground (the robot off,
// the operator preparing the next plan), then the next mission on the same estimator. The second flight
// must be as good as the first, however long the rest. Lock-step, with the estimator in the loop.

#include <chrono>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

#include "config/estimator_config.hpp"
#include "config/scenario_config.hpp"
#include "missions/plan/plan_format.hpp"
#include "service/runtime/estimator_state_source.hpp"
#include "service/runtime/lockstep_mission.hpp"

namespace plumbline::runtime {
namespace {

const std::string kRoot = PLUMBLINE_SOURCE_DIR;

struct Flight {
  bool finished = false;
  std::vector<missions::Transition> transitions;
  std::size_t marks = 0;
  double worst_error = 0.0;  ///< |believed - true| base position over the flight [m]
};

class Robot {
 public:
  explicit Robot(const drivers::sim::Scenario& scenario)
      : options_(options_for(scenario)),
        robot_(scenario),
        estimator_(config::load_estimator_params(kRoot + "/deploy/config/estimator.json"), scenario.cad_extrinsics) {
    estimator_.set_heading_guess(scenario.start.yaw);
  }

  /// Cycles a runtime for `seconds` (a mission: started after a second on the ground, until it ends),
  /// the estimator fed every `batch_cycles` cycles.
  Flight run(std::vector<missions::TargetState> targets, double seconds, const char* name, int batch_cycles = 1) {
    Batching batching(estimator_, batch_cycles);
    MissionRuntime runtime(options_.params, std::move(targets), robot_, batching);
    const bool mission = !runtime.sequencer().targets().empty();
    if (mission) {
      cycle(runtime, 1.0);
      EXPECT_TRUE(runtime.start().ok) << name;
    }
    Flight f;
    const TimeNs end = robot_.now() + from_seconds(seconds);
    while (robot_.now() < end && !(mission && runtime.finished())) {
      const CycleRecord& r = step(runtime);
      for (missions::Transition& t : runtime.sequencer().take_transitions()) {
        if (std::getenv("PLUMBLINE_TRACE_PHASES")) {
          std::printf("%s t=%8.2f %-12s %s\n", name, to_seconds(t.t_ns), std::string(missions::phase_name(t.to)).c_str(),
                      t.reason.c_str());
        }
        f.transitions.push_back(std::move(t));
      }
      f.marks += runtime.sequencer().take_marks().size();
      if (r.state.initialized) {
        const Eigen::Vector3d p_BI = (r.state.X_BO * r.state.X_OI).translation();
        f.worst_error = std::max(f.worst_error, (p_BI - robot_.X_BI().translation()).norm());
      }
    }
    f.finished = mission && runtime.finished();
    return f;
  }

 private:
  /// The estimator fed as the service's solver thread feeds it when it is behind: the samples of many
  /// control cycles in one batch, then one step.
  class Batching : public StateSource {
   public:
    Batching(EstimatorStateSource& inner, int cycles) : inner_(inner), cycles_(cycles) {}
    void add(const drivers::SensorBatch& batch) override {
      pending_.imu.insert(pending_.imu.end(), batch.imu.begin(), batch.imu.end());
      pending_.vio.insert(pending_.vio.end(), batch.vio.begin(), batch.vio.end());
      pending_.prism.insert(pending_.prism.end(), batch.prism.begin(), batch.prism.end());
      if (++count_ % cycles_ != 0) return;
      inner_.add(pending_);
      pending_.clear();
    }
    StateEstimate estimate(TimeNs t_ns, const geometry::RigidTransform& X_ST) override {
      return inner_.estimate(t_ns, X_ST);
    }

   private:
    EstimatorStateSource& inner_;
    int cycles_;
    long count_ = 0;
    drivers::SensorBatch pending_;
  };

  const CycleRecord& step(MissionRuntime& runtime) {
    for (long k = 0; k < steps_per_cycle(); ++k) robot_.step();
    return runtime.cycle();
  }
  void cycle(MissionRuntime& runtime, double seconds) {
    const TimeNs end = robot_.now() + from_seconds(seconds);
    while (robot_.now() < end) step(runtime);
  }
  long steps_per_cycle() const { return std::max<long>(1, options_.params.control_period_ns / robot_.period()); }

  LockstepOptions options_;
  drivers::sim::MockRobot robot_;
  EstimatorStateSource estimator_;
};

double env_or(const char* name, double fallback) {
  const char* s = std::getenv(name);
  return s ? std::atof(s) : fallback;
}
// Ten minutes on the ground, the estimator fed in batches of a second (as when the solver thread fell
// behind on a loaded machine, which the service did at 10x); PLUMBLINE_REST_S and PLUMBLINE_REST_BATCH
// (cycles per batch, 1: every cycle) change them, PLUMBLINE_TRACE_PHASES prints the flights.
double rest_seconds() { return env_or("PLUMBLINE_REST_S", 600.0); }

TEST(SecondMission, FliesAsWellAsTheFirstAfterARestOnTheGround) {
  drivers::sim::Scenario scenario = config::load_scenario(kRoot + "/missions/scenarios/default.json");
  const missions::PlanParseResult plan =
      missions::parse_plan_file(kRoot + "/missions/examples/single-point.json", std::nullopt, {});
  ASSERT_TRUE(plan.ok());
  Robot robot(scenario);
  const Flight first = robot.run(targets_of(*plan.plan), 300.0, "first");
  Flight rest;
  for (double done = 0.0; done < rest_seconds(); done += 100.0) {
    const auto w0 = std::chrono::steady_clock::now();
    const Flight part = robot.run({}, std::min(100.0, rest_seconds() - done), "rest",
                                  static_cast<int>(env_or("PLUMBLINE_REST_BATCH", 200)));
    rest.worst_error = std::max(rest.worst_error, part.worst_error);
    if (std::getenv("PLUMBLINE_TRACE_PHASES")) {
      std::printf("rest %5.0f s: worst %.1f mm, %.2f s of wall time per 100 s\n", done, part.worst_error * 1e3,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    }
  }
  const Flight second = robot.run(targets_of(*plan.plan), 300.0, "second");
  std::printf("first: %zu marks, worst base error %.1f mm; rest %.0f s: worst %.1f mm; second: %zu marks, worst "
              "%.1f mm\n",
              first.marks, first.worst_error * 1e3, rest_seconds(), rest.worst_error * 1e3, second.marks,
              second.worst_error * 1e3);
  ASSERT_TRUE(first.finished);
  EXPECT_EQ(first.marks, 1u);
  ASSERT_TRUE(second.finished);
  EXPECT_EQ(second.marks, 1u);
  EXPECT_EQ(second.transitions.back().to, missions::Phase::kDone);
  EXPECT_LT(second.worst_error, 2.0 * std::max(first.worst_error, 0.02));
}

}  // namespace
}  // namespace plumbline::runtime
