#include "sides_bench.h"

#include "statistics.h"

#include <tdoa/search.h>
#include <tdoa/simulate.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace tdoa::bench {
namespace {

struct SidesArgs {
  int runs = 3;
  double tdoa_width = 0.1;   // m = 3 TDOA: the sender side is slow at finer widths
  double toa_width = 1e-3;
  double max_seconds = 20;
  int threads = 0;
  std::string csv = "docs/senders/sides.csv";
};

bool inside(const SearchResult& result, const Eigen::VectorXd& x) {
  auto any = [&](const std::vector<Box>& boxes) {
    for (const Box& b : boxes) {
      if (((b.lower.array() - 1e-12) <= x.array()).all() && (x.array() <= (b.upper.array() + 1e-12)).all()) return true;
    }
    return false;
  };
  return any(result.boxes) || any(result.open);
}

struct Row {
  std::string part, mode, side;
  int n, m;
  std::uint64_t seed;
  SearchResult result;
  bool enclosed;
};

int run_sides(const SidesArgs& a) {
  std::vector<Row> rows;
  auto run = [&](const std::string& part, int n, int m, bool toa, SearchSide side, double width, std::uint64_t seed) {
    SimulationOptions simulation;
    simulation.receivers = n;
    simulation.signals = m;
    simulation.seed = seed;
    simulation.toa = toa;
    const Simulation s = simulate(simulation);
    SearchOptions options;
    options.eps = 1e-9;
    options.width = width;
    options.threads = a.threads;
    options.max_seconds = a.max_seconds;
    options.keep_boxes = true;
    options.side = side;
    SearchResult result = certified_search(s.instance, options);
    const bool enclosed = inside(result, search_variables_of(s.instance, result, s.truth));
    std::fprintf(stderr, "%-6s %-4s %-9s n=%-2d m=%-2d seed=%-3llu %-10s %9lld nodes %8.3f s%s\n", part.c_str(),
                 toa ? "toa" : "tdoa", to_string(side), n, m, static_cast<unsigned long long>(seed),
                 to_string(result.status), static_cast<long long>(result.nodes), result.seconds,
                 enclosed ? "" : "  TRUTH NOT ENCLOSED");
    result.boxes.clear();
    result.open.clear();
    rows.push_back({part, toa ? "toa" : "tdoa", to_string(side), n, m, seed, std::move(result), enclosed});
  };
  for (int run_index = 0; run_index < a.runs; ++run_index) {
    const std::uint64_t seed = 1 + static_cast<std::uint64_t>(run_index);
    for (int n = 6; n <= 10; ++n) run("m3", n, 3, false, SearchSide::kSenders, a.tdoa_width, seed);
    for (int n = 4; n <= 10; n += 2) {
      for (int m = 3; m <= 6; ++m) run("toa", n, m, true, SearchSide::kSenders, a.toa_width, seed);
    }
    for (int n = 4; n <= 5; ++n) {
      for (int m = 5; m <= 8; ++m) {
        run("both", n, m, true, SearchSide::kReceivers, a.toa_width, seed);
        run("both", n, m, true, SearchSide::kSenders, a.toa_width, seed);
      }
    }
  }

  std::ofstream csv(a.csv);
  csv << "part,mode,side,n,m,seed,status,clusters,verified,nodes,seconds,enclosed\n";
  for (const Row& r : rows) {
    int verified = 0;
    for (const SearchCluster& c : r.result.clusters) verified += c.representative.verified ? 1 : 0;
    csv << r.part << "," << r.mode << "," << r.side << "," << r.n << "," << r.m << "," << r.seed << ","
        << to_string(r.result.status) << "," << r.result.clusters.size() << "," << verified << "," << r.result.nodes
        << "," << r.result.seconds << "," << (r.enclosed ? 1 : 0) << "\n";
  }
  // Medians per (part, side, n, m), and the ratio of the sides where both ran.
  std::map<std::tuple<std::string, std::string, int, int>, std::vector<const Row*>> groups;
  for (const Row& r : rows) groups[{r.part, r.side, r.n, r.m}].push_back(&r);
  std::printf("%-5s %-4s %-9s %3s %3s %14s %12s %9s %9s\n", "part", "mode", "side", "n", "m", "median nodes",
              "median s", "finished", "enclosed");
  for (const auto& [key, group] : groups) {
    std::vector<double> nodes, seconds;
    int finished = 0, enclosed = 0;
    for (const Row* r : group) {
      nodes.push_back(static_cast<double>(r->result.nodes));
      seconds.push_back(r->result.seconds);
      finished += r->result.status != SearchStatus::kIncomplete ? 1 : 0;
      enclosed += r->enclosed ? 1 : 0;
    }
    std::printf("%-5s %-4s %-9s %3d %3d %14.0f %12.4f %6d/%-2zu %6d/%-2zu\n", std::get<0>(key).c_str(),
                group[0]->mode.c_str(), std::get<1>(key).c_str(), std::get<2>(key), std::get<3>(key), median(nodes),
                median(seconds), finished, group.size(), enclosed, group.size());
  }
  std::printf("wrote %s\n", a.csv.c_str());
  return 0;
}

}  // namespace

std::function<int()> add_sides_command(CLI::App& app, CLI::App** command) {
  auto a = std::make_shared<SidesArgs>();
  *command = app.add_subcommand("sides", "Sender side against n (m = 3 TDOA, TOA) and both sides on TOA n = 4, 5");
  (*command)->add_option("--runs", a->runs, "Instances per size")->capture_default_str();
  (*command)->add_option("--tdoa-width", a->tdoa_width, "Target width for m = 3 TDOA")->capture_default_str();
  (*command)->add_option("--toa-width", a->toa_width, "Target width for TOA")->capture_default_str();
  (*command)->add_option("--max-seconds", a->max_seconds, "Limit per search")->capture_default_str();
  (*command)->add_option("--threads", a->threads, "Threads (0: all)");
  (*command)->add_option("--csv", a->csv, "CSV output")->capture_default_str();
  return [a] { return run_sides(*a); };
}

}  // namespace tdoa::bench
