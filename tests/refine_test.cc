#include "test_support.h"

#include <tdoa/refine.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>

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

}  // namespace
}  // namespace tdoa
