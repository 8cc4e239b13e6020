// `plumbline experiment ablation --seeds N --out FILE.json`: experiment E1 (SPEC 7), the paper's design
// validation, against the mock robot in lock-step. Writes one JSON object (experiment, config, seeds,
// metrics, paper, sim_time_s, wall_time_s) and a progress line per run on stderr.
#include <fstream>
#include <iostream>
#include <memory>

#include "config/scenario_config.hpp"
#include "service/cli/ablation_experiment.hpp"
#include "service/cli/experiment_command.hpp"

namespace plumbline::cli {
namespace {

struct AblationArgs {
  int seeds = 5;
  std::uint64_t first_seed = 1;
  std::string out;
  std::string scenario = "missions/scenarios/paper_lab.json";
  double revolutions = 1.0;
};

int run_ablation_command(const AblationArgs& args) {
  experiments::AblationOptions options;
  try {
    options.scenario = config::load_scenario(args.scenario);
  } catch (const std::exception& e) {
    std::cerr << "plumbline experiment ablation: " << e.what() << "\n";
    return 2;
  }
  options.scenario_file = args.scenario;
  options.seeds = args.seeds;
  options.first_seed = args.first_seed;
  options.revolutions = args.revolutions;
  options.progress = [](const std::string& line) { std::cerr << line << std::endl; };
  const experiments::AblationResult result = experiments::run_ablation(options);
  const nlohmann::json json = experiments::ablation_to_json(result, options);
  std::ofstream out(args.out);
  if (!out) {
    std::cerr << "plumbline experiment ablation: cannot write " << args.out << "\n";
    return 2;
  }
  out << json.dump(2) << "\n";
  std::cerr << "E1 done: sim " << result.sim_time_s << " s, wall " << result.wall_time_s << " s, real-time factor "
            << result.sim_time_s / result.wall_time_s << "; wrote " << args.out << std::endl;
  return out ? 0 : 2;
}

}  // namespace

void add_experiment_command(CLI::App& app) {
  CLI::App* experiment = app.add_subcommand("experiment", "Reproduce the paper's experiments against the mock robot");
  experiment->require_subcommand(1);

  auto args = std::make_shared<AblationArgs>();
  CLI::App* ablation = experiment->add_subcommand(
      "ablation", "E1: design validation (circle r = 250 mm, five end-effector configurations, perfect state)");
  ablation->add_option("--seeds", args->seeds, "Number of seeds per configuration")->check(CLI::PositiveNumber);
  ablation->add_option("--first-seed", args->first_seed, "First seed");
  ablation->add_option("--out", args->out, "Result JSON file")->required();
  ablation->add_option("--scenario", args->scenario, "Scenario file (perfect state)")->check(CLI::ExistingFile);
  ablation->add_option("--revolutions", args->revolutions, "Revolutions of the circle per run")
      ->check(CLI::PositiveNumber);
  ablation->callback([args]() {
    const int code = run_ablation_command(*args);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace plumbline::cli
