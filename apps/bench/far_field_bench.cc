// The far-field studies of Kuang, Ask, Burgess & Astrom, section 3, on our solvers:
//   minimal      Fig. 1: minimal solver (tetrahedron, 6 senders on a sphere of radius R), failure
//                rate and mean position error against the relative distance R.
//   sizes        Fig. 2: the same for non-minimal sizes (tetrahedron plus receivers in the unit
//                cube), the initializer only, with the paper's and the centroid reduction.
//   convergence  Fig. 3: alternating against Levenberg-Marquardt, m = k = 10, exact far-field
//                model plus Gaussian noise sigma = 0.1; error and cost per iteration.
//   noise        Fig. 4: noise sweep at R = 1e2 and 1e7, 5 receivers, 10 senders: initializer
//                and LM errors, initializer failure rate.
//   time         microseconds per call.
#include "far_field_bench.h"
#include "statistics.h"

#include "simulate/random.h"

#include <tdoa/compare.h>
#include <tdoa/far_field.h>
#include <tdoa/far_field_refine.h>
#include <tdoa/simulate.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace tdoa::bench {
namespace {

struct Arguments {
  std::string study = "all";
  std::string out = "docs/far_field";
  int trials = 1000;
  std::uint64_t seed = 1;
};

double mean_position_error(const Eigen::MatrixXd& estimate, const Eigen::MatrixXd& truth) {
  const RigidTransform t = best_rigid_transform(estimate, truth);
  return ((t.rotation * estimate).colwise() + t.translation - truth).colwise().norm().mean();
}

// Near-field TDOA data of the paper's setup: distances c t_ij (speed 1).
struct NearField {
  Eigen::MatrixXd distances;
  Eigen::MatrixXd receivers;
};

NearField near_field(int n, int m, double distance, double sigma, std::uint64_t seed) {
  SimulationOptions o;
  o.setup = Setup::kFarField;
  o.receivers = n;
  o.signals = m;
  o.distance = distance;
  o.gaussian_noise = sigma;
  o.seed = seed;
  const Simulation s = simulate(o);
  return {s.instance.times * s.instance.speed_per_time_unit(), s.truth.receivers};
}

const std::vector<double>& distances_swept() {
  static const std::vector<double> d = {1, 2, 5, 10, 20, 50, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
  return d;
}

FarFieldOptions options_with(FarFieldReduction reduction) {
  FarFieldOptions o;
  o.reduction = reduction;
  return o;
}

const char* reduction_name(FarFieldReduction r) { return r == FarFieldReduction::kFirstReceiver ? "first" : "centroid"; }

// Figs. 1 and 2: success and error of the factorization against the relative distance.
void sweep_sizes(const Arguments& a, const std::vector<std::pair<int, int>>& sizes, const std::string& file,
                 const std::vector<FarFieldReduction>& reductions) {
  std::ofstream csv = open_csv(a.out, file);
  csv << "receivers,senders,distance,reduction,trials,solved,fitted,not_positive_definite,on_cone,rank_deficient,"
         "mean_error,median_error,mean_error_with_fitted\n";
  std::printf("%-6s %-9s %-9s %7s %8s %8s %12s %12s\n", "size", "distance", "reduce", "failed", "fitted", "NPD",
              "mean error", "median");
  for (const auto& [n, m] : sizes) {
    for (const double distance : distances_swept()) {
      for (const FarFieldReduction reduction : reductions) {
        std::vector<double> errors, with_fitted;
        int solved = 0, fitted = 0, npd = 0, cone = 0, rank = 0;
        for (int t = 0; t < a.trials; ++t) {
          const NearField data = near_field(n, m, distance, 0, a.seed + static_cast<std::uint64_t>(t));
          const FarFieldReport r = solve_far_field(data.distances, options_with(reduction));
          switch (r.status) {
            case FarFieldStatus::kSolved: ++solved; break;
            case FarFieldStatus::kFittedMetric: ++fitted; break;
            case FarFieldStatus::kNotPositiveDefinite: ++npd; break;
            case FarFieldStatus::kDirectionsOnCone: ++cone; break;
            default: ++rank; break;
          }
          if (r.ok()) {
            const double e = mean_position_error(r.solutions[0].positions, data.receivers);
            with_fitted.push_back(e);
            if (r.status == FarFieldStatus::kSolved) errors.push_back(e);
          }
        }
        csv << n << "," << m << "," << distance << "," << reduction_name(reduction) << "," << a.trials << ","
            << solved << "," << fitted << "," << npd << "," << cone << "," << rank << "," << mean(errors) << ","
            << median(errors) << "," << mean(with_fitted) << "\n";
        std::printf("r%ds%-3d %-9.3g %-9s %6.1f%% %7.1f%% %7.1f%% %12.3g %12.3g\n", n, m, distance,
                    reduction_name(reduction), 100.0 * (a.trials - solved) / a.trials, 100.0 * fitted / a.trials,
                    100.0 * npd / a.trials, mean(errors), median(errors));
      }
    }
  }
}

// Exact far-field data D = Z^T N + noise, the paper's Fig. 3 setup.
struct PlaneWaves {
  Eigen::MatrixXd distances, receivers;
};

PlaneWaves plane_waves(int n, int m, double sigma, std::uint64_t seed) {
  sim::Random random(seed);
  PlaneWaves p;
  const Eigen::MatrixXd corners = regular_simplex(3);
  p.receivers.resize(3, n);
  for (int i = 0; i < n; ++i) p.receivers.col(i) = i < 4 ? Eigen::VectorXd(corners.col(i)) : random.in_box(Eigen::VectorXd::Ones(3));
  Eigen::MatrixXd directions(3, m);
  for (int j = 0; j < m; ++j) directions.col(j) = random.on_unit_sphere(3);
  p.distances = p.receivers.transpose() * directions;
  for (Eigen::Index k = 0; k < p.distances.size(); ++k) p.distances.data()[k] += sigma * random.normal();
  return p;
}

void convergence(const Arguments& a) {
  constexpr int kIterations = 300;
  struct Method {
    const char* name;
    bool lm, adapt;
  };
  const Method methods[] = {{"alternating", false, false}, {"lm-paper", true, false}, {"lm-adaptive", true, true}};
  // Iterations until the cost is within 1e-3 and 1e-6 (relative) of the lowest any method reached.
  constexpr double kWithin[2] = {1e-3, 1e-6};
  std::vector<double> to_converge[2][3], final_error[3], init_error;
  int stalled[2][3] = {{0, 0, 0}, {0, 0, 0}};
  // Per method and iteration (0: the start), across trials: position errors and the cost above
  // the lowest any method reached on that trial (relative). A method that stopped early keeps
  // its last value.
  std::vector<double> error_at[3][kIterations + 1], excess_at[3][kIterations + 1];
  const int trials = std::min(a.trials, 200);
  for (int t = 0; t < trials; ++t) {
    const PlaneWaves data = plane_waves(10, 10, 0.1, a.seed + static_cast<std::uint64_t>(t));
    const FarFieldReport init = solve_far_field(data.distances, options_with(FarFieldReduction::kFirstReceiver));
    if (!init.ok()) continue;
    init_error.push_back(mean_position_error(init.solutions[0].positions, data.receivers));
    std::vector<double> histories[3];
    for (int k = 0; k < 3; ++k) {
      FarFieldSolution s = init.solutions[0];
      FarFieldRefineOptions o;
      o.max_iterations = kIterations;
      o.tolerance = 0;  // run them all: the curve is the point
      o.adapt_lambda = methods[k].adapt;
      std::vector<double> errors;
      o.callback = [&](int, const FarFieldSolution& current) {
        errors.push_back(mean_position_error(current.positions, data.receivers));
        return true;
      };
      const FarFieldRefineSummary summary =
          methods[k].lm ? refine_far_field_lm(data.distances, &s, o) : refine_far_field_alternating(data.distances, &s, o);
      errors.insert(errors.begin(), init_error.back());
      errors.resize(kIterations + 1, errors.back());
      for (int i = 0; i <= kIterations; ++i) error_at[k][i].push_back(errors[static_cast<std::size_t>(i)]);
      histories[k] = summary.cost_history;
      histories[k].insert(histories[k].begin(), summary.initial_cost);
      histories[k].resize(kIterations + 1, histories[k].back());
      final_error[k].push_back(errors.empty() ? init_error.back() : errors.back());
    }
    double best = std::numeric_limits<double>::infinity();
    for (const auto& h : histories) {
      for (const double c : h) best = std::min(best, c);
    }
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i <= kIterations; ++i) {
        excess_at[k][i].push_back((histories[k][static_cast<std::size_t>(i)] - best) / best);
      }
    }
    for (int w = 0; w < 2; ++w) {
      for (int k = 0; k < 3; ++k) {
        int reached = 0;
        for (std::size_t i = 1; i < histories[k].size() && !reached; ++i) {
          if (histories[k][i] <= best * (1 + kWithin[w])) reached = static_cast<int>(i);
        }
        if (reached) to_converge[w][k].push_back(reached);
        else ++stalled[w][k];
      }
    }
  }
  std::ofstream csv = open_csv(a.out, "convergence.csv");
  csv << "method,iteration,median_error,mean_error,median_cost_excess\n";
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i <= kIterations; ++i) {
      csv << methods[k].name << "," << i << "," << median(error_at[k][i]) << "," << mean(error_at[k][i]) << ","
          << median(excess_at[k][i]) << "\n";
    }
  }
  std::printf("m = k = 10, sigma = 0.1, %zu trials; initializer position error median %.4g, mean %.4g\n",
              init_error.size(), median(init_error), mean(init_error));
  for (int k = 0; k < 3; ++k) {
    std::printf("  %-12s final position error median %.4g, mean %.4g\n", methods[k].name, median(final_error[k]),
                mean(final_error[k]));
    for (int w = 0; w < 2; ++w) {
      std::printf("    within %.0e of the lowest cost after median %.0f iterations (mean %.1f; not within %d "
                  "iterations in %d trials)\n",
                  kWithin[w], median(to_converge[w][k]), mean(to_converge[w][k]), kIterations, stalled[w][k]);
    }
  }
}

