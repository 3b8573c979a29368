// Far-field factorization (Kuang et al.): minimal and overdetermined solvers, every failure
// mode, the degenerate analysis, and both refinements.
#include "far_field/direction_fit.h"
#include "far_field/metric.h"
#include "far_field/problem.h"
#include "simulate/random.h"

#include <tdoa/compare.h>
#include <tdoa/far_field.h>
#include <tdoa/far_field_refine.h>
#include <tdoa/simulate.h>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tdoa {
namespace {


struct FarFieldData {
  Eigen::MatrixXd positions, directions;
  Eigen::VectorXd offsets;
  Eigen::MatrixXd distances() const {
    return positions.transpose() * directions + Eigen::VectorXd::Ones(positions.cols()) * offsets.transpose();
  }
};

// The simplex, then receivers uniform in the unit cube; directions uniform on the sphere.
FarFieldData random_data(sim::Random& random, int dim, int n, int m) {
  FarFieldData data;
  data.positions.resize(dim, n);
  const Eigen::MatrixXd corners = regular_simplex(dim);  // the paper's tetrahedron
  for (int i = 0; i < n; ++i) {
    data.positions.col(i) = i <= dim ? Eigen::VectorXd(corners.col(i)) : random.in_box(Eigen::VectorXd::Ones(dim));
  }
  data.directions.resize(dim, m);
  data.offsets.resize(m);
  for (int j = 0; j < m; ++j) {
    data.directions.col(j) = random.on_unit_sphere(dim);
    data.offsets(j) = random.uniform(-10, 10);
  }
  return data;
}

// Mean distance between estimated and true receivers after the best rotation (mirror allowed)
// and translation: the paper's error measure.
double mean_position_error(const Eigen::MatrixXd& estimate, const Eigen::MatrixXd& truth) {
  const RigidTransform t = best_rigid_transform(estimate, truth);
  return ((t.rotation * estimate).colwise() + t.translation - truth).colwise().norm().mean();
}

// The largest angle between estimated and true directions after the same alignment.
double max_direction_angle(const FarFieldSolution& s, const FarFieldData& truth) {
  const RigidTransform t = best_rigid_transform(s.positions, truth.positions);
  double worst = 0;
  for (Eigen::Index j = 0; j < s.directions.cols(); ++j) {
    // 2 asin(chord / 2): exact for small angles, where acos loses half the digits.
    const double chord = (t.rotation * s.directions.col(j) - truth.directions.col(j)).norm();
    worst = std::max(worst, 2 * std::asin(std::min(1.0, chord / 2)));
  }
  return worst;
}

// The paper culls instances whose three largest singular values are not above a threshold or
// whose directions lie near a conic; we cull on the same two quantities.
bool well_conditioned(const FarFieldData& data, int dim) {
  const Eigen::MatrixXd d = data.distances();
  const Eigen::MatrixXd reduced = d.bottomRows(d.rows() - 1).rowwise() - d.row(0);
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(reduced).singularValues();
  if (sigma(dim - 1) < 1e-3 * sigma(0)) return false;
  const Eigen::VectorXd c =
      Eigen::JacobiSVD<Eigen::MatrixXd>(far_field::metric_constraints(data.directions)).singularValues();
  return c(c.size() - 1) > 1e-3 * c(0);
}

FarFieldOptions options_for(int dim, FarFieldReduction reduction = FarFieldReduction::kFirstReceiver) {
  FarFieldOptions o;
  o.dim = dim;
  o.reduction = reduction;
  return o;
}

// Kuang et al. 3.1: 10,000 random minimal problems, receivers at the tetrahedron's corners. The
// paper reports a mean position error of 6.8e-15; we measured 4.3e-15 (seed 1, worst 2.1e-13) and
// assert 2e-14.
TEST(FarFieldMinimal, TenThousandTetrahedraAtMachinePrecision) {
  for (const auto reduction : {FarFieldReduction::kFirstReceiver, FarFieldReduction::kCentroid}) {
    sim::Random random(1);
    double sum = 0, worst = 0;
    int count = 0, culled = 0;
    while (count < 10000) {
      const FarFieldData data = random_data(random, 3, 4, 6);
      if (!well_conditioned(data, 3)) {
        ++culled;
        continue;
      }
      const FarFieldReport report = solve_far_field(data.distances(), options_for(3, reduction));
      ASSERT_EQ(report.status, FarFieldStatus::kSolved) << report.message;
      ASSERT_TRUE(report.minimal);
      ASSERT_EQ(report.solutions.size(), 1u);
      const double error = mean_position_error(report.solutions[0].positions, data.positions);
      sum += error;
      worst = std::max(worst, error);
      ++count;
    }
    const double mean = sum / count;
    std::printf("minimal 4x6 (%s): mean position error %.3g, worst %.3g, %d culled\n",
                reduction == FarFieldReduction::kCentroid ? "centroid" : "first receiver", mean, worst, culled);
    EXPECT_LT(mean, 2e-14);
    EXPECT_LT(culled, 1000);
  }
}

// A nearly flat array (heights 1e-5) is still full rank: solved, not mistaken for a cone, with
// a warning that it is fragile only when it is.
TEST(FarFieldMinimal, NearlyFlatArrayIsSolved) {
  sim::Random random(20);
  for (int trial = 0; trial < 20; ++trial) {
    FarFieldData data = random_data(random, 3, 4, 6);
    data.positions.row(2) *= 1e-5 / data.positions.row(2).cwiseAbs().maxCoeff();
    const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
    ASSERT_EQ(report.status, FarFieldStatus::kSolved) << report.message;
    EXPECT_LT(mean_position_error(report.solutions[0].positions, data.positions), 1e-9);
    EXPECT_EQ(report.message.find("nearly rank deficient"), std::string::npos) << report.message;
  }
}

TEST(FarFieldMinimal, TinyInputsGiveAStatus) {
  sim::Random random(21);
  for (const auto& [n, m] : std::vector<std::pair<int, int>>{{1, 6}, {2, 1}, {2, 2}, {4, 1}, {4, 2}, {3, 6}, {8, 2}}) {
    const FarFieldData data = random_data(random, 3, std::max(n, 1), m);
    const FarFieldReport report = solve_far_field(data.distances().topRows(n), options_for(3));
    EXPECT_NE(report.status, FarFieldStatus::kSolved) << n << " x " << m;
    EXPECT_FALSE(report.message.empty());
    for (const FarFieldSolution& s : report.solutions) {
      EXPECT_TRUE(s.positions.allFinite() && s.directions.allFinite()) << n << " x " << m;
      EXPECT_FALSE(s.assumption.empty());
    }
  }
}

TEST(FarFieldMinimal, PlaneThreeByThree) {
  sim::Random random(2);
  double sum = 0;
  int count = 0;
  while (count < 2000) {
    const FarFieldData data = random_data(random, 2, 3, 3);
    if (!well_conditioned(data, 2)) continue;
    const FarFieldReport report = solve_far_field(data.distances(), options_for(2));
    ASSERT_EQ(report.status, FarFieldStatus::kSolved) << report.message;
    ASSERT_TRUE(report.minimal);
    sum += mean_position_error(report.solutions[0].positions, data.positions);
    ++count;
  }
  EXPECT_LT(sum / count, 2e-14);
}

TEST(FarFieldMinimal, SolutionExplainsTheDataExactly) {
  sim::Random random(3);
  const FarFieldData data = random_data(random, 3, 4, 6);
  const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
  ASSERT_TRUE(report.ok());
  const FarFieldSolution& s = report.solutions[0];
  EXPECT_LT(s.max_residual, 1e-12);
  EXPECT_LT((s.directions.colwise().norm().array() - 1).abs().maxCoeff(), 1e-14);
  EXPECT_LT(s.positions.col(0).norm(), 1e-15);
  EXPECT_LT(max_direction_angle(s, data), 1e-12);
}

// Overdetermined exact data: every size and both reductions recover the truth.
class FarFieldOverdetermined : public ::testing::TestWithParam<std::tuple<int, int, int, FarFieldReduction>> {};

TEST_P(FarFieldOverdetermined, ExactDataRecovered) {
  const auto [dim, n, m, reduction] = GetParam();
  sim::Random random(static_cast<std::uint64_t>(100 * n + m));
  for (int trial = 0; trial < 20; ++trial) {
    const FarFieldData data = random_data(random, dim, n, m);
    const FarFieldReport report = solve_far_field(data.distances(), options_for(dim, reduction));
    ASSERT_EQ(report.status, FarFieldStatus::kSolved) << report.message;
    EXPECT_EQ(report.minimal, n == dim + 1 && m == dim * (dim + 1) / 2);
    EXPECT_LT(mean_position_error(report.solutions[0].positions, data.positions), 1e-11);
    EXPECT_LT(max_direction_angle(report.solutions[0], data), 1e-10);
    EXPECT_LT(report.solutions[0].max_residual, 1e-10);
  }
}

std::string size_name(const ::testing::TestParamInfo<FarFieldOverdetermined::ParamType>& info) {
  const auto [dim, n, m, reduction] = info.param;
  return std::to_string(dim) + "D_" + std::to_string(n) + "r" + std::to_string(m) + "s_" +
         (reduction == FarFieldReduction::kCentroid ? "centroid" : "first");
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, FarFieldOverdetermined,
    ::testing::Combine(::testing::Values(3), ::testing::Values(4, 5, 10), ::testing::Values(6, 7, 20),
                       ::testing::Values(FarFieldReduction::kFirstReceiver, FarFieldReduction::kCentroid)),
    size_name);
INSTANTIATE_TEST_SUITE_P(
    Plane, FarFieldOverdetermined,
    ::testing::Combine(::testing::Values(2), ::testing::Values(3, 6), ::testing::Values(3, 10),
                       ::testing::Values(FarFieldReduction::kFirstReceiver, FarFieldReduction::kCentroid)),
    size_name);

// --- Failure modes, each constructed and reported by name.

TEST(FarFieldFailure, TooFewSignalsForTheMetric) {
  sim::Random random(4);
  const FarFieldData data = random_data(random, 3, 8, 5);
  const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
  EXPECT_EQ(report.status, FarFieldStatus::kTooFewData);
  EXPECT_NE(report.message.find("need at least 6"), std::string::npos) << report.message;
  EXPECT_TRUE(report.solutions.empty());
}

TEST(FarFieldFailure, SignalWithEqualTimesEverywhere) {
  sim::Random random(22);
  const FarFieldData data = random_data(random, 3, 6, 9);
  Eigen::MatrixXd d = data.distances();
  d.col(4).setConstant(3.0);  // no unit direction is orthogonal to a 3-D array
  const FarFieldReport report = solve_far_field(d, options_for(3));
  EXPECT_EQ(report.status, FarFieldStatus::kInconsistentSignal) << report.message;
  EXPECT_NE(report.message.find("signal 5"), std::string::npos) << report.message;
  EXPECT_TRUE(report.solutions.empty());
}

TEST(FarFieldFailure, NotFiniteOrBadOptions) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Ones(4, 6);
  d(2, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve_far_field(d, options_for(3)).status, FarFieldStatus::kInvalidInput);
  FarFieldOptions bad;
  bad.dim = 4;
  const FarFieldReport report = solve_far_field(Eigen::MatrixXd::Ones(4, 6), bad);
  EXPECT_EQ(report.status, FarFieldStatus::kInvalidInput);
  EXPECT_NE(report.message.find("dim"), std::string::npos);
}

