// tdoa solve FILE: the certified search (receiver or sender side), with a readable summary and a
// result file.
#include "commands.h"
#include "number_checks.h"
#include "report.h"

#include <tdoa/best_fit.h>
#include <tdoa/errors.h>
#include <tdoa/instance_io.h>
#include <tdoa/result_io.h>
#include <tdoa/search.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <limits>

namespace tdoa::cli {
namespace {

std::atomic<bool> interrupted{false};
constexpr double kAutoEpsSeconds = 60;  // --eps auto without --max-seconds
extern "C" void on_interrupt(int) { interrupted.store(true); }

struct SolveArguments {
  std::string instance;
  std::string eps;
  double extent = 0, diameter = 0, aperture = 0, width = 0;
  int threads = 0;
  std::string strategy = "default";
  bool no_narrow = false;
  bool narrow_persistently = false;
  std::string narrowing = "auto";
  bool no_smear = false;
  bool no_resolve = false;
  bool keep_order = false;
  std::string side = "auto";
  bool toa = false;
  std::string out;
  bool boxes = false, quiet = false;
  double max_seconds = std::numeric_limits<double>::infinity();
  std::int64_t max_nodes = 0;
  double max_memory_mb = 4096;
};

std::string coordinate_range(double lo, double hi) { return "[" + figure(lo) + ", " + figure(hi) + "]"; }

// The ranges of point i's searched coordinates in a cluster's hull (gauge order x2, x3, y3, ...).
void point_ranges(const Box& hull, int i, std::string* xr, std::string* yr) {
  *xr = *yr = "fixed";
  if (i < 1) return;
  const int x = i == 1 ? 0 : 2 * i - 3;
  *xr = coordinate_range(hull.lower(x), hull.upper(x));
  if (i >= 2) *yr = coordinate_range(hull.lower(x + 1), hull.upper(x + 1));
}

// The receivers of a solution, with their ranges in `hull` where the receivers were searched.
void print_receivers(const Instance& instance, const Solution& s, const Box* hull) {
  // The range columns only where there is a hull (no trailing blanks otherwise).
  std::printf("  %-12s %14s %14s", "receiver", "x", "y");
  if (hull) std::printf("   %-26s %s", "x range", "y range");
  std::printf("\n");
  for (int i = 0; i < instance.num_receivers(); ++i) {
    std::printf("  %-12s %14.6g %14.6g", instance.receivers[static_cast<std::size_t>(i)].c_str(),
                s.configuration.receivers(0, i), s.configuration.receivers(1, i));
    if (hull) {
      std::string xr, yr;
      point_ranges(*hull, i, &xr, &yr);
      std::printf("   %-26s %s", xr.c_str(), yr.c_str());
    }
    std::printf("\n");
  }
}

// The searched coordinates of a box, wrapped (senders' gauge; a = the anchor receiver, w = emission times).
void print_searched(const SearchResult& result, const std::string& label, const Box& box) {
  std::string line = "  " + label + ":";
  const std::string indent(line.size(), ' ');
  for (std::size_t v = 0; v < result.variables.size(); ++v) {
    const std::string item = " " + result.variables[v] + " " +
                             coordinate_range(box.lower(static_cast<Eigen::Index>(v)), box.upper(static_cast<Eigen::Index>(v)));
    if (line.size() + item.size() > 100) std::cout << line << "\n", line = indent;
    line += item;
  }
  std::cout << line << "\n";
}

void print_summary(const Instance& instance, const SearchResult& result) {
  std::cout << result.brief_report();
  // Receiver ranges fit the table only when the boxes are in the table's gauge (receiver 1 at the
  // origin); otherwise the searched coordinates are listed under their own names.
  const bool own_gauge = result.side == SearchSide::kReceivers && !result.reordered();
  for (std::size_t k = 0; k < result.clusters.size(); ++k) {
    const SearchCluster& cluster = result.clusters[k];
    const Solution& s = cluster.representative;
    std::cout << "cluster " << k + 1 << ": " << cluster.boxes << " box(es), representative "
              << (s.verified ? "verified" : "NOT verified") << ", max residual " << figure(s.max_residual) << " "
              << to_string(instance.time_unit) << ", " << s.configuration.num_sources() << " sources\n";
    if (!s.note.empty()) std::cout << "  note: " << s.note << "\n";
    if (k >= 3 && result.clusters.size() > 5) {
      std::cout << "  (" << result.clusters.size() - k - 1 << " more clusters in the result file)\n";
      break;
    }
    // Ranges are those of the searched side, in its own gauge; the representative is in the
    // receivers' gauge either way.
    print_receivers(instance, s, own_gauge ? &cluster.hull : nullptr);
    if (!own_gauge) print_searched(result, "searched", cluster.hull);
  }
  if (const std::optional<Solution>& best = result.best_so_far) {
    std::cout << "best so far (not a cluster; from an open cell of the stopped search): "
              << (best->verified ? "verified" : "NOT verified") << ", max residual " << figure(best->max_residual) << " "
              << to_string(instance.time_unit) << ", " << best->configuration.num_sources() << " sources\n";
    print_receivers(instance, *best, nullptr);
    if (best->box) print_searched(result, "open cell", *best->box);
  }
}

}  // namespace

Run add_solve_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "solve", "Certified search for every configuration that explains the data (plane; TDOA or TOA)");
  auto a = std::make_shared<SolveArguments>();
  command->add_option("instance", a->instance, "Instance file")->required();
  command->add_option("--eps", a->eps,
                      "Timing tolerance in the instance's time unit (default: the instance's), or 'auto': "
                      "the smallest eps that explains the data, bracketed by certified searches");
  command->add_option("--extent", a->extent, "Radius around receiver 1 holding everything (default: the instance's, else the "
                      "diameter, else 4 x the largest time difference, from the receiver the search puts at the origin)");
  command->add_option("--diameter", a->diameter,
                      "Largest distance between any two receivers or sources, e.g. the room's diagonal (default: the "
                      "instance's); the search then measures it from the receiver it puts at the origin")
      ->check(kPositive);
  command->add_option("--aperture", a->aperture,
                      "Largest distance between any two receivers, e.g. a microphone array's size; says nothing about the "
                      "sources (default: the instance's). A compact array searches far faster with it")
      ->check(kPositive);
  command->add_option("--width", a->width, "Target box radius (default: c*eps, at least 1e-4 x extent)");
  command->add_option("--threads", a->threads, "Threads (default: all cores)")->check(kNonNegative);
  command->add_option("--strategy", a->strategy, "default, or paper (Schindelhauer & Wendeberg's Algorithm 1)")
      ->check(CLI::IsMember({"default", "paper"}))->capture_default_str();
  command->add_option("--side", a->side,
                      "receivers (search receiver coordinates), senders (sender coordinates and emission "
                      "times), or auto (fewer search dimensions; printed with the reason)")
      ->check(CLI::IsMember({"auto", "receivers", "senders"}))->capture_default_str();
  command->add_flag("--no-narrow", a->no_narrow,
                   "Default strategy: bisection only, without narrowing cells by interval Newton steps");
  CLI::Option* narrowing =
      command->add_option("--narrowing", a->narrowing,
                          "Default strategy: auto (persistent on nearly exact data that barely determine the "
                          "receivers, said in the output), persistent (narrow every small cell, as --eps auto "
                          "does below the best fit) or backing-off (only while it gains)")
          ->check(CLI::IsMember({"auto", "persistent", "backing-off"}))
          ->capture_default_str();
  command->add_flag("--narrow-persistently", a->narrow_persistently, "Same as --narrowing persistent")
      ->excludes(narrowing);
  command->add_flag("--no-smear", a->no_smear,
                   "Default strategy: always bisect the widest coordinate, not where the signals' conditions "
                   "vary most");
  command->add_flag("--no-resolve", a->no_resolve,
                   "Default strategy: report clusters whose representative fails as the search at --width "
                   "leaves them, without searching their boxes again at finer widths");
  command->add_flag("--keep-order", a->keep_order,
                   "Default strategy, extent from the diameter or the default: fix the gauge of the searched boxes on receivers 1, 2, 3 "
                   "as given, not on the order chosen for speed (a receiver of the closest pair at the origin)");
  command->add_flag("--toa", a->toa, "Known emission times: the times are times of flight (as '# mode: toa')");
  command->add_option("-o,--out", a->out, "Write the result (JSON) here");
  command->add_flag("--boxes", a->boxes, "Include every solution box in the result file");
  command->add_option("--max-seconds", a->max_seconds,
                      "Stop after this many seconds (INCOMPLETE); with --eps auto, for the whole bracketing (default 60)");
  command->add_option("--max-nodes", a->max_nodes, "Stop after this many nodes (INCOMPLETE)");
  command->add_option("--max-memory", a->max_memory_mb, "Stop when kept boxes need more MB (INCOMPLETE)")->capture_default_str();
  command->add_flag("-q,--quiet", a->quiet, "No progress line");

  return [a] {
    Instance instance = read_instance(a->instance);
    if (a->toa) instance.mode = Mode::kToa;
    SearchOptions options;
    options.side = a->side == "senders" ? SearchSide::kSenders
                   : a->side == "receivers" ? SearchSide::kReceivers : SearchSide::kAuto;
    const bool auto_eps = a->eps == "auto";
    if (!a->eps.empty() && !auto_eps) {
      char* end = nullptr;
      const double eps = std::strtod(a->eps.c_str(), &end);
      if (end == a->eps.c_str() || *end != '\0' || !(eps >= 0)) throw UsageError("--eps takes a number >= 0");
      options.eps = eps;
    }
    if (a->extent > 0) options.extent = a->extent;
    if (a->diameter > 0) options.diameter = a->diameter;
    if (a->aperture > 0) options.aperture = a->aperture;
    if (a->width > 0) options.width = a->width;
    options.threads = a->threads;
    options.strategy = a->strategy == "paper" ? SearchStrategy::kPaper : SearchStrategy::kDefault;
    options.narrow = !a->no_narrow;
    options.narrowing = a->narrow_persistently || a->narrowing == "persistent" ? NarrowingPersistence::kPersistent
                        : a->narrowing == "backing-off"                        ? NarrowingPersistence::kBackingOff
                                                                               : NarrowingPersistence::kAuto;
    options.smear = !a->no_smear;
    options.resolve = !a->no_resolve;
    options.reorder = !a->keep_order;
    options.max_seconds = a->max_seconds;
    // The last probes below the optimal eps grow costly without end, so eps auto has a default
    // budget for the whole bracketing (said in the output).
    const bool default_budget = auto_eps && !std::isfinite(a->max_seconds);
    if (default_budget) options.max_seconds = kAutoEpsSeconds;
    options.max_nodes = a->max_nodes;
    options.max_memory = static_cast<std::int64_t>(a->max_memory_mb * 1024 * 1024);
    options.keep_boxes = a->boxes;
    options.cancel = &interrupted;
    if (!a->quiet && ::isatty(STDERR_FILENO)) {
      options.progress = [](const SearchProgress& p) {
        std::fprintf(stderr, "\r  %.1f s: %lld nodes (%.0f/s), %lld open, %lld solution boxes, width %.3g   ",
                     p.seconds, static_cast<long long>(p.nodes), static_cast<double>(p.nodes) / p.seconds,
                     static_cast<long long>(p.open_cells), static_cast<long long>(p.solution_boxes),
                     p.smallest_width);
        std::fflush(stderr);
      };
    }
    if (auto_eps && !options.eps && !instance.eps) options.eps = 0;  // fit_eps chooses its own start
    if (const std::string error = options.validate(instance); !error.empty()) throw UsageError(error);

    std::signal(SIGINT, on_interrupt);
    SearchResult result;
    BestFitResult fit;
    if (auto_eps) {
      BestFitOptions fit_options;
      fit_options.search = options;
      fit = fit_eps(instance, fit_options);
      result = fit.at_hi;
    } else {
      result = certified_search(instance, options);
    }
    std::signal(SIGINT, SIG_DFL);
    if (options.progress) std::fprintf(stderr, "\n");
    if (interrupted.load()) std::cout << "interrupted (Ctrl-C)\n";

    std::cout << "solve " << a->instance << " (" << instance.num_receivers() << " receivers, "
              << instance.num_signals() << " signals, " << to_string(instance.mode) << ")\n";
    if (auto_eps) {
      const std::string unit = to_string(instance.time_unit);
      std::cout << "eps auto: " << (fit.bracketed ? "" : "NOT bracketed: ") << fit.message << " after "
                << fit.searches << " searches"
                << (default_budget ? " (within the default " + figure(kAutoEpsSeconds) + " s; set --max-seconds)" : "")
                << "\n"
                << "  proven infeasible at eps " << exact(fit.eps_lo) << " " << unit << "\n"
                << "  verified feasible at eps " << exact(fit.eps_hi) << " " << unit << "\n";
      if (fit.eps_hi == 0) {
        std::cout << "no verified solution\n";
        return static_cast<int>(ExitCode::kIncomplete);
      }
      // The solution is a representative that explains the data at eps_hi; its search ran at an
      // eps of its own, which sets what its clusters and boxes enclose.
      std::cout << "  the solution below: the representative that set that bound, found by the search at eps "
                << exact(result.eps) << " " << unit << " (its clusters enclose every configuration within that eps)\n";
    }
    print_summary(instance, result);
    // A stopped search may not know what the user does: bounds on the scene cut it down most.
    // (The paper's strategy uses neither.)
    const bool hint_aperture = a->strategy == "default" && !result.aperture;
    const bool hint_diameter = a->strategy == "default" && !result.diameter;
    if (result.status == SearchStatus::kIncomplete && !interrupted.load() && (hint_aperture || hint_diameter)) {
      std::cout << "hint: a bound you know can shorten the search a lot:"
                << (hint_aperture ? " --aperture A if every two receivers lie within A (an array's size);" : "")
                << (hint_diameter ? " --diameter D if every two points of the scene do (a room's diagonal);" : "")
                << " see docs/SEARCH.md, \"Aperture\"\n";
    }
    if (!a->out.empty()) {
      Result written = result.to_result(instance);
      if (auto_eps) written.eps_auto = EpsBracket{fit.eps_lo, fit.eps_hi, fit.closed, fit.searches};
      write_result(written, a->out);
      std::cout << "wrote " << a->out << "\n";
    }
    // A bracket wider than asked for is what a limit left: proven, but not the optimum.
    if (auto_eps && !fit.closed) return static_cast<int>(ExitCode::kIncomplete);
    switch (result.status) {
      case SearchStatus::kInfeasible: return static_cast<int>(ExitCode::kNoSolution);
      case SearchStatus::kIncomplete: return static_cast<int>(ExitCode::kIncomplete);
      default: return static_cast<int>(ExitCode::kOk);
    }
  };
}

}  // namespace tdoa::cli
