// The estimator's hot paths: one IMU sample of preintegration, one 30 Hz local update on a full 0.5 s
// window (paper and keyframe layouts, and paper layout with Ceres's stock options), one 5 Hz global update
// on a full 20 s window. Each update is fed the 1/30 s (1/5 s) of synthetic data that precedes it, outside
// the timed region, so the window moves exactly as in flight.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <memory>
#include <vector>

#include "core/estimation/global_graph.hpp"
#include "core/estimation/imu_preintegration.hpp"
#include "core/estimation/local_smoother.hpp"
#include "tests/support/synthetic_flight.hpp"

namespace {

using namespace plumbline;
using namespace plumbline::estimation;
using plumbline::testing::SensorEvent;

// Google Benchmark reports means; the tail is measured here. Each timed call (or batch) is timed by the
// thread's CPU clock and the wall clock, and the median and 99th percentile of those go out as counters
// (cpu_p50, cpu_p99, wall_p99; per call, in the benchmark's unit).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct TailTimer {
  std::vector<double> cpu;
  std::vector<double> wall;
  double cpu0 = 0.0;
  double wall0 = 0.0;
  void start() {
    cpu0 = thread_cpu_s();
    wall0 = wall_s();
  }
  void stop(int calls = 1) {
    cpu.push_back((thread_cpu_s() - cpu0) / calls);
    wall.push_back((wall_s() - wall0) / calls);
  }
  static double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
  }
  void report(benchmark::State& state, double unit) const {
    state.counters["cpu_p50"] = percentile(cpu, 0.5) * unit;
    state.counters["cpu_p99"] = percentile(cpu, 0.99) * unit;
    state.counters["wall_p99"] = percentile(wall, 0.99) * unit;
  }
};

void BM_ImuPreintegrate(benchmark::State& state) {
  const Eigen::Vector3d a(0.1, -0.2, 9.8);
  const Eigen::Vector3d w(0.01, 0.02, -0.03);
  // A keyframe interval's worth, then start over (keeps the sample store bounded); starting over is part
  // of the cost, as every interval starts a preintegration.
  constexpr int kBatch = 100;
  ImuPreintegration pre(ImuNoiseParams{}, ImuBias{});
  int n = 0;
  for (auto _ : state) {
    pre.integrate(a, w, 0.005);
    if (++n == kBatch) {
      benchmark::DoNotOptimize(pre.delta_p());
      pre = ImuPreintegration(ImuNoiseParams{}, ImuBias{});
      n = 0;
    }
  }
  // One sample is too short to time alone: the tail counters are per sample over batches, timed after the
  // loop so that neither timer's clock reads (system calls here) fall inside the other's window.
  TailTimer tail;
  for (int batch = 0; batch < 2000; ++batch) {
    ImuPreintegration timed(ImuNoiseParams{}, ImuBias{});
    tail.start();
    for (int i = 0; i < kBatch; ++i) timed.integrate(a, w, 0.005);
    tail.stop(kBatch);
    benchmark::DoNotOptimize(timed.delta_p());
  }
  tail.report(state, 1e9);  // ns
}
BENCHMARK(BM_ImuPreintegrate);

// The machine's own tail, for reading the others' `cpu_p99`: a fixed batch of arithmetic (16 independent
// multiply-adds a round, in registers, no memory traffic, no branch that depends on data) about as long as
// the preintegration's 100-sample batch, timed the same way. Whatever its p99 exceeds its median by is
// the machine's (a core slowed for a while on a shared host), not any code's.
void BM_TailReference(benchmark::State& state) {
  auto batch = [](double seed) {
    double a[16];
    for (int k = 0; k < 16; ++k) a[k] = seed + k;
    for (int i = 0; i < 3300; ++i) {
      for (int k = 0; k < 16; ++k) a[k] = a[k] * 0.9999999 + 0.5;
    }
    double sum = 0.0;
    for (int k = 0; k < 16; ++k) sum += a[k];
    return sum;
  };
  double seed = 1.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(seed = batch(seed) * 1e-9);
  }
  TailTimer tail;
  for (int b = 0; b < 2000; ++b) {
    tail.start();
    benchmark::DoNotOptimize(seed = batch(seed) * 1e-9);
    tail.stop();
  }
  tail.report(state, 1e6);  // us
}
BENCHMARK(BM_TailReference)->Unit(benchmark::kMicrosecond);

const plumbline::testing::SyntheticFlight& bench_flight() {
  static const plumbline::testing::SyntheticFlight flight = [] {
    plumbline::testing::StreamParams streams;
    streams.duration_s = 120.0;
    return plumbline::testing::SyntheticFlight({}, {}, streams);
  }();
  return flight;
}

struct LocalFeeder {
  LocalFeeder(LocalGraphMode mode, LocalSolver solver) {
    LocalSmootherParams params;
    params.mode = mode;
    params.solver = solver;
    smoother = std::make_unique<LocalSmoother>(ImuNoiseParams{}, params, bench_flight().extrinsics());
  }
  /// Feeds events up to the next update time; false when the flight is over.
  bool feed() {
    const auto& events = bench_flight().events();
    next_update += kNsPerSecond / 30;
    while (index < events.size() && events[index].arrival_ns < next_update) {
      const SensorEvent& e = events[index++];
      if (e.kind == SensorEvent::Kind::kImu) smoother->add_imu(e.imu);
      if (e.kind == SensorEvent::Kind::kVio) smoother->add_vio(e.vio);
      if (e.kind == SensorEvent::Kind::kPrism) {
        smoother->add_prism(e.prism, bench_flight().X_BO(e.prism.t_ns).rotation());
      }
    }
    return index < events.size();
  }
  std::unique_ptr<LocalSmoother> smoother;
  std::size_t index = 0;
  TimeNs next_update = 0;
};