void noise(const Arguments& a) {
  std::ofstream csv = open_csv(a.out, "noise.csv");
  csv << "distance,sigma,trials,init_failed,init_first_error,init_centroid_error,lm_error,"
         "init_first_median,init_centroid_median,lm_median\n";
  const std::vector<double> sigmas = {0, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1};
  std::printf("%-9s %-8s %8s %11s %11s %11s %11s %11s %11s\n", "distance", "sigma", "failed", "mean first",
              "centroid", "LM", "median 1st", "centroid", "LM");
  const int trials = std::min(a.trials, 200);
  for (const double distance : {1e2, 1e7}) {
    for (const double sigma : sigmas) {
      std::vector<double> first, centroid, lm;
      int failed = 0;
      for (int t = 0; t < trials; ++t) {
        const NearField data = near_field(5, 10, distance, sigma, a.seed + static_cast<std::uint64_t>(t));
        const FarFieldReport f = solve_far_field(data.distances, options_with(FarFieldReduction::kFirstReceiver));
        const FarFieldReport c = solve_far_field(data.distances, options_with(FarFieldReduction::kCentroid));
        if (f.status != FarFieldStatus::kSolved) ++failed;
        if (f.ok()) {
          first.push_back(mean_position_error(f.solutions[0].positions, data.receivers));
          FarFieldSolution s = f.solutions[0];
          refine_far_field_lm(data.distances, &s);
          lm.push_back(mean_position_error(s.positions, data.receivers));
        }
        if (c.ok()) centroid.push_back(mean_position_error(c.solutions[0].positions, data.receivers));
      }
      csv << distance << "," << sigma << "," << trials << "," << failed << "," << mean(first) << "," << mean(centroid)
          << "," << mean(lm) << "," << median(first) << "," << median(centroid) << "," << median(lm) << "\n";
      std::printf("%-9.3g %-8.3g %7.1f%% %11.4g %11.4g %11.4g %11.4g %11.4g %11.4g\n", distance, sigma,
                  100.0 * failed / trials, mean(first), mean(centroid), mean(lm), median(first), median(centroid),
                  median(lm));
    }
  }
}

