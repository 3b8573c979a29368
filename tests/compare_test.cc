#include "test_support.h"
#include <tdoa/compare.h>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>

namespace tdoa {
namespace {

unsigned next_seed() {
  static unsigned seed = 1;
  return seed++;
}

Eigen::MatrixXd rotation_2d(double angle) {
  Eigen::MatrixXd r(2, 2);
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

Configuration transformed(const Configuration& c, const Eigen::MatrixXd& r, const Eigen::VectorXd& t) {
  Configuration out = c;
  out.receivers = (r * c.receivers).colwise() + t;
  out.sources = (r * c.sources).colwise() + t;
  return out;
}

Configuration example(int dim) {
  Configuration c;
  c.receivers = testing::random_matrix(dim, 5, next_seed());
  c.sources = testing::random_matrix(dim, 8, next_seed());
  c.emission_times = Eigen::VectorXd(testing::random_matrix(8, 1, next_seed()));
  return c;
}

TEST(Compare, RecoversRotationTranslationAndMirror) {
  const Configuration truth = example(2);
  Eigen::MatrixXd mirror = Eigen::MatrixXd::Identity(2, 2);
  mirror(1, 1) = -1;
  for (const bool mirrored : {false, true}) {
    const Eigen::MatrixXd r = mirrored ? Eigen::MatrixXd(rotation_2d(0.7) * mirror) : rotation_2d(0.7);
    const Configuration estimate = transformed(truth, r, Eigen::Vector2d(3, -1));
    const ComparisonReport report = compare_configurations(estimate, truth);
    EXPECT_EQ(report.alignment.mirrored, mirrored);
    EXPECT_LT(report.receiver_max, 1e-13);
    EXPECT_LT(report.source_max, 1e-13);
    EXPECT_EQ(report.emission_max, 0);
  }
}

TEST(Compare, ThreeDimensionsWithMirror) {
  const Configuration truth = example(3);
  const Eigen::MatrixXd q = testing::random_matrix(3, 3, next_seed()).householderQr().householderQ();  // any orthogonal
  const ComparisonReport report = compare_configurations(transformed(truth, q, Eigen::Vector3d(1, 2, 3)), truth);
  EXPECT_EQ(report.alignment.mirrored, q.determinant() < 0);
  EXPECT_LT(report.receiver_max, 1e-13);
}

TEST(Compare, MeasuresAKnownDisplacement) {
  Configuration truth;
  truth.receivers = Eigen::MatrixXd::Zero(2, 4);
  truth.receivers << 0, 1, 0, 1, 0, 0, 1, 1;  // unit square
  truth.sources = Eigen::MatrixXd::Zero(2, 0);
  truth.emission_times = Eigen::VectorXd::Zero(0);
  Configuration estimate = truth;
  estimate.receivers.row(0) *= 1.2;  // stretched: no rigid map undoes it
  const ComparisonReport report = compare_configurations(estimate, truth);
  // The best alignment centres the stretch: every receiver is off by 0.1 in x.
  EXPECT_NEAR(report.receiver_rms, 0.1, 1e-12);
  EXPECT_NEAR(report.receiver_max, 0.1, 1e-12);
}

TEST(Compare, RejectsMismatchedSizes) {
  Configuration a = example(2), b = example(2);
  b.sources.conservativeResize(Eigen::NoChange, 3);
  EXPECT_THROW(compare_configurations(a, b), std::invalid_argument);
}

}  // namespace
}  // namespace tdoa