// solver: the configured one (the dedicated solve by default) or ceres::Solve with the configured options;
// stock: ceres::Solve with Ceres's default options.
void local_update(benchmark::State& state, LocalGraphMode mode, LocalSolver solver, bool stock = false) {
  auto feeder = std::make_unique<LocalFeeder>(mode, solver);
  for (int i = 0; i < 45; ++i) {  // 1.5 s: a full window, marginalization running
    feeder->feed();
    feeder->smoother->update();
  }
  const ceres::Solver::Options stock_options;
  TailTimer tail;
  for (auto _ : state) {
    state.PauseTiming();
    if (!feeder->feed()) {
      feeder = std::make_unique<LocalFeeder>(mode, solver);
      for (int i = 0; i < 45; ++i) {
        feeder->feed();
        feeder->smoother->update();
      }
      feeder->feed();
    }
    state.ResumeTiming();
    tail.start();
    if (stock) {
      benchmark::DoNotOptimize(feeder->smoother->update_with(stock_options));
    } else {
      benchmark::DoNotOptimize(feeder->smoother->update());
    }
    tail.stop();
  }
  state.counters["nodes"] = feeder->smoother->num_nodes();
  tail.report(state, 1e3);  // ms
}

constexpr LocalSolver kDefaultSolver = LocalSmootherParams{}.solver;
void BM_LocalSmootherUpdate_paper(benchmark::State& state) { local_update(state, LocalGraphMode::kPaper, kDefaultSolver); }
void BM_LocalSmootherUpdate_keyframe(benchmark::State& state) {
  local_update(state, LocalGraphMode::kKeyframe, kDefaultSolver);
}
void BM_LocalSmootherUpdate_paper_stock(benchmark::State& state) {
  local_update(state, LocalGraphMode::kPaper, LocalSolver::kCeres, true);
}
// The same updates through ceres::Solve with the configured options (LocalSolver::kCeres): the dedicated
// solve's gain as a ratio measured in one run.
void BM_LocalSmootherUpdate_paper_ceres(benchmark::State& state) {
  local_update(state, LocalGraphMode::kPaper, LocalSolver::kCeres);
}
void BM_LocalSmootherUpdate_keyframe_ceres(benchmark::State& state) {
  local_update(state, LocalGraphMode::kKeyframe, LocalSolver::kCeres);
}
BENCHMARK(BM_LocalSmootherUpdate_paper)->Name("BM_LocalSmootherUpdate/paper")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalSmootherUpdate_keyframe)->Name("BM_LocalSmootherUpdate/keyframe")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalSmootherUpdate_paper_stock)->Name("BM_LocalSmootherUpdate/paper_stock")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalSmootherUpdate_paper_ceres)->Name("BM_LocalSmootherUpdate/paper_ceres")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LocalSmootherUpdate_keyframe_ceres)
    ->Name("BM_LocalSmootherUpdate/keyframe_ceres")
    ->Unit(benchmark::kMillisecond);

// The global graph fed with the flight's prism samples matched with the true local state (the local
// smoother is not what this measures); each update follows 1/5 s of measurements.
struct GlobalFeeder {
  GlobalFeeder() : graph(std::make_unique<GlobalGraph>(GlobalGraphParams{})) {}
  bool feed() {
    const auto& flight = bench_flight();
    const auto& events = flight.events();
    next_update += kNsPerSecond / 5;
    while (index < events.size() && events[index].arrival_ns < next_update) {
      const SensorEvent& e = events[index++];
      if (e.kind != SensorEvent::Kind::kPrism) continue;
      graph->add(e.prism.t_ns, e.prism.p_BP, flight.X_OI(e.prism.t_ns) * flight.extrinsics().p_IP);
    }
    return index < events.size();
  }
  std::unique_ptr<GlobalGraph> graph;
  std::size_t index = 0;
  TimeNs next_update = 0;
};

void BM_GlobalUpdate(benchmark::State& state) {
  auto feeder = std::make_unique<GlobalFeeder>();
  auto warm_up = [&] {
    for (int i = 0; i < 5 * 25; ++i) {  // 25 s: a full 20 s window, marginalization running
      feeder->feed();
      feeder->graph->update();
    }
  };
  warm_up();
  TailTimer tail;
  for (auto _ : state) {
    state.PauseTiming();
    if (!feeder->feed()) {
      feeder = std::make_unique<GlobalFeeder>();
      warm_up();
      feeder->feed();
    }
    state.ResumeTiming();
    tail.start();
    benchmark::DoNotOptimize(feeder->graph->update());
    tail.stop();
  }
  state.counters["nodes"] = feeder->graph->num_nodes();
  tail.report(state, 1e3);  // ms
}
BENCHMARK(BM_GlobalUpdate)->Unit(benchmark::kMillisecond);

}  // namespace
