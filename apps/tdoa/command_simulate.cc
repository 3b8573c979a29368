// tdoa simulate: synthetic instances with their ground truth, for the papers' setups.
#include "commands.h"
#include "report.h"

#include <tdoa/errors.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>

#include <iostream>

namespace tdoa::cli {
namespace {

struct SimulateArguments {
  SimulationOptions options;
  std::string setup = "unit-disc";
  double eps = -1;
  std::string out;
  std::string format = "csv";
};

}  // namespace

Run add_simulate_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "simulate", "Write a synthetic instance (PREFIX.csv or .json) and its truth (PREFIX.truth.json)");
  auto a = std::make_shared<SimulateArguments>();
  SimulationOptions& o = a->options;
  command->add_option("--setup", a->setup,
                      "unit-disc (Schindelhauer & Wendeberg), low-dimension (Ask et al.), "
                      "far-field (Kuang et al.), room, or array (a compact array, aperture 0.5, in the unit disc's scene)")
      ->check(CLI::IsMember({"unit-disc", "low-dimension", "far-field", "room", "array"}))
      ->capture_default_str();
  command->add_option("-n,--receivers", o.receivers, "Number of receivers (default: the setup's)");
  command->add_option("-m,--signals", o.signals, "Number of signals (default: the setup's)");
  command->add_option("--seed", o.seed, "Random seed")->capture_default_str();
  command->add_option("--dim", o.dim, "2 or 3 (default: the setup's)");
  command->add_option("--receiver-dim", o.receiver_dim, "low-dimension: dimension the receivers span");
  command->add_option("--sender-dim", o.sender_dim, "low-dimension: dimension the senders span");
  command->add_option("--distance", o.distance, "far-field: radius of the sources' sphere")->capture_default_str();
  command->add_flag("--toa", o.toa, "Known emission times: write times of flight (mode toa)");
  command->add_option("--uniform-noise", o.uniform_noise, "Timing noise uniform in [-H, H] (s)");
  command->add_option("--gaussian-noise", o.gaussian_noise, "Gaussian timing noise, sigma (s)");
  command->add_option("--outliers", o.outlier_fraction, "Fraction of entries that are outliers");
  command->add_option("--outlier-size", o.outlier_size, "Outlier magnitude, uniform in [S/2, S] (s)");
  command->add_option("--missing", o.missing_fraction, "Fraction of entries not heard (>= 3 kept per signal)");
  command->add_option("--eps", a->eps, "Tolerance written to the instance (default: covers the noise)");
  command->add_option("--format", a->format, "Instance format")->check(CLI::IsMember({"csv", "json"}))->capture_default_str();
  command->add_option("-o,--out", a->out, "Output prefix: writes PREFIX.csv|json and PREFIX.truth.json")->required();

  return [a] {
    SimulationOptions options = a->options;
    options.setup = *parse_setup(a->setup);
    if (a->eps >= 0) options.eps = a->eps;
    if (const std::string error = options.validate(); !error.empty()) throw UsageError(error);

    const Simulation simulation = simulate(options);
    const std::string instance_path = a->out + "." + a->format;
    const std::string truth_path = a->out + ".truth.json";
    write_simulation(simulation, instance_path, truth_path);

    const Instance& instance = simulation.instance;
    const VerifyReport check = verify_configuration(instance, simulation.truth, *instance.eps);
    std::cout << "wrote " << instance_path << " and " << truth_path << "\n"
              << describe_instance(instance) << "  truth     " << describe_residual(instance, check)
              << (check.pass ? ", within eps" : ", NOT within eps (outliers)") << "\n";
    return static_cast<int>(ExitCode::kOk);
  };
}

}  // namespace tdoa::cli