// Six directions on the circular cone x^2 + y^2 = z^2 tan^2(0.5): n^T diag(1, 1, -tan^2) n = 0,
// so B + t Omega fits them all.
TEST(FarFieldFailure, DirectionsOnACone) {
  sim::Random random(5);
  FarFieldData data = random_data(random, 3, 4, 6);
  const double half_angle = 0.5;
  for (int j = 0; j < 6; ++j) {
    const double phi = 2 * std::numbers::pi * random.uniform();
    data.directions.col(j) << std::sin(half_angle) * std::cos(phi), std::sin(half_angle) * std::sin(phi),
        std::cos(half_angle);
  }
  const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
  ASSERT_EQ(report.status, FarFieldStatus::kDirectionsOnCone) << report.message;
  EXPECT_TRUE(report.solutions.empty());
  ASSERT_EQ(report.cone.rows(), 3);
  // Omega is the cone in the factorization's frame: the factored directions lie on it.
  const Eigen::MatrixXd& factored = report.factored_directions;
  ASSERT_EQ(factored.cols(), 6);
  for (int j = 0; j < 6; ++j) {
    const Eigen::Vector3d n = factored.col(j) / factored.col(j).norm();
    EXPECT_LT(std::abs(n.dot(report.cone * n)), 1e-9);
  }
  // Omega is a proper cone, not a quadric every direction satisfies: a direction off it misses it.
  const Eigen::Vector3d off = Eigen::Vector3d(1, -2, 0.5).normalized();
  EXPECT_GT(std::abs(off.dot(report.cone * off)), 1e-3);
}