// Median over batches of the time per call, in microseconds.
template <typename F>
double microseconds_per_call(F&& f, int calls) {
  std::vector<double> batches;
  for (int b = 0; b < 15; ++b) {
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < calls; ++k) f();
    batches.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count() / calls);
  }
  return median(batches);
}

void timing(const Arguments& a) {
  std::ofstream csv = open_csv(a.out, "time.csv");
  csv << "what,microseconds\n";
  volatile double sink = 0;
  auto row = [&](const std::string& what, double us) {
    csv << what << "," << us << "\n";
    std::printf("  %-52s %10.2f us\n", what.c_str(), us);
  };
  const NearField minimal = near_field(4, 6, 1e3, 0, a.seed);
  row("factorization, minimal 4 x 6 (3-D)", microseconds_per_call([&] {
        sink = sink + solve_far_field(minimal.distances).solutions.size();
      }, 2000));
  FarFieldOptions plane;
  plane.dim = 2;
  SimulationOptions o2;
  o2.setup = Setup::kFarField;
  o2.dim = 2;
  o2.receivers = 3;
  o2.signals = 3;
  o2.distance = 1e3;
  const Simulation s2 = simulate(o2);
  row("factorization, minimal 3 x 3 (2-D)", microseconds_per_call([&] {
        sink = sink + solve_far_field(s2.instance.times * s2.instance.speed_per_time_unit(), plane).solutions.size();
      }, 2000));
  const NearField over = near_field(10, 20, 1e3, 0, a.seed);
  row("factorization, 10 x 20", microseconds_per_call([&] {
        sink = sink + solve_far_field(over.distances).solutions.size();
      }, 500));
  const NearField large = near_field(32, 200, 1e3, 0, a.seed);
  row("factorization, 32 x 200", microseconds_per_call([&] {
        sink = sink + solve_far_field(large.distances).solutions.size();
      }, 20));
  const PlaneWaves noisy = plane_waves(10, 10, 0.1, a.seed);
  const FarFieldSolution start = solve_far_field(noisy.distances).solutions.at(0);
  FarFieldRefineOptions fixed;
  fixed.max_iterations = 20;
  fixed.tolerance = 0;
  row("LM, 10 x 10, 20 iterations", microseconds_per_call([&] {
        FarFieldSolution s = start;
        sink = sink + refine_far_field_lm(noisy.distances, &s, fixed).final_cost;
      }, 20));
  row("alternating, 10 x 10, 20 iterations", microseconds_per_call([&] {
        FarFieldSolution s = start;
        sink = sink + refine_far_field_alternating(noisy.distances, &s, fixed).final_cost;
      }, 20));
  const PlaneWaves big = plane_waves(32, 200, 0.01, a.seed);
  const FarFieldSolution big_start = solve_far_field(big.distances).solutions.at(0);
  row("LM, 32 x 200, 20 iterations", microseconds_per_call([&] {
        FarFieldSolution s = big_start;
        sink = sink + refine_far_field_lm(big.distances, &s, fixed).final_cost;
      }, 2));
}

}  // namespace

