#include "test_support.h"
#include <tdoa/compare.h>
#include <tdoa/configuration.h>
#include <tdoa/verify.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace tdoa {
namespace {

unsigned next_seed() {
  static unsigned seed = 1;
  return seed++;
}

Configuration random_configuration(int dim, int n, int m) {
  Configuration c;
  c.receivers = testing::random_matrix(dim, n, next_seed());
  c.sources = testing::random_matrix(dim, m, next_seed());
  c.emission_times = Eigen::VectorXd(testing::random_matrix(m, 1, next_seed()));
  return c;
}

TEST(Gauge, PlacesTheFirstReceiversAsDocumented) {
  for (int dim : {2, 3}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Configuration c = random_configuration(dim, 5, 6);
      const Configuration g = to_gauge_frame(c);
      // Exactly: the coordinates the gauge fixes are zeros, not rounding noise.
      EXPECT_EQ(g.receivers.col(0).norm(), 0);
      EXPECT_GT(g.receivers(0, 1), 0);
      EXPECT_EQ(g.receivers.col(1).tail(dim - 1).norm(), 0);
      EXPECT_GE(g.receivers(1, 2), 0);
      if (dim == 3) {
        EXPECT_EQ(g.receivers(2, 2), 0);
        EXPECT_GE(g.receivers(2, 3), 0);
      }
      // A Euclidean transform: every distance and the emission times are kept.
      const ComparisonReport back = compare_configurations(g, c);
      EXPECT_LT(back.receiver_max, 1e-12);
      EXPECT_LT(back.source_max, 1e-12);
      EXPECT_EQ(g.emission_times, c.emission_times);
    }
  }
}

TEST(Gauge, DegenerateReceiversStillGiveAnOrthogonalFrame) {
  Configuration c = random_configuration(2, 4, 3);
  c.receivers.col(1) = c.receivers.col(0);                                      // coincident
  c.receivers.col(2) = c.receivers.col(0) + Eigen::Vector2d(0.3, -0.4);
  c.receivers.col(3) = c.receivers.col(0) + 2 * Eigen::Vector2d(0.3, -0.4);     // collinear
  const Configuration g = to_gauge_frame(c);
  EXPECT_NEAR(g.receivers(0, 2), 0.5, 1e-12);  // the first receiver that defines a direction
  EXPECT_EQ(g.receivers(1, 2), 0);
  EXPECT_EQ(g.receivers(1, 1), 0);  // coincident with receiver 1: exactly at the origin
  EXPECT_LT(compare_configurations(g, c).receiver_max, 1e-12);
}

}  // namespace
}  // namespace tdoa
