// tdoa verify INSTANCE RESULT: does every solution explain every heard entry within eps?
#include "commands.h"
#include "number_checks.h"
#include "report.h"

#include <tdoa/errors.h>
#include <tdoa/instance_io.h>
#include <tdoa/result_io.h>
#include <tdoa/verify.h>

#include <iostream>

namespace tdoa::cli {

Run add_verify_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "verify", "Check that every solution of a result (or a truth file) explains every heard "
                "entry within eps; exit 0 if so, 6 if not");
  struct Arguments {
    std::string instance, result;
    double eps = -1;
  };
  auto a = std::make_shared<Arguments>();
  command->add_option("instance", a->instance, "Instance file")->required();
  command->add_option("result", a->result, "Result or truth file (JSON)")->required();
  command->add_option("--eps", a->eps, "Tolerance in the instance's time unit (default: the instance's eps)")
      ->check(kNonNegative);
  return [a] {
    const Instance instance = read_instance(a->instance);
    const Result result = read_result(a->result);
    check_result_matches(result, instance, a->result);
    double eps = 0;
    if (a->eps >= 0) eps = a->eps;
    else if (instance.eps) eps = *instance.eps;
    else throw UsageError(a->instance + " states no eps; give --eps");

    const std::string unit = to_string(instance.time_unit);
    std::cout << "verify " << a->result << " against " << a->instance << " (eps " << exact(eps) << " "
              << unit << ", status " << result.status << ")\n";
    if (result.solutions.empty()) {
      std::cout << "PASS: the result has no solutions to check\n";
      return static_cast<int>(ExitCode::kOk);
    }
    bool all_pass = true;
    double worst = 0;
    for (std::size_t k = 0; k < result.solutions.size(); ++k) {
      const Solution& solution = result.solutions[k];
      const VerifyReport report = verify_solution(instance, solution, eps);
      all_pass = all_pass && report.pass;
      worst = std::max(worst, report.max_residual);
      std::cout << "  solution " << k + 1 << (solution.far_field ? " (far-field model)" : "") << ": "
                << (report.pass ? "pass" : "FAIL") << ", " << describe_residual(instance, report);
      if (!report.pass) std::cout << ", " << report.violations << " entries above eps";
      if (solution.verified && !report.pass) std::cout << " (the result claims it verified)";
      std::cout << "\n";
    }
    std::cout << (all_pass ? "PASS" : "FAIL") << ": max residual " << figure(worst) << " " << unit
              << (all_pass ? " <= eps " : " > eps ") << exact(eps) << " " << unit << "\n";
    return static_cast<int>(all_pass ? ExitCode::kOk : ExitCode::kCheckFailed);
  };
}

}  // namespace tdoa::cli