// B's constraints all met by the hyperboloid diag(1, 1, -1): B is unique and indefinite.
FarFieldData hyperboloid_data(sim::Random& random, int m) {
  FarFieldData data = random_data(random, 3, 4, m);
  for (int j = 0; j < m; ++j) {
    const double t = random.uniform(-1, 1), phi = 2 * std::numbers::pi * random.uniform();
    data.directions.col(j) << std::cosh(t) * std::cos(phi), std::cosh(t) * std::sin(phi), std::sinh(t);
  }
  return data;
}

TEST(FarFieldFailure, MetricNotPositiveDefiniteInTheMinimalCase) {
  sim::Random random(6);
  const FarFieldData data = hyperboloid_data(random, 6);
  const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
  EXPECT_EQ(report.status, FarFieldStatus::kNotPositiveDefinite) << report.message;
  EXPECT_TRUE(report.solutions.empty());
  EXPECT_NE(report.message.find("not positive definite"), std::string::npos);
}

TEST(FarFieldFailure, OverdeterminedIndefiniteMetricIsFittedOrRefused) {
  sim::Random random(7);
  const FarFieldData data = hyperboloid_data(random, 10);
  const FarFieldReport fitted = solve_far_field(data.distances(), options_for(3));
  ASSERT_EQ(fitted.status, FarFieldStatus::kFittedMetric) << fitted.message;
  ASSERT_EQ(fitted.solutions.size(), 1u);
  EXPECT_LT((fitted.solutions[0].directions.colwise().norm().array() - 1).abs().maxCoeff(), 1e-14);
  EXPECT_TRUE(fitted.solutions[0].positions.allFinite());

  FarFieldOptions strict = options_for(3);
  strict.fit_metric_when_indefinite = false;
  EXPECT_EQ(solve_far_field(data.distances(), strict).status, FarFieldStatus::kNotPositiveDefinite);
}

