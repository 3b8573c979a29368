// The numerical study of Ask, Kuang & Astrom, section 6.1, on our minimal solvers: sensors in
// [0, 1]^3 meeting each case's dimensions, offsets in [-1, 1].
//   stability  error distribution without noise (1000 instances per solver)
//   noise      mean and median error over 200 instances against Gaussian noise on f (their Fig. 2)
//   time       microseconds per call
#include "minimal_bench.h"
#include "statistics.h"

#include "simulate/random.h"

#include <tdoa/compare.h>
#include <tdoa/minimal_cases.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

namespace tdoa::bench {
namespace {

struct Arguments {
  std::string study = "all";
  std::string out = "docs/minimal";
  int trials = 1000;
  std::uint64_t seed = 1;
};

struct Instance3 {
  Eigen::MatrixXd receivers, senders, f;
  Eigen::VectorXd offsets;
};

Instance3 make_instance(sim::Random& random, const MinimalCase& c, double sigma) {
  Instance3 t;
  t.receivers = Eigen::MatrixXd::Zero(3, c.receivers);
  t.senders = Eigen::MatrixXd::Zero(3, c.senders);
  t.offsets.resize(c.senders);
  for (int i = 0; i < c.receivers; ++i) t.receivers.col(i).head(c.receiver_dim) = random.in_box(Eigen::VectorXd::Ones(c.receiver_dim));
  for (int j = 0; j < c.senders; ++j) {
    t.senders.col(j).head(c.sender_dim) = random.in_box(Eigen::VectorXd::Ones(c.sender_dim));
    t.offsets(j) = random.uniform(-1, 1);
  }
  t.f.resize(c.receivers, c.senders);
  for (int i = 0; i < c.receivers; ++i) {
    for (int j = 0; j < c.senders; ++j) {
      t.f(i, j) = (t.receivers.col(i) - t.senders.col(j)).norm() + t.offsets(j) + sigma * random.normal();
    }
  }
  return t;
}

// RMS distance of all sensors after the best Euclidean alignment; the best returned solution.
double best_error(const std::vector<MinimalSolution>& solutions, const Instance3& t) {
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Index k = t.receivers.cols(), n = t.senders.cols();
  Eigen::MatrixXd truth(3, k + n);
  truth.leftCols(k) = t.receivers;
  truth.rightCols(n) = t.senders;
  for (const MinimalSolution& s : solutions) {
    Eigen::MatrixXd estimate(3, k + n);
    estimate.leftCols(k) = s.receivers;
    estimate.rightCols(n) = s.senders;
    const RigidTransform map = best_rigid_transform(estimate, truth);
    const Eigen::MatrixXd diff = (map.rotation * estimate).colwise() + map.translation - truth;
    best = std::min(best, std::sqrt(diff.squaredNorm() / static_cast<double>(k + n)));
  }
  return best;
}

void stability(const Arguments& a) {
  std::ofstream csv = open_csv(a.out, "stability.csv");
  csv << "case,trial,error,solutions\n";
  std::printf("%-44s %8s %10s %10s %10s %10s %8s\n", "case", "failed", "median", "90 %", "99 %", "max", "real");
  for (const MinimalCase& c : minimal_cases()) {
    if (!c.solver) continue;
    sim::Random random(a.seed);
    std::vector<double> errors;
    int failed = 0, real = 0;
    for (int t = 0; t < a.trials; ++t) {
      const Instance3 instance = make_instance(random, c, 0);
      std::vector<MinimalSolution> solutions;
      c.solver(instance.f, &solutions, nullptr);
      real += static_cast<int>(solutions.size());
      const double e = best_error(solutions, instance);
      csv << c.name << "," << t << "," << e << "," << solutions.size() << "\n";
      if (!(e < 1e-3)) ++failed;
      else errors.push_back(e);
    }
    std::printf("%-44s %7.1f%% %10.2e %10.2e %10.2e %10.2e %8.2f\n", c.name.c_str(), 100.0 * failed / a.trials,
                quantile(errors, 0.5), quantile(errors, 0.9), quantile(errors, 0.99), quantile(errors, 1.0),
                static_cast<double>(real) / a.trials);
  }
}

void noise(const Arguments& a) {
  std::ofstream csv = open_csv(a.out, "noise.csv");
  csv << "case,sigma,trials,failed,mean_error,median_error\n";
  const int trials = std::min(a.trials, 200);
  for (const MinimalCase& c : minimal_cases()) {
    if (!c.solver) continue;
    std::printf("%s\n", c.name.c_str());
    for (const double sigma : {1e-6, 1e-5, 1e-4, 1e-3, 1e-2}) {
      sim::Random random(a.seed);
      std::vector<double> errors;
      int failed = 0;
      for (int t = 0; t < trials; ++t) {
        const Instance3 instance = make_instance(random, c, sigma);
        std::vector<MinimalSolution> solutions;
        c.solver(instance.f, &solutions, nullptr);
        const double e = best_error(solutions, instance);
        if (std::isfinite(e)) errors.push_back(e);
        else ++failed;
      }
      double mean = 0;
      for (const double e : errors) mean += e;
      mean /= std::max<std::size_t>(errors.size(), 1);
      csv << c.name << "," << sigma << "," << trials << "," << failed << "," << mean << "," << quantile(errors, 0.5) << "\n";
      std::printf("  sigma %-7.0e failed %5.1f%%  mean %10.3e  median %10.3e\n", sigma, 100.0 * failed / trials, mean,
                  quantile(errors, 0.5));
    }
  }
}

void timing(const Arguments& a) {
  std::ofstream csv = open_csv(a.out, "time.csv");
  csv << "case,microseconds\n";
  for (const MinimalCase& c : minimal_cases()) {
    if (!c.solver) continue;
    sim::Random random(a.seed);
    std::vector<Instance3> instances;
    for (int t = 0; t < 100; ++t) instances.push_back(make_instance(random, c, 0));
    std::vector<double> batches;
    std::vector<MinimalSolution> solutions;
    std::size_t sink = 0;
    for (int b = 0; b < 5; ++b) {
      const auto start = std::chrono::steady_clock::now();
      for (const Instance3& instance : instances) sink += static_cast<std::size_t>(c.solver(instance.f, &solutions, nullptr));
      batches.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() /
                        static_cast<double>(instances.size()));
    }
    const double us = quantile(batches, 0.5);
    csv << c.name << "," << us << "\n";
    std::printf("  %-44s %10.1f us  (%zu solutions)\n", c.name.c_str(), us, sink);
  }
}

}  // namespace

std::function<int()> add_minimal_command(CLI::App& app, CLI::App** command) {
  auto a = std::make_shared<Arguments>();
  *command = app.add_subcommand("minimal", "Minimal solvers (Ask, Kuang & Astrom, section 6.1): CSV in --out");
  (*command)->add_option("--study", a->study, "stability, noise, time or all")
      ->check(CLI::IsMember({"stability", "noise", "time", "all"}))->capture_default_str();
  (*command)->add_option("--out", a->out, "Folder for the CSV files")->capture_default_str();
  (*command)->add_option("--trials", a->trials, "Instances per solver (noise: at most 200)")->capture_default_str();
  (*command)->add_option("--seed", a->seed, "Seed")->capture_default_str();
  return [a] {
    const bool all = a->study == "all";
    if (all || a->study == "stability") {
      std::printf("== error without noise, %d instances per solver (failed: no solution within 1e-3)\n", a->trials);
      stability(*a);
    }
    if (all || a->study == "noise") {
      std::printf("== error against Gaussian noise on f\n");
      noise(*a);
    }
    if (all || a->study == "time") {
      std::printf("== time per call\n");
      timing(*a);
    }
    return 0;
  };
}

}  // namespace tdoa::bench
