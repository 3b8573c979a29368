// tdoa compare RESULT TRUTH: errors of each solution after the best Euclidean alignment.
#include "commands.h"
#include "number_checks.h"
#include "report.h"

#include <tdoa/compare.h>
#include <tdoa/errors.h>
#include <tdoa/result_io.h>

#include <iostream>
#include <limits>

namespace tdoa::cli {

Run add_compare_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "compare", "Align each solution to the truth (rotation, translation, mirror) and report "
                 "receiver and source RMS and max errors");
  struct Arguments {
    std::string result, truth;
    double max_error = -1;
  };
  auto a = std::make_shared<Arguments>();
  command->add_option("result", a->result, "Result file (JSON)")->required();
  command->add_option("truth", a->truth, "Truth file (JSON)")->required();
  command->add_option("--max-error", a->max_error,
                      "Exit 6 unless the best solution's receivers are all within this distance")
      ->check(kNonNegative);
  return [a] {
    const Result result = read_result(a->result);
    const Configuration truth = read_truth(a->truth);
    if (result.dim != truth.dim()) {
      throw InputError({a->result, 0, 0, "/dim"}, "dim differs from the truth's (" + std::to_string(truth.dim()) + ")");
    }
    std::cout << "compare " << a->result << " with " << a->truth << " (status " << result.status << ")\n";
    if (result.solutions.empty()) {
      std::cout << "no solutions to compare\n";
      return static_cast<int>(a->max_error >= 0 ? ExitCode::kCheckFailed : ExitCode::kOk);
    }
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < result.solutions.size(); ++k) {
      const Solution& solution = result.solutions[k];
      const Configuration& estimate = solution.configuration;
      const std::string where = "/solutions/" + std::to_string(k);
      const auto signals = solution.far_field ? solution.far_field->directions.cols() : estimate.num_sources();
      const char* what = solution.far_field ? " directions" : " sources";
      if (estimate.num_receivers() != truth.num_receivers() || signals != truth.num_sources()) {
        throw InputError({a->result, 0, 0, where},
                         "has " + std::to_string(estimate.num_receivers()) + " receivers and " +
                             std::to_string(signals) + what + ", the truth " + std::to_string(truth.num_receivers()) +
                             " and " + std::to_string(truth.num_sources()));
      }
      const ComparisonReport report = compare_solution(solution, truth);
      best = std::min(best, report.receiver_max);
      std::cout << "  solution " << k + 1 << ": receivers rms " << figure(report.receiver_rms) << " max "
                << figure(report.receiver_max) << " " << result.length_unit << "; ";
      if (solution.far_field) {
        constexpr double kDegrees = 180 / 3.14159265358979323846;
        std::cout << "directions rms " << figure(report.direction_rms * kDegrees) << " max "
                  << figure(report.direction_max * kDegrees) << " degrees";
      } else {
        std::cout << "sources rms " << figure(report.source_rms) << " max " << figure(report.source_max)
                  << "; emission times max " << figure(report.emission_max) << " " << result.time_unit;
      }
      std::cout << (report.alignment.mirrored ? " (mirrored)" : "") << "\n";
    }
    if (a->max_error >= 0) {
      const bool pass = best <= a->max_error;
      std::cout << (pass ? "PASS" : "FAIL") << ": best receiver max error " << figure(best)
                << (pass ? " <= " : " > ") << exact(a->max_error) << "\n";
      return static_cast<int>(pass ? ExitCode::kOk : ExitCode::kCheckFailed);
    }
    return static_cast<int>(ExitCode::kOk);
  };
}

}  // namespace tdoa::cli