// The fitted A is no worse than the paper's start A = I on what it minimizes, and does not
// flatten the directions into a plane.
TEST(FarFieldMetric, FitNoWorseThanIdentityAndWellConditioned) {
  sim::Random random(8);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd n(3, 10);
    for (int j = 0; j < 10; ++j) n.col(j) = random.on_unit_sphere(3) * random.uniform(0.5, 1.5);
    const far_field::MetricEstimate metric = far_field::estimate_metric(n, 1e-9);
    ASSERT_TRUE(metric.unique);
    const Eigen::MatrixXd a = far_field::fit_metric_factor(n, metric.metric);
    auto cost = [&](const Eigen::MatrixXd& f) {
      return ((f * n).colwise().squaredNorm().array() - 1).square().sum();
    };
    EXPECT_LE(cost(a), cost(Eigen::MatrixXd::Identity(3, 3)) + 1e-15);
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
    EXPECT_GE(sigma(2), 1e-3 * sigma(0));
  }
}

// --- Rank-deficient data (section 2.2).

TEST(FarFieldDegenerate, PlanarReceiversGiveTheFamilyWithItsConstraints) {
  sim::Random random(9);
  FarFieldData data = random_data(random, 3, 6, 10);
  data.positions.row(2).setZero();  // every receiver in the plane z = 0
  const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
  ASSERT_EQ(report.status, FarFieldStatus::kRankDeficient) << report.message;
  EXPECT_EQ(report.rank, 2);
  ASSERT_EQ(report.solutions.size(), 2u);
  // First: the receivers-in-a-plane reading (the directions are not coplanar, so unit length
  // rules the other one out). Its planar coordinates are the truth's up to a 2 x 2 linear map.
  const FarFieldSolution& s = report.solutions[0];
  EXPECT_NE(s.assumption.find("receivers lie on a common plane"), std::string::npos) << s.assumption;
  EXPECT_NE(s.assumption.find("|A n~_j| <= 1"), std::string::npos);
  const Eigen::MatrixXd estimate = s.positions.topRows(2).transpose();  // n x 2
  const Eigen::MatrixXd truth = data.positions.topRows(2).transpose();
  const Eigen::MatrixXd map = estimate.colPivHouseholderQr().solve(truth);
  EXPECT_LT((estimate * map - truth).norm(), 1e-10);
  EXPECT_LT(s.max_residual, 1e-10);  // a member of the family explains the data
  EXPECT_LE(s.directions.colwise().norm().maxCoeff(), 1 + 1e-12);
  EXPECT_NE(report.solutions[1].assumption.find("cannot all have unit length"), std::string::npos);
  EXPECT_EQ(report.factored_positions.rows(), 2);
  EXPECT_EQ(report.factored_directions.cols(), 10);
}

