// tdoa-bench: the measurements behind docs/bench/. Not a test: numbers, not verdicts.
//   tdoa-bench protocol   Schindelhauer & Wendeberg's protocol (4 receivers, m signals in the unit
//                         disc), exact and jittered, default and paper strategies, one CSV row
//                         per search, a summary with per-instance time ratios.
//   tdoa-bench precision  time and nodes against the target width for one instance (their Fig. 4).
//   tdoa-bench band       nanoseconds per signal of the band test beside the one-point floor.
//   tdoa-bench farfield   the far-field studies of Kuang et al. (far_field_bench.cc).
//   tdoa-bench minimal    the minimal solvers' study of Ask et al. (minimal_bench.cc).
//   tdoa-bench sides      the sender side and TOA, both sides side by side (sides_bench.cc).
#include "far_field_bench.h"
#include "minimal_bench.h"
#include "sides_bench.h"
#include "statistics.h"
#include "search/band_test.h"

#include <tdoa/configuration.h>
#include <tdoa/search.h>
#include <tdoa/simulate.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

namespace {

using tdoa::Box;
using tdoa::bench::median;
using tdoa::SearchOptions;
using tdoa::SearchResult;

bool inside_any(const std::vector<Box>& boxes, const Eigen::VectorXd& x) {
  for (const Box& b : boxes) {
    if (((b.lower.array() - 1e-12) <= x.array()).all() && (x.array() <= (b.upper.array() + 1e-12)).all()) return true;
  }
  return false;
}

// The smallest and the largest distance between two receivers.
std::pair<double, double> receiver_distance_range(const tdoa::Configuration& c) {
  double least = std::numeric_limits<double>::infinity(), most = 0;
  for (int a = 0; a < c.num_receivers(); ++a) {
    for (int b = a + 1; b < c.num_receivers(); ++b) {
      const double d = (c.receivers.col(a) - c.receivers.col(b)).norm();
      least = std::min(least, d), most = std::max(most, d);
    }
  }
  return {least, most};
}

struct ProtocolArgs {
  int runs = 100;
  std::vector<int> signals = {5, 10, 15, 20, 25, 30, 35, 40, 45, 50};
  std::vector<std::string> noises = {"exact", "jitter"};
  std::vector<std::string> strategies = {"default", "paper"};
  double max_seconds = 60;
  int threads = 0;
  bool default_extent = false;  // drop the setup's extent and diameter (2): the search's default, about any receiver
  std::string setup = "unit-disc";  // or "array" (a compact array, aperture 0.5)
  std::string csv = "bench_protocol.csv";
};

int run_protocol(const ProtocolArgs& a) {
  std::ofstream csv(a.csv);
  csv << "noise,m,run,seed,strategy,status,nodes,max_open,seconds,enclosed,min_receiver_distance,clusters,verified\n";
  // (noise, m, strategy) -> times, nodes and per-instance paper/strategy time ratios
  std::map<std::tuple<std::string, int, std::string>, std::vector<double>> times, nodes;
  std::map<std::tuple<std::string, int, std::string>, int> incomplete, missed;
  std::map<std::tuple<std::string, int, std::string>, std::vector<double>> ratios;
  for (const std::string& noise : a.noises) {
    for (const int m : a.signals) {
      for (int run = 0; run < a.runs; ++run) {
        tdoa::SimulationOptions sim;
        sim.setup = *tdoa::parse_setup(a.setup);
        sim.signals = m;
        sim.seed = static_cast<std::uint64_t>(m) * 1000 + static_cast<std::uint64_t>(run);
        if (noise == "jitter") sim.uniform_noise = 5e-4;
        tdoa::Simulation s = tdoa::simulate(sim);
        if (a.default_extent) s.instance.extent.reset(), s.instance.diameter.reset();
        tdoa::Instance without_diameter = s.instance;  // "no-diameter": the extent about receiver 1 alone
        without_diameter.diameter.reset();
        tdoa::Instance without_aperture = s.instance;  // "no-aperture": the array setup's aperture dropped
        without_aperture.aperture.reset();
        // "aperture": what an array size known to within a quarter gives, the receivers' true
        // largest distance times 1.25 rounded up to a tenth (taken from the truth: a bench only).
        tdoa::Instance with_aperture = s.instance;
        with_aperture.aperture = std::ceil(12.5 * receiver_distance_range(s.truth).second) / 10;
        std::map<std::string, double> seconds_of;
        for (const std::string& strategy : a.strategies) {
          const tdoa::Instance& instance = strategy == "no-diameter"   ? without_diameter
                                           : strategy == "no-aperture" ? without_aperture
                                           : strategy == "aperture"    ? with_aperture
                                                                       : s.instance;
          SearchOptions options;
          options.eps = noise == "jitter" ? 1e-3 : 1e-9;
          options.width = 1e-3;
          options.keep_boxes = true;
          options.max_seconds = a.max_seconds;
          options.threads = a.threads;
          options.strategy = strategy == "paper" ? tdoa::SearchStrategy::kPaper : tdoa::SearchStrategy::kDefault;
          options.narrow = strategy != "bisect";  // "bisect": the default strategy without narrowing
          options.smear = strategy != "widest";   // "widest": the default strategy bisecting the widest coordinate
          options.reorder = strategy != "keep-order";  // "keep-order": the gauge on receivers 1, 2, 3
          options.pair_bounds = strategy != "no-pair-bounds";  // "no-pair-bounds": the default without them
          // "persistent" and "backing-off": --narrowing persistent or backing-off ("default": auto)
          if (strategy == "persistent") options.narrowing = tdoa::NarrowingPersistence::kPersistent;
          if (strategy == "backing-off") options.narrowing = tdoa::NarrowingPersistence::kBackingOff;
          const SearchResult r = tdoa::search_receivers(instance, options);
          const Eigen::VectorXd truth = tdoa::search_variables_of(instance, r, s.truth);
          const bool enclosed = inside_any(r.boxes, truth) || inside_any(r.open, truth);
          int verified = 0;
          for (const auto& c : r.clusters) verified += c.representative.verified ? 1 : 0;
          csv << noise << ',' << m << ',' << run << ',' << sim.seed << ',' << strategy << ',' << tdoa::to_string(r.status)
              << ',' << r.nodes << ',' << r.max_open << ',' << r.seconds << ',' << (enclosed ? 1 : 0) << ','
              << receiver_distance_range(s.truth).first << ',' << r.clusters.size() << ',' << verified << '\n';
          const auto key = std::make_tuple(noise, m, strategy);
          times[key].push_back(r.seconds);
          nodes[key].push_back(static_cast<double>(r.nodes));
          incomplete[key] += r.status == tdoa::SearchStatus::kIncomplete ? 1 : 0;
          missed[key] += enclosed ? 0 : 1;
          seconds_of[strategy] = r.seconds;
        }
        for (const auto& [strategy, seconds] : seconds_of) {
          if (strategy != "paper" && seconds_of.count("paper")) {
            ratios[{noise, m, strategy}].push_back(seconds_of["paper"] / seconds);
          }
        }
      }
      std::fprintf(stderr, "done: %s m=%d\n", noise.c_str(), m);
    }
  }
  std::printf("%-7s %4s %-8s %12s %12s %10s %9s %8s %12s\n", "noise", "m", "strategy", "median ms", "median nodes",
              "max ms", "stopped", "missed", "paper/this");
  for (const auto& [key, t] : times) {
    const auto& [noise, m, strategy] = key;
    const double ratio = ratios.count(key) ? median(ratios[key]) : std::nan("");
    std::printf("%-7s %4d %-8s %12.3f %12.0f %10.1f %9d %8d %12.2f\n", noise.c_str(), m, strategy.c_str(),
                1e3 * median(t), median(nodes[key]), 1e3 * *std::max_element(t.begin(), t.end()), incomplete[key],
                missed[key], ratio);
  }
  std::printf("wrote %s\n", a.csv.c_str());
  return 0;
}

int run_precision(int signals, std::uint64_t seed, int threads, const std::string& path) {
  tdoa::SimulationOptions sim;
  sim.signals = signals;
  sim.seed = seed;
  const tdoa::Simulation s = tdoa::simulate(sim);
  std::ofstream csv(path);
  csv << "strategy,depth,width,nodes,seconds,status\n";
  std::printf("%-8s %6s %10s %10s %10s %s\n", "strategy", "depth", "width", "nodes", "seconds", "status");
  // Deeper levels until a strategy first needs more than the limit (the rest would too).
  for (const std::string strategy : {"default", "bisect", "paper"}) {
    for (int depth = 3; depth <= 22; ++depth) {
      const double width = std::ldexp(1.0, -depth) * std::sqrt(2.0);  // the paper's 2^(1/2 - delta)
      SearchOptions options;
      options.eps = 1e-9;
      options.width = width;
      options.threads = threads;
      options.max_seconds = 20;
      options.strategy = strategy == "paper" ? tdoa::SearchStrategy::kPaper : tdoa::SearchStrategy::kDefault;
      options.narrow = strategy == "default";
      const SearchResult r = tdoa::search_receivers(s.instance, options);
      csv << strategy << ',' << depth << ',' << width << ',' << r.nodes << ',' << r.seconds << ','
          << tdoa::to_string(r.status) << '\n';
      std::printf("%-8s %6d %10.3g %10lld %10.4f %s\n", strategy.c_str(), depth, width, static_cast<long long>(r.nodes),
                  r.seconds, tdoa::to_string(r.status));
      if (r.status == tdoa::SearchStatus::kIncomplete) break;
    }
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

// The band test on boxes of a given radius around points near a consistent configuration.
int run_band(int receivers, double radius, int repeats) {
  using namespace tdoa::search;
  std::mt19937 engine(1);
  std::uniform_real_distribution<double> unit(-1, 1);
  BandProblem problem;
  problem.eps = 1e-9;
  problem.extent = 2;
  std::vector<std::vector<ReceiverBox>> configurations;
  std::vector<SignalData> signals;
  for (int k = 0; k < 256; ++k) {
    std::vector<ReceiverBox> boxes;
    for (int i = 0; i < receivers; ++i) {
      ReceiverBox b;
      b.cx = i == 0 ? 0 : unit(engine), b.cy = i == 0 ? 0 : unit(engine);
      const double r = i == 0 ? 0 : radius;
      b.x_lo = b.cx - r, b.x_hi = b.cx + r, b.y_lo = b.cy - r, b.y_hi = b.cy + r;
      b.radius = r * std::sqrt(2.0);
      boxes.push_back(b);
    }
    const double sx = unit(engine), sy = unit(engine);
    SignalData signal;
    for (int i = 0; i < receivers; ++i) {
      signal.heard.push_back(i);
      // Truth from box centres offset by up to the radius: feasible, as the search's kept boxes are.
      const double t = std::hypot(boxes[static_cast<std::size_t>(i)].cx + radius * unit(engine) * 0.5 - sx,
                                  boxes[static_cast<std::size_t>(i)].cy + radius * unit(engine) * 0.5 - sy);
      signal.time.push_back(t);
      signal.range.push_back(t);
    }
    configurations.push_back(boxes);
    signals.push_back(signal);
  }
  BandTester tester(problem);
  // With an inherited direction only, and with the source point found before as well (the search
  // passes each cell's children the points of its signals; in one-thread runs of exact and
  // jittered m = 20 instances that point still explained 70 to 80 % of the signal tests).
  auto time_tests = [&](bool with_points, int* feasible) {
    std::vector<double> witness(256, 0.5), points(2 * 256, std::nan(""));
    *feasible = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int r = 0; r < repeats; ++r) {
      for (std::size_t k = 0; k < signals.size(); ++k) {
        double* point = with_points ? &points[2 * k] : nullptr;
        *feasible += tester.test(signals[k], configurations[k], &witness[k], point) == Verdict::kFeasible ? 1 : 0;
      }
    }
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
           (static_cast<double>(repeats) * 256);
  };
  int feasible = 0, feasible_points = 0;
  const double test_ns = time_tests(false, &feasible);
  const double point_ns = time_tests(true, &feasible_points);
  // The floor: evaluate the n-1 differences |M_k - S| - |M_1 - S| at one point.
  double sink = 0;
  auto start = std::chrono::steady_clock::now();
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t k = 0; k < signals.size(); ++k) {
      const auto& boxes = configurations[k];
      const double sx = 0.1 * static_cast<double>(r % 7), sy = 0.2;
      const double d1 = std::sqrt(sx * sx + sy * sy);
      for (int i = 1; i < receivers; ++i) {
        const double dx = boxes[static_cast<std::size_t>(i)].cx - sx, dy = boxes[static_cast<std::size_t>(i)].cy - sy;
        sink += std::sqrt(dx * dx + dy * dy) - d1 - signals[k].range[static_cast<std::size_t>(i)];
      }
    }
  }
  const double floor_ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
                          (static_cast<double>(repeats) * 256);
  std::printf("band test, %d receivers, box radius %g: %.1f ns per signal (%d%% feasible); one-point floor %.1f ns "
              "(ratio %.1f) [%g]\n",
              receivers, radius, test_ns, static_cast<int>(100.0 * feasible / (repeats * 256.0)), floor_ns,
              test_ns / floor_ns, sink > 1e300 ? sink : 0.0);
  std::printf("band test with the source point found before: %.1f ns per signal (%d%% feasible; ratio %.1f to the "
              "floor)\n",
              point_ns, static_cast<int>(100.0 * feasible_points / (repeats * 256.0)), point_ns / floor_ns);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tdoa-bench: measurements of the certified search (docs/bench/) and the far-field solvers (docs/far_field/)"};
  app.require_subcommand(1);
  ProtocolArgs p;
  CLI::App* protocol = app.add_subcommand("protocol", "Schindelhauer & Wendeberg's protocol, both strategies");
  protocol->add_option("--runs", p.runs, "Instances per m")->capture_default_str();
  protocol->add_option("--m", p.signals, "Numbers of signals")->delimiter(',');
  protocol->add_option("--noise", p.noises, "exact and/or jitter")->delimiter(',');
  protocol->add_option("--strategies", p.strategies, "default, bisect (default without narrowing), widest (default bisecting the widest coordinate), keep-order (default with the gauge on receivers 1, 2, 3), persistent (default narrowing every small cell, --narrowing persistent), backing-off (default narrowing only while it gains, --narrowing backing-off), no-diameter (default on the instances without the setup's diameter: extent 2 about receiver 1, as before 2026-12-21), no-pair-bounds (default without the receivers' pair bounds), no-aperture (default on the instances without the setup's aperture), aperture (default with the aperture 1.25 x the receivers' true largest distance, rounded up to 0.1) and/or paper")
      ->delimiter(',')
      ->check(CLI::IsMember({"default", "bisect", "widest", "keep-order", "persistent", "backing-off", "no-diameter", "no-pair-bounds", "no-aperture", "aperture", "paper"}));
  protocol->add_option("--setup", p.setup, "unit-disc (the paper's) or array (a compact array in the same scene, aperture 0.5)")
      ->check(CLI::IsMember({"unit-disc", "array"}))
      ->capture_default_str();
  protocol->add_option("--max-seconds", p.max_seconds, "Limit per search")->capture_default_str();
  protocol->add_option("--threads", p.threads, "Threads (0: all)");
  protocol->add_flag("--default-extent", p.default_extent,
                     "Drop the setup's extent and diameter 2: the search's default extent, from the receiver it puts at the origin");
  protocol->add_option("--csv", p.csv, "CSV output")->capture_default_str();

