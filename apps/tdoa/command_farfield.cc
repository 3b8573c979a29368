// tdoa farfield FILE: far-field factorization (Kuang et al.) with refinement, a readable summary
// and a result file.
#include "commands.h"
#include "number_checks.h"
#include "report.h"

#include <tdoa/errors.h>
#include <tdoa/far_field_calibration.h>
#include <tdoa/instance_io.h>
#include <tdoa/result_io.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace tdoa::cli {
namespace {

struct FarFieldArguments {
  std::string instance, out;
  std::string refine = "lm";
  std::string reduction = "centroid";
  double eps = -1;
  int max_iterations = 200;
  double lambda = 1.0;
  bool fixed_lambda = false;
  double rank_tolerance = 1e-9;
  double near_field = 0;
};

void print_solution(const Instance& instance, const Solution& s, int index) {
  const std::string unit = to_string(instance.time_unit);
  std::cout << "solution " << index << (s.far_field ? " (far field)" : " (near field)") << ": "
            << (s.verified ? "verified" : "NOT verified") << ", max residual " << figure(s.max_residual) << " "
            << unit << "\n";
  if (!s.note.empty()) std::cout << "  note: " << s.note << "\n";
  const int dim = instance.dim;
  const char* axes[] = {"x", "y", "z"};
  std::printf("  %-12s", "receiver");
  for (int d = 0; d < dim; ++d) std::printf(" %14s", axes[d]);
  std::printf("\n");
  for (int i = 0; i < instance.num_receivers(); ++i) {
    std::printf("  %-12s", instance.receivers[static_cast<std::size_t>(i)].c_str());
    for (int d = 0; d < dim; ++d) std::printf(" %14.6g", s.configuration.receivers(d, i));
    std::printf("\n");
  }
  if (!s.far_field) {
    std::cout << "  " << s.configuration.num_sources() << " sources placed (see the result file)\n";
    return;
  }
  std::printf("  %-12s", "signal");
  for (int d = 0; d < dim; ++d) std::printf(" %11s", (std::string("n_") + axes[d]).c_str());
  std::printf(" %14s\n", ("offset " + instance.length_unit).c_str());
  const int shown = std::min(instance.num_signals(), 12);
  for (int j = 0; j < shown; ++j) {
    std::printf("  %-12s", instance.signals[static_cast<std::size_t>(j)].c_str());
    for (int d = 0; d < dim; ++d) std::printf(" %11.6f", s.far_field->directions(d, j));
    std::printf(" %14.6g\n", s.far_field->offsets(j));
  }
  if (shown < instance.num_signals()) {
    std::cout << "  (" << instance.num_signals() - shown << " more signals in the result file)\n";
  }
}

}  // namespace

Run add_farfield_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "farfield", "Far-field factorization (Kuang et al.): receiver positions and signal directions when the "
                  "sources are far away compared to the receivers' spread");
  auto a = std::make_shared<FarFieldArguments>();
  command->add_option("instance", a->instance, "Instance file (every receiver must hear every signal)")->required();
  command->add_option("--refine", a->refine, "lm (Levenberg-Marquardt), alternating, or none")
      ->check(CLI::IsMember({"lm", "alternating", "none"}))->capture_default_str();
  command->add_option("-o,--out", a->out, "Write the result (JSON) here");
  command->add_option("--eps", a->eps, "Tolerance for the verification, in the instance's time unit "
                                       "(default: the instance's)")
      ->check(kNonNegative);
  command->add_option("--reduction", a->reduction,
                      "How the offsets are removed before factoring: centroid (least squares) or first-receiver "
                      "(the paper's)")
      ->check(CLI::IsMember({"centroid", "first-receiver"}))->capture_default_str();
  command->add_option("--max-iterations", a->max_iterations, "Refinement iterations at most")
      ->check(kNonNegative)->capture_default_str();
  command->add_option("--lambda", a->lambda, "Initial Levenberg-Marquardt damping")
      ->check(kPositive)->capture_default_str();
  command->add_flag("--fixed-lambda", a->fixed_lambda, "Keep the damping fixed (the paper's setting)");
  command->add_option("--rank-tolerance", a->rank_tolerance,
                      "Relative singular value below which the data count as rank deficient")
      ->check(CLI::Range(1e-300, 0.999))->capture_default_str();
  command->add_option("--near-field", a->near_field,
                      "Also refine the full near-field model from the far-field solution, sources placed this "
                      "far away (length units; in TOA mode each at the distance its offset implies); reported first")
      ->check(kPositive);

  return [a] {
    InstanceRequirements requirements;
    requirements.every_entry_heard = true;
    requirements.needed_by = "the far-field factorization";
    const Instance instance = read_instance(a->instance, requirements);

    FarFieldCalibrationOptions options;
    options.refinement = *parse_far_field_refinement(a->refine);
    options.factorization.reduction =
        a->reduction == "first-receiver" ? FarFieldReduction::kFirstReceiver : FarFieldReduction::kCentroid;
    options.factorization.rank_tolerance = a->rank_tolerance;
    options.refine.max_iterations = a->max_iterations;
    options.refine.lambda = a->lambda;
    options.refine.adapt_lambda = !a->fixed_lambda;
    if (a->eps >= 0) options.eps = a->eps;
    if (a->near_field > 0) options.near_field_distance = a->near_field;
    const FarFieldCalibration calibration = calibrate_far_field(instance, options);
    const Result& result = calibration.result;

    std::cout << "farfield " << a->instance << " (" << instance.num_receivers() << " receivers, "
              << instance.num_signals() << " signals, " << instance.dim << "-D)\n";
    std::cout << "status " << result.status << ": " << result.message << "\n";
    std::cout << "singular values";
    for (Eigen::Index k = 0; k < calibration.report.singular_values.size() && k <= instance.dim; ++k) {
      std::cout << " " << figure(calibration.report.singular_values(k));
    }
    std::cout << " (rank " << calibration.report.rank << ")\n";
    if (!instance.eps && a->eps < 0) std::cout << "the instance states no eps: verified at eps 0\n";
    for (std::size_t k = 0; k < result.solutions.size(); ++k) {
      print_solution(instance, result.solutions[k], static_cast<int>(k + 1));
    }
    std::cout << "time " << figure(result.stats.seconds * 1e3) << " ms\n";
    if (!a->out.empty()) {
      write_result(result, a->out);
      std::cout << "wrote " << a->out << "\n";
    }
    return static_cast<int>(calibration.report.ok() ? ExitCode::kOk : ExitCode::kNoSolution);
  };
}

}  // namespace tdoa::cli