TEST(FarFieldDegenerate, CoplanarDirectionsMinimalThreeByThree) {
  sim::Random random(10);
  FarFieldData data = random_data(random, 3, 3, 3);
  data.positions.col(2) << 0.2, 0.9, 0.7;  // three receivers in space
  for (int j = 0; j < 3; ++j) {            // directions in the plane z = 0
    const double phi = 2 * std::numbers::pi * random.uniform();
    data.directions.col(j) << std::cos(phi), std::sin(phi), 0;
  }
  const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
  ASSERT_EQ(report.status, FarFieldStatus::kRankDeficient) << report.message;
  EXPECT_EQ(report.rank, 2);
  const FarFieldSolution& s = report.solutions[0];
  EXPECT_NE(s.assumption.find("directions lie on a common plane"), std::string::npos) << s.assumption;
  EXPECT_NE(s.assumption.find("cannot tell this reading from the other"), std::string::npos) << s.assumption;
  // Full reconstruction of the coordinates in the plane of the directions, up to a rotation.
  EXPECT_LT(mean_position_error(s.positions.topRows(2), data.positions.topRows(2)), 1e-12);
  EXPECT_LT((s.directions.colwise().norm().array() - 1).abs().maxCoeff(), 1e-14);
  EXPECT_LT(s.max_residual, 1e-12);
}

TEST(FarFieldDegenerate, CoplanarDirectionsOverdetermined) {
  sim::Random random(11);
  FarFieldData data = random_data(random, 3, 7, 9);
  for (int j = 0; j < 9; ++j) {
    const double phi = 2 * std::numbers::pi * random.uniform();
    data.directions.col(j) << std::cos(phi), std::sin(phi), 0;
  }
  const FarFieldReport report = solve_far_field(data.distances(), options_for(3));
  ASSERT_EQ(report.status, FarFieldStatus::kRankDeficient);
  const FarFieldSolution& s = report.solutions[0];
  EXPECT_NE(s.assumption.find("directions lie on a common plane"), std::string::npos) << s.assumption;
  EXPECT_LT(mean_position_error(s.positions.topRows(2), data.positions.topRows(2)), 1e-11);
}

