#include "test_support.h"

#include <tdoa/refine.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tdoa {
namespace {

// From a perturbed start, LM returns to the exact configuration (in the gauge frame).
TEST(Refine, ConvergesOnExactData) {
  for (const int m : {10, 20}) {
    SimulationOptions options;
    options.signals = m;
    const Simulation s = simulate(options);
    Configuration start = to_gauge_frame(s.truth);
    const Configuration truth = start;
    start.receivers.rightCols(start.num_receivers() - 2) += 0.01 * testing::random_matrix(2, start.num_receivers() - 2, 3);
    start.receivers(0, 1) += 0.01;
    start.sources += 0.02 * testing::random_matrix(2, start.num_sources(), 4);
    const double y2 = start.receivers(1, 1);
    const RefineSummary summary = refine_configuration(s.instance, &start);
    EXPECT_LT(summary.final_cost, summary.initial_cost);
    EXPECT_LT(verify_configuration(s.instance, start, 1e-10).max_residual, 1e-10) << "m = " << m << ", "
        << summary.iterations << " iterations, cost " << summary.final_cost;
    EXPECT_LT((start.receivers - truth.receivers).cwiseAbs().maxCoeff(), 1e-8);
    // The gauge stays fixed: receiver 1 at the origin, receiver 2 on the x-axis.
    EXPECT_EQ(start.receivers.col(0).norm(), 0);
    EXPECT_EQ(start.receivers(1, 1), y2);
  }
}

// Jittered data whose unbounded least-squares fit takes sources outwards.
Simulation twelve_jittered_signals() {
  SimulationOptions options;
  options.signals = 12;
  options.seed = 7;
  options.uniform_noise = 5e-4;
  return simulate(options);
}

// With a bound on the sources' distance from receiver 1, both refinements keep every source within
// it; without one, the farthest source of these data lies beyond it.
TEST(Refine, SourcesStayWithinTheirBound) {
  const Simulation s = twelve_jittered_signals();
  const Configuration truth = to_gauge_frame(s.truth);
  const auto farthest = [](const Configuration& c) {
    return (c.sources.colwise() - c.receivers.col(0)).colwise().norm().maxCoeff();
  };
  const double bound = 0.8 * farthest(truth);
  Configuration free = truth;
  refine_configuration(s.instance, &free);
  EXPECT_GT(farthest(free), bound);
  RefineOptions bounded;
  bounded.max_source_distance = bound;
  Configuration fit = truth;
  const RefineSummary summary = refine_configuration(s.instance, &fit, bounded);
  EXPECT_LE(farthest(fit), bound * (1 + 1e-12));
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  MinimaxOptions tightening;
  tightening.max_source_distance = bound;
  Configuration tight = fit;
  const MinimaxSummary minimax = refine_max_residual(s.instance, &tight, tightening);
  EXPECT_LE(farthest(tight), bound * (1 + 1e-12));
  EXPECT_LE(minimax.final_max, minimax.initial_max);
}

// With a diameter, both refinements keep every source within it of every receiver (and within
// the bound about receiver 1 as well); without one, a source of these data lies beyond it.
TEST(Refine, SourcesStayWithinTheDiameterOfEveryReceiver) {
  const Simulation s = twelve_jittered_signals();
  const Configuration truth = to_gauge_frame(s.truth);
  const auto farthest = [](const Configuration& c) {  // the largest source-receiver distance
    double largest = 0;
    for (Eigen::Index i = 0; i < c.receivers.cols(); ++i) {
      largest = std::max(largest, (c.sources.colwise() - c.receivers.col(i)).colwise().norm().maxCoeff());
    }
    return largest;
  };
  const double diameter = 0.9 * farthest(truth);
  Configuration free = truth;
  refine_configuration(s.instance, &free);
  ASSERT_GT(farthest(free), diameter);
  RefineOptions bounded;
  bounded.diameter = diameter;
  bounded.max_source_distance = 2;
  Configuration fit = truth;
  const RefineSummary summary = refine_configuration(s.instance, &fit, bounded);
  EXPECT_LE(farthest(fit), diameter * (1 + 1e-12));
  EXPECT_LE((fit.sources.colwise() - fit.receivers.col(0)).colwise().norm().maxCoeff(), 2 * (1 + 1e-12));
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  MinimaxOptions tightening;
  tightening.diameter = diameter;
  Configuration tight = fit;
  const MinimaxSummary minimax = refine_max_residual(s.instance, &tight, tightening);
  EXPECT_LE(farthest(tight), diameter * (1 + 1e-12));
  EXPECT_LE(minimax.final_max, minimax.initial_max);
}

// Residuals within 1 % of the largest, and the largest, of a configuration.
int near_largest(const Instance& instance, const Configuration& c, double* largest) {
  std::vector<double> residuals;
  for (int j = 0; j < instance.num_signals(); ++j) {
    for (int i = 0; i < instance.num_receivers(); ++i) {
      residuals.push_back(std::abs(instance.times(i, j) - c.emission_times(j) -
                                   (c.receivers.col(i) - c.sources.col(j)).norm() / instance.speed_per_time_unit()));
    }
  }
  *largest = *std::max_element(residuals.begin(), residuals.end());
  return static_cast<int>(std::count_if(residuals.begin(), residuals.end(), [&](double r) { return r >= 0.99 * *largest; }));
}

// On jittered data, minimax refinement of the least-squares fit lowers the largest residual by a
// third (1.4 to 1.6 times on these seeds) and leaves many residuals at that largest value, as an
// L-infinity optimum does; it stays beside the least-squares fit, in the same gauge.
TEST(Refine, MinimaxLowersTheLargestResidual) {
  for (const std::uint64_t seed : {20001, 20002, 20003}) {
    SimulationOptions options;
    options.signals = 20;
    options.seed = seed;
    options.uniform_noise = 5e-4;
    const Simulation s = simulate(options);
    Configuration fit = to_gauge_frame(s.truth);
    refine_configuration(s.instance, &fit);
    double least_squares = 0;
    const int active_before = near_largest(s.instance, fit, &least_squares);
    Configuration tight = fit;
    const MinimaxSummary summary = refine_max_residual(s.instance, &tight);
    double largest = 0;
    const int active = near_largest(s.instance, tight, &largest);
    EXPECT_DOUBLE_EQ(summary.initial_max, least_squares) << seed;
    EXPECT_DOUBLE_EQ(summary.final_max, largest) << seed;
    EXPECT_LT(largest, 0.8 * least_squares) << seed;
    EXPECT_LT(active_before, 5) << seed;
    EXPECT_GE(active, 12) << seed;
    EXPECT_TRUE(verify_configuration(s.instance, tight, 1.001 * largest).pass) << seed;
    EXPECT_LT((tight.receivers - fit.receivers).cwiseAbs().maxCoeff(), 0.05) << seed;
    EXPECT_EQ(tight.receivers.col(0).norm(), 0);
    EXPECT_EQ(tight.receivers(1, 1), fit.receivers(1, 1));
  }
}

// Where the residuals are at rounding level already, it changes nothing for the worse.
TEST(Refine, MinimaxKeepsAnExactFit) {
  SimulationOptions options;
  options.signals = 10;
  const Simulation s = simulate(options);
  Configuration c = to_gauge_frame(s.truth);
  const MinimaxSummary summary = refine_max_residual(s.instance, &c);
  EXPECT_LE(summary.final_max, summary.initial_max);
  EXPECT_LT(summary.final_max, 1e-12);
}

}  // namespace
}  // namespace tdoa