  int signals = 20, threads = 0;
  std::uint64_t seed = 1;
  std::string precision_csv = "bench_precision.csv";
  CLI::App* precision = app.add_subcommand("precision", "Time and nodes against the target width");
  precision->add_option("-m", signals, "Signals")->capture_default_str();
  precision->add_option("--seed", seed, "Seed")->capture_default_str();
  precision->add_option("--threads", threads, "Threads (0: all)");
  precision->add_option("--csv", precision_csv, "CSV output")->capture_default_str();

  int receivers = 4, repeats = 2000;
  double radius = 1e-3;
  CLI::App* band = app.add_subcommand("band", "Band test: ns per signal beside the one-point floor");
  band->add_option("-n", receivers, "Receivers")->capture_default_str();
  band->add_option("--radius", radius, "Box radius")->capture_default_str();
  band->add_option("--repeats", repeats, "Repeats of 256 signals")->capture_default_str();

  CLI::App* far_field = nullptr;
  const auto run_far_field = tdoa::bench::add_far_field_command(app, &far_field);
  CLI::App* minimal = nullptr;
  const auto run_minimal = tdoa::bench::add_minimal_command(app, &minimal);
  CLI::App* sides = nullptr;
  const auto run_sides = tdoa::bench::add_sides_command(app, &sides);

  CLI11_PARSE(app, argc, argv);
  if (far_field->parsed()) return run_far_field();
  if (minimal->parsed()) return run_minimal();
  if (sides->parsed()) return run_sides();
  if (protocol->parsed()) return run_protocol(p);
  if (precision->parsed()) return run_precision(signals, seed, threads, precision_csv);
  return run_band(receivers, radius, repeats);
}