std::function<int()> add_far_field_command(CLI::App& app, CLI::App** command) {
  auto a = std::make_shared<Arguments>();
  *command = app.add_subcommand("farfield", "Far-field studies (Kuang et al., section 3): CSV in --out");
  (*command)->add_option("--study", a->study, "minimal, sizes, convergence, noise, time or all")
      ->check(CLI::IsMember({"minimal", "sizes", "convergence", "noise", "time", "all"}))->capture_default_str();
  (*command)->add_option("--out", a->out, "Folder for the CSV files")->capture_default_str();
  (*command)->add_option("--trials", a->trials, "Instances per point (convergence and noise: at most 200)")
      ->capture_default_str();
  (*command)->add_option("--seed", a->seed, "First seed")->capture_default_str();
  return [a] {
    const bool all = a->study == "all";
    if (all || a->study == "minimal") {
      std::printf("== Fig. 1: minimal solver (paper's reduction), %d trials per distance\n", a->trials);
      sweep_sizes(*a, {{4, 6}}, "minimal.csv", {FarFieldReduction::kFirstReceiver});
    }
    if (all || a->study == "sizes") {
      std::printf("== Fig. 2: non-minimal sizes, initializer only, %d trials per point\n", a->trials);
      sweep_sizes(*a, {{4, 10}, {5, 8}, {6, 10}, {8, 16}, {10, 20}}, "sizes.csv",
                  {FarFieldReduction::kFirstReceiver, FarFieldReduction::kCentroid});
    }
    if (all || a->study == "convergence") {
      std::printf("== Fig. 3: convergence\n");
      convergence(*a);
    }
    if (all || a->study == "noise") {
      std::printf("== Fig. 4: noise, 5 receivers, 10 senders\n");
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