TEST(FarFieldDegenerate, RankOneCollinearReceiversAndParallelDirections) {
  sim::Random random(12);
  FarFieldData line = random_data(random, 3, 5, 8);
  for (int i = 0; i < 5; ++i) line.positions.col(i) = Eigen::Vector3d(1, 2, 2) * (0.3 * i);
  FarFieldReport report = solve_far_field(line.distances(), options_for(3));
  ASSERT_EQ(report.status, FarFieldStatus::kRankDeficient);
  EXPECT_EQ(report.rank, 1);
  EXPECT_NE(report.message.find("line"), std::string::npos);
  const FarFieldSolution& on_line = report.solutions[0];
  EXPECT_NE(on_line.assumption.find("receivers lie on a common line"), std::string::npos) << on_line.assumption;
  EXPECT_NE(on_line.assumption.find("a = 1/l"), std::string::npos);
  EXPECT_LT(on_line.max_residual, 1e-10);
  // Along the line the spacing is known up to the scale a: ratios of distances are exact.
  const Eigen::VectorXd along = on_line.positions.row(0).transpose();
  EXPECT_NEAR(along(4) / along(2), 2.0, 1e-10);

  FarFieldData parallel = random_data(random, 3, 5, 8);
  for (int j = 0; j < 8; ++j) parallel.directions.col(j) = Eigen::Vector3d(0, 0, j % 2 ? 1 : -1);
  report = solve_far_field(parallel.distances(), options_for(3));
  ASSERT_EQ(report.status, FarFieldStatus::kRankDeficient);
  EXPECT_EQ(report.rank, 1);
  const FarFieldSolution& along_directions = report.solutions[0];
  EXPECT_NE(along_directions.assumption.find("directions lie on a common line"), std::string::npos);
  // The one recovered coordinate is each receiver's height, up to its sign.
  const Eigen::VectorXd height = along_directions.positions.row(0).transpose();
  const Eigen::VectorXd truth = (parallel.positions.row(2).array() - parallel.positions(2, 0)).transpose();
  EXPECT_LT(std::min((height - truth).norm(), (height + truth).norm()), 1e-10);
}

TEST(FarFieldDegenerate, PlaneWithCollinearReceivers) {
  sim::Random random(19);
  FarFieldData data = random_data(random, 2, 5, 6);
  for (int i = 0; i < 5; ++i) data.positions.col(i) = Eigen::Vector2d(0.6, 0.8) * (0.25 * i * i);
  const FarFieldReport report = solve_far_field(data.distances(), options_for(2));
  ASSERT_EQ(report.status, FarFieldStatus::kRankDeficient) << report.message;
  EXPECT_EQ(report.rank, 1);
  const FarFieldSolution& s = report.solutions[0];
  EXPECT_NE(s.assumption.find("receivers lie on a common line"), std::string::npos) << s.assumption;
  EXPECT_LT(s.max_residual, 1e-10);
  // Known up to the scale a: the spacing along the line in ratios.
  const Eigen::VectorXd along = s.positions.row(0).transpose();
  EXPECT_NEAR(along(4) / along(2), 4.0, 1e-10);
  EXPECT_LE(s.directions.colwise().norm().maxCoeff(), 1 + 1e-12);
}

// --- The per-direction subproblem of the alternating refinement.

TEST(FarFieldDirectionFit, GlobalMinimumBeatsDenseSampling) {
  sim::Random random(13);
  auto cost = [](const Eigen::MatrixXd& z, const Eigen::VectorXd& d, const Eigen::VectorXd& n) {
    return (d - z * n).squaredNorm();
  };
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd z = Eigen::MatrixXd::NullaryExpr(6, 3, [&] { return random.uniform(-1, 1); });
    Eigen::VectorXd d = Eigen::VectorXd::NullaryExpr(6, [&] { return random.uniform(-3, 3); });
    if (trial % 4 == 0) d *= 0.01;  // unconstrained optimum inside the sphere
    const Eigen::VectorXd n = far_field::fit_unit_direction(z, d);
    EXPECT_NEAR(n.norm(), 1.0, 1e-14);
    double best = std::numeric_limits<double>::infinity();
    for (int a = 0; a <= 300; ++a) {
      for (int b = 0; b < 600; ++b) {
        const double theta = std::numbers::pi * a / 300, phi = 2 * std::numbers::pi * b / 600;
        const Eigen::Vector3d p(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        best = std::min(best, cost(z, d, p));
      }
    }
    EXPECT_LE(cost(z, d, n), best + 1e-12) << "trial " << trial;
  }
}

