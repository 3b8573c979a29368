// tdoa minimal FILE: the minimal solver for the instance's dimensions and sizes (Ask, Kuang &
// Astrom), every real solution written in the result schema.
#include "commands.h"
#include "number_checks.h"
#include "report.h"

#include <tdoa/errors.h>
#include <tdoa/instance_io.h>
#include <tdoa/minimal_cases.h>
#include <tdoa/result_io.h>

#include <cstdio>
#include <iostream>

namespace tdoa::cli {
namespace {

std::string case_table() {
  std::string out;
  for (const MinimalCase& c : minimal_cases()) {
    out += "  " + c.name + " (receivers span " + std::to_string(c.receiver_dim) + "-D, senders " +
           std::to_string(c.sender_dim) + "-D, " + std::to_string(c.receivers) + " x " + std::to_string(c.senders) +
           (c.solver ? "" : "; not implemented") + ")\n";
  }
  return out;
}

}  // namespace

Run add_minimal_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "minimal", "Minimal solvers for receivers and senders spanning different dimensions (Ask, Kuang & Astrom): "
                 "every real solution");
  struct Arguments {
    std::string instance, name, out;
    double eps = -1;
    bool list = false;
  };
  auto a = std::make_shared<Arguments>();
  command->add_option("instance", a->instance, "Instance file with '# receiver_dim:' and '# sender_dim:'");
  command->add_option("--case", a->name, "Solver name (default: chosen from the dimensions and sizes)");
  command->add_option("-o,--out", a->out, "Write the result (JSON) here");
  command->add_option("--eps", a->eps, "Tolerance for the verification (default: the instance's)")
      ->check(kNonNegative);
  command->add_flag("--list", a->list, "List the cases and exit");
  return [a] {
    if (a->list) {
      std::cout << case_table();
      return static_cast<int>(ExitCode::kOk);
    }
    if (a->instance.empty()) throw UsageError("give an instance file (or --list)");
    InstanceRequirements requirements;
    requirements.every_entry_heard = true;
    requirements.needed_by = "the minimal solvers";
    const Instance instance = read_instance(a->instance, requirements);

    const MinimalCase* chosen = nullptr;
    if (!a->name.empty()) {
      chosen = find_minimal_case(a->name);
      if (!chosen) throw UsageError("unknown case '" + a->name + "'; the cases are:\n" + case_table());
    } else {
      if (!instance.receiver_dim || !instance.sender_dim) {
        throw InputError({a->instance, 0, 0, ""}, "states no receiver_dim and sender_dim; add '# receiver_dim: N' and "
                                                  "'# sender_dim: N' or give --case");
      }
      chosen = find_minimal_case(*instance.receiver_dim, *instance.sender_dim, instance.num_receivers(),
                                 instance.num_signals());
      if (!chosen) {
        throw UsageError("no minimal case has receivers spanning " + std::to_string(*instance.receiver_dim) +
                         "-D, senders " + std::to_string(*instance.sender_dim) + "-D, " +
                         std::to_string(instance.num_receivers()) + " receivers and " +
                         std::to_string(instance.num_signals()) + " senders; the cases are:\n" + case_table());
      }
    }
    std::cout << "minimal " << a->instance << ": " << chosen->name << " (" << chosen->note << ")\n";
    if (!chosen->solver) {
      std::cout << "status NOT_IMPLEMENTED: " << chosen->note << "\n";
      return static_cast<int>(ExitCode::kNoSolution);
    }
    double eps = 0;
    if (a->eps >= 0) eps = a->eps;
    else if (instance.eps) eps = *instance.eps;
    Result result;
    try {
      result = solve_minimal(instance, *chosen, eps);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    std::cout << "status " << result.status << ": " << result.message << "\n";
    const std::string unit = to_string(instance.time_unit);
    for (std::size_t k = 0; k < result.solutions.size(); ++k) {
      const Solution& s = result.solutions[k];
      std::cout << "solution " << k + 1 << ": " << (s.verified ? "verified" : "NOT verified") << ", max residual "
                << figure(s.max_residual) << " " << unit << "\n";
      if (!s.note.empty()) std::cout << "  note: " << s.note << "\n";
      for (int i = 0; i < instance.num_receivers(); ++i) {
        std::printf("  %-12s", instance.receivers[static_cast<std::size_t>(i)].c_str());
        for (int d = 0; d < instance.dim; ++d) std::printf(" %14.6g", s.configuration.receivers(d, i));
        std::printf("\n");
      }
      for (int j = 0; j < instance.num_signals(); ++j) {
        std::printf("  %-12s", instance.signals[static_cast<std::size_t>(j)].c_str());
        for (int d = 0; d < instance.dim; ++d) std::printf(" %14.6g", s.configuration.sources(d, j));
        std::printf("   emitted %.9g %s\n", s.configuration.emission_times(j), unit.c_str());
      }
    }
    if (!a->out.empty()) {
      write_result(result, a->out);
      std::cout << "wrote " << a->out << "\n";
    }
    return static_cast<int>(result.solutions.empty() ? ExitCode::kNoSolution : ExitCode::kOk);
  };
}

}  // namespace tdoa::cli