TEST(FarFieldDirectionFit, HardCase) {
  // Z^T Z = diag(1, 4, 9), Z^T d with no weight on the first axis and a small rest: the optimum
  // has a free component along the first axis.
  const Eigen::MatrixXd z = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const Eigen::VectorXd d = Eigen::Vector3d(0, 0.6, 1.2);  // Z^T d = (0, 1.2, 3.6)
  const Eigen::VectorXd n = far_field::fit_unit_direction(z, d);
  // mu = 1: n_2 = 1.2 / 3, n_3 = 3.6 / 8, n_1 = sqrt(1 - n_2^2 - n_3^2).
  EXPECT_NEAR(n(1), 0.4, 1e-12);
  EXPECT_NEAR(n(2), 0.45, 1e-12);
  EXPECT_NEAR(std::abs(n(0)), std::sqrt(1 - 0.16 - 0.2025), 1e-12);
}

// --- Refinement.

FarFieldData noisy_problem(sim::Random& random, int dim, int n, int m, double sigma, Eigen::MatrixXd* d) {
  FarFieldData data = random_data(random, dim, n, m);
  *d = data.distances();
  for (Eigen::Index k = 0; k < d->size(); ++k) d->data()[k] += sigma * random.normal();
  return data;
}

TEST(FarFieldRefine, JacobianMatchesFiniteDifferences) {
  for (const int dim : {2, 3}) {
    sim::Random random(14 + static_cast<std::uint64_t>(dim));
    Eigen::MatrixXd d;
    const FarFieldData data = noisy_problem(random, dim, 6, 7, 0.1, &d);
    far_field::State state{data.positions, data.directions, data.offsets};
    state.positions.colwise() -= Eigen::VectorXd(state.positions.col(0));
    const Eigen::MatrixXd jac = far_field::jacobian(d, state);
    ASSERT_EQ(jac.cols(), far_field::parameter_count(state));
    const double h = 1e-6;
    for (Eigen::Index k = 0; k < jac.cols(); ++k) {
      Eigen::VectorXd step = Eigen::VectorXd::Zero(jac.cols());
      step(k) = h;
      const Eigen::VectorXd plus = far_field::residuals(d, far_field::retract(state, step));
      step(k) = -h;
      const Eigen::VectorXd minus = far_field::residuals(d, far_field::retract(state, step));
      const Eigen::VectorXd numeric = (plus - minus) / (2 * h);
      EXPECT_LT((numeric - jac.col(k)).cwiseAbs().maxCoeff(), 1e-8) << "dim " << dim << " parameter " << k;
    }
  }
}

TEST(FarFieldRefine, SchurStepEqualsDenseNormalEquations) {
  sim::Random random(16);
  Eigen::MatrixXd d;
  const FarFieldData data = noisy_problem(random, 3, 5, 8, 0.1, &d);
  const far_field::State state{data.positions.colwise() - Eigen::VectorXd(data.positions.col(0)), data.directions,
                               data.offsets};
  for (const double lambda : {1e-3, 1.0}) {
    const Eigen::MatrixXd jac = far_field::jacobian(d, state);
    Eigen::MatrixXd normal = jac.transpose() * jac;
    normal.diagonal() *= 1 + lambda;
    const Eigen::VectorXd dense = normal.ldlt().solve(-jac.transpose() * far_field::residuals(d, state));
    const Eigen::VectorXd schur = far_field::damped_step(d, state, lambda);
    EXPECT_LT((dense - schur).norm(), 1e-9 * dense.norm()) << "lambda " << lambda;
  }
}

// Both lower the cost from the factorization's start. On moderate noise they reach the same
// minimum, LM in far fewer iterations; at the paper's sigma = 0.1 on a unit array some instances
// have a flat valley (directions pushed towards a plane, positions stretched along its normal)
// where neither settles quickly, so there only the decrease is asserted.
TEST(FarFieldRefine, BothMethodsDecreaseTheCost) {
  sim::Random random(17);
  for (const double sigma : {0.01, 0.1}) {
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::MatrixXd d;
      noisy_problem(random, 3, 10, 10, sigma, &d);
      const FarFieldReport init = solve_far_field(d, options_for(3));
      ASSERT_TRUE(init.ok()) << init.message;
      const double start = far_field_cost(d, init.solutions[0].positions, init.solutions[0].directions);

      FarFieldSolution lm = init.solutions[0];
      const FarFieldRefineSummary lm_summary = refine_far_field_lm(d, &lm);
      EXPECT_NEAR(lm_summary.initial_cost, start, 1e-9 * start);
      EXPECT_LT(lm_summary.final_cost, start);
      EXPECT_LT((lm.directions.colwise().norm().array() - 1).abs().maxCoeff(), 1e-13);

      FarFieldSolution alternating = init.solutions[0];
      FarFieldRefineOptions options;
      options.max_iterations = 5000;
      const FarFieldRefineSummary alt_summary = refine_far_field_alternating(d, &alternating, options);
      EXPECT_LT(alt_summary.final_cost, start);
      // Coordinate descent never goes up.
      double previous = alt_summary.initial_cost;
      for (const double c : alt_summary.cost_history) {
        EXPECT_LE(c, previous * (1 + 1e-12));
        previous = c;
      }
      if (sigma == 0.01) {
        EXPECT_TRUE(lm_summary.converged);
        EXPECT_TRUE(alt_summary.converged);
        EXPECT_NEAR(alt_summary.final_cost, lm_summary.final_cost, 1e-6 * lm_summary.final_cost);
        EXPECT_LT(lm_summary.iterations, alt_summary.iterations);
      }
    }
  }
}

TEST(FarFieldRefine, PaperDampingAndCallback) {
  sim::Random random(18);
  Eigen::MatrixXd d;
  const FarFieldData data = noisy_problem(random, 3, 10, 10, 0.1, &d);
  FarFieldSolution s = solve_far_field(d, options_for(3)).solutions.at(0);
  FarFieldRefineOptions options;
  options.adapt_lambda = false;  // lambda = 1 throughout, as the paper
  int calls = 0;
  options.callback = [&](int iteration, const FarFieldSolution& current) {
    EXPECT_EQ(iteration, ++calls);
    EXPECT_EQ(current.positions.cols(), 10);
    return true;
  };
  const FarFieldRefineSummary summary = refine_far_field_lm(d, &s, options);
  EXPECT_EQ(calls, summary.iterations);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  ASSERT_EQ(summary.cost_history.size(), static_cast<std::size_t>(summary.iterations));
  // Every step is taken; what is returned is the lowest-cost point visited (its offsets then
  // set to their least-squares values, which can only lower the cost a little more).
  const double lowest = *std::min_element(summary.cost_history.begin(), summary.cost_history.end());
  EXPECT_LE(summary.final_cost, lowest * (1 + 1e-12));
  EXPECT_GT(summary.final_cost, lowest * (1 - 1e-6));
  EXPECT_DOUBLE_EQ(far_field_cost(d, s.positions, s.directions), summary.final_cost);
}

TEST(FarFieldRefine, RejectsMismatchedSolutions) {
  FarFieldSolution s;
  s.positions = Eigen::MatrixXd::Zero(3, 4);
  s.directions = Eigen::MatrixXd::Ones(3, 5);
  EXPECT_THROW(refine_far_field_lm(Eigen::MatrixXd::Zero(4, 6), &s), std::invalid_argument);
  EXPECT_THROW(refine_far_field_alternating(Eigen::MatrixXd::Zero(4, 6), &s), std::invalid_argument);
}

}  // namespace
}  // namespace tdoa
