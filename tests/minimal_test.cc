// Minimal solvers for receivers and senders of different dimension (Ask, Kuang & Astrom),
// on the paper's section 6.1 data: sensors in [0, 1]^3 meeting each case's dimensions.
#include "minimal/case_templates.h"
#include "minimal/distance_constraints.h"
#include "minimal/plane_receivers_line_senders_3r5s.h"
#include "minimal/rank_constraints.h"
#include "simulate/random.h"

#include <tdoa/compare.h>
#include <tdoa/minimal.h>
#include <tdoa/instance_io.h>
#include <tdoa/minimal_cases.h>
#include <tdoa/result_io.h>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <functional>
#include <set>

namespace tdoa {
namespace {

struct Truth {
  Eigen::MatrixXd receivers, senders;  // 3 x k, 3 x n
  Eigen::VectorXd offsets;
  Eigen::MatrixXd measurements() const {
    Eigen::MatrixXd f(receivers.cols(), senders.cols());
    for (Eigen::Index i = 0; i < f.rows(); ++i) {
      for (Eigen::Index j = 0; j < f.cols(); ++j) f(i, j) = (receivers.col(i) - senders.col(j)).norm() + offsets(j);
    }
    return f;
  }
};

double closest_pair(const Eigen::MatrixXd& points);

// Receivers uniform in the unit square (z = 0), senders in the unit cube (or square).
Truth plane_and_space(sim::Random& random, int k, int n, bool senders_in_plane = false) {
  Truth t;
  t.receivers = Eigen::MatrixXd::Zero(3, k);
  for (int i = 0; i < k; ++i) t.receivers.col(i).head(2) = random.in_box(Eigen::VectorXd::Ones(2));
  t.senders.resize(3, n);
  t.offsets.resize(n);
  for (int j = 0; j < n; ++j) {
    t.senders.col(j) = random.in_box(Eigen::VectorXd::Ones(3));
    if (senders_in_plane) t.senders(2, j) = 0;
    t.offsets(j) = random.uniform(-1, 1);
  }
  return t;
}

// Errors after the best Euclidean map of the plane (mirror allowed); a sender's height only up
// to its sign.
struct Errors {
  double receivers = 0, senders = 0, offsets = 0;
};

Errors errors_of(const MinimalSolution& s, const Truth& t) {
  const RigidTransform map = best_rigid_transform(s.receivers.topRows(2), t.receivers.topRows(2));
  Errors e;
  e.receivers = ((map.rotation * s.receivers.topRows(2)).colwise() + map.translation - t.receivers.topRows(2))
                    .colwise().norm().maxCoeff();
  for (Eigen::Index j = 0; j < t.senders.cols(); ++j) {
    const Eigen::Vector2d xy = map.rotation * s.senders.col(j).head(2) + map.translation;
    const double dz = std::abs(s.senders(2, j)) - std::abs(t.senders(2, j));
    e.senders = std::max(e.senders, std::hypot((xy - Eigen::Vector2d(t.senders.col(j).head(2))).norm(), dz));
  }
  e.offsets = (s.offsets - t.offsets).cwiseAbs().maxCoeff();
  return e;
}

using Solver = std::function<int(const Eigen::MatrixXd&, std::vector<MinimalSolution>*, std::string*)>;

struct Case {
  const char* name;
  int receivers, senders;
  Solver solver;
};

class LinearizedOffsetCases : public ::testing::TestWithParam<Case> {};

TEST_P(LinearizedOffsetCases, RecoverRandomInstances) {
  const Case& c = GetParam();
  sim::Random random(static_cast<std::uint64_t>(10 * c.receivers + c.senders));
  double worst = 0;
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Truth truth = plane_and_space(random, c.receivers, c.senders);
    std::vector<MinimalSolution> solutions;
    std::string reason;
    const int count = c.solver(truth.measurements(), &solutions, &reason);
    ASSERT_EQ(count, static_cast<int>(solutions.size()));
    // The table's count for these cases, by the linearized constraints: exactly one solution.
    ASSERT_EQ(count, 1) << "trial " << trial << ": " << reason;
    ++solved;
    EXPECT_LT(solutions[0].max_residual, 1e-8);
    const Errors e = errors_of(solutions[0], truth);
    worst = std::max({worst, e.receivers, e.senders, e.offsets});
    // The gauge.
    EXPECT_LT(solutions[0].receivers.col(0).norm(), 1e-12);
    EXPECT_LT(std::abs(solutions[0].receivers(1, 1)), 1e-12);
    EXPECT_GE(solutions[0].receivers(0, 1), 0);
    EXPECT_EQ(solutions[0].receivers.row(2).norm(), 0);
  }
  std::printf("%s: %d of 200 solved, worst error %.3g\n", c.name, solved, worst);
  EXPECT_LT(worst, 1e-6);
}

TEST_P(LinearizedOffsetCases, SendersInTheReceiversPlane) {
  const Case& c = GetParam();
  sim::Random random(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Truth truth = plane_and_space(random, c.receivers, c.senders, true);
    std::vector<MinimalSolution> solutions;
    std::string reason;
    ASSERT_EQ(c.solver(truth.measurements(), &solutions, &reason), 1) << reason;
    const Errors e = errors_of(solutions[0], truth);
    EXPECT_LT(std::max({e.receivers, e.senders, e.offsets}), 1e-5);
  }
}

// Degenerate input: a clear reason, never a solution that does not reproduce the data.
TEST_P(LinearizedOffsetCases, DegenerateInputGivesAReasonNotGarbage) {
  const Case& c = GetParam();
  sim::Random random(8);
  Truth collinear = plane_and_space(random, c.receivers, c.senders);
  for (int i = 0; i < c.receivers; ++i) collinear.receivers.col(i) << 0.1 * i, 0.05 * i, 0;
  Truth repeated = plane_and_space(random, c.receivers, c.senders);
  repeated.receivers.col(2) = repeated.receivers.col(1);
  Truth one_sender_twice = plane_and_space(random, c.receivers, c.senders);
  one_sender_twice.senders.col(1) = one_sender_twice.senders.col(0);
  for (const Truth* t : {&collinear, &repeated, &one_sender_twice}) {
    const Eigen::MatrixXd f = t->measurements();
    std::vector<MinimalSolution> solutions;
    std::string reason;
    const int count = c.solver(f, &solutions, &reason);
    if (count == 0) {
      EXPECT_FALSE(reason.empty());
    }
    for (const MinimalSolution& s : solutions) EXPECT_LT(s.max_residual, 1e-6);
  }
  std::vector<MinimalSolution> solutions;
  std::string reason;
  EXPECT_EQ(c.solver(Eigen::MatrixXd::Ones(c.receivers, c.senders + 1), &solutions, &reason), 0);
  EXPECT_NE(reason.find("expected"), std::string::npos) << reason;
  Eigen::MatrixXd nan = Eigen::MatrixXd::Ones(c.receivers, c.senders);
  nan(1, 1) = std::nan("");
  EXPECT_EQ(c.solver(nan, &solutions, &reason), 0);
  EXPECT_NE(reason.find("finite"), std::string::npos) << reason;
}

std::string case_name(const ::testing::TestParamInfo<Case>& param) {
  return std::to_string(param.param.receivers) + "r" + std::to_string(param.param.senders) + "s";
}

INSTANTIATE_TEST_SUITE_P(
    PlaneReceiversSpaceSenders, LinearizedOffsetCases,
    ::testing::Values(Case{"tdoa_plane_receivers_space_senders_7r4s", 7, 4, tdoa_plane_receivers_space_senders_7r4s},
                      Case{"tdoa_plane_receivers_space_senders_6r5s", 6, 5, tdoa_plane_receivers_space_senders_6r5s}),
    case_name);

// The rank constraints vanish at the true offsets, and their count is the paper's N_c.
// Receivers in the unit square, senders on its x-axis edge (all in one plane, the receivers on
// one side of the senders' line, so the solution is unique).
Truth plane_and_line(sim::Random& random, int k, int n) {
  Truth t = plane_and_space(random, k, n);
  t.senders.bottomRows(2).setZero();
  return t;
}

class PlaneReceiversLineSenders : public ::testing::TestWithParam<Case> {};

TEST_P(PlaneReceiversLineSenders, RecoverRandomInstances) {
  const Case& c = GetParam();
  sim::Random random(static_cast<std::uint64_t>(10 * c.receivers + c.senders));
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Truth truth = plane_and_line(random, c.receivers, c.senders);
    std::vector<MinimalSolution> solutions;
    std::string reason;
    const int count = c.solver(truth.measurements(), &solutions, &reason);
    ASSERT_GE(count, 1) << "trial " << trial << ": " << reason;
    // The first is the truth; any other also reproduces the data.
    for (const MinimalSolution& other : solutions) EXPECT_LT(other.max_residual, 1e-8);
    const MinimalSolution& s = solutions[0];
    EXPECT_LT(s.max_residual, 1e-8);
    // Senders on the x-axis, receivers at y >= 0, receiver 1 at x = 0.
    EXPECT_LT(s.senders.bottomRows(2).norm(), 1e-12);
    EXPECT_GE(s.receivers.row(1).minCoeff(), 0);
    EXPECT_LT(std::abs(s.receivers(0, 0)), 1e-12);
    const int k = c.receivers, n = c.senders;
    Eigen::MatrixXd estimate(2, k + n), expected(2, k + n);
    estimate.leftCols(k) = s.receivers.topRows(2);
    estimate.rightCols(n) = s.senders.topRows(2);
    expected.leftCols(k) = truth.receivers.topRows(2);
    expected.rightCols(n) = truth.senders.topRows(2);
    const RigidTransform map = best_rigid_transform(estimate, expected);
    const double error = ((map.rotation * estimate).colwise() + map.translation - expected).colwise().norm().maxCoeff();
    worst = std::max({worst, error, (s.offsets - truth.offsets).cwiseAbs().maxCoeff()});
  }
  std::printf("%s: worst error %.3g\n", c.name, worst);
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PlaneReceiversLineSenders,
    ::testing::Values(Case{"tdoa_plane_receivers_line_senders_5r3s", 5, 3, tdoa_plane_receivers_line_senders_5r3s},
                      Case{"tdoa_plane_receivers_line_senders_4r4s", 4, 4, tdoa_plane_receivers_line_senders_4r4s}),
    case_name);

// (9,3): 75 complex solutions from a large template; the truth is among the returned ones.
TEST(PlaneReceiversSpaceSenders, NineByThreeReturnsTheTruthAmongItsSolutions) {
  sim::Random random(93);
  double worst = 0;
  int total = 0, accurate = 0;
  const int trials = 12;  // about a second each
  for (int trial = 0; trial < trials; ++trial) {
    Truth truth;
    do {
      truth = plane_and_space(random, 9, 3);
    } while (closest_pair(truth.receivers) < 0.05 || closest_pair(truth.senders) < 0.05);  // not degenerate
    std::vector<MinimalSolution> solutions;
    std::string reason;
    const int count = tdoa_plane_receivers_space_senders_9r3s(truth.measurements(), &solutions, &reason);
    ASSERT_GE(count, 1) << "trial " << trial << ": " << reason;
    total += count;
    double best = std::numeric_limits<double>::infinity();
    for (const MinimalSolution& s : solutions) {
      EXPECT_LT(s.max_residual, 1e-6);
      EXPECT_LT(s.receivers.col(0).norm(), 1e-12);
      EXPECT_LT(std::abs(s.receivers(1, 1)), 1e-12);
      EXPECT_EQ(s.receivers.row(2).norm(), 0);
      EXPECT_GE(s.senders.row(2).minCoeff(), 0);
      const Errors e = errors_of(s, truth);
      best = std::min(best, std::max({e.receivers, e.senders, e.offsets}));
    }
    if (best < 1e-6) ++accurate;
    worst = std::max(worst, best);
  }
  std::printf("tdoa_plane_receivers_space_senders_9r3s: worst error %.3g, %d of %d within 1e-6, %.2f real solutions on average\n",
              worst, accurate, trials, static_cast<double>(total) / trials);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GE(accurate, trials - 1);
}

// (3,5): several real solutions reproduce the data; the truth is among them.
TEST(PlaneReceiversLineSenders, ThreeByFiveReturnsTheTruthAmongItsSolutions) {
  sim::Random random(35);
  double worst = 0;
  int total = 0, accurate = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Truth truth;
    do {
      truth = plane_and_line(random, 3, 5);
    } while (closest_pair(truth.receivers) < 0.05 || closest_pair(truth.senders) < 0.05);  // not degenerate
    std::vector<MinimalSolution> solutions;
    std::string reason;
    const int count = tdoa_plane_receivers_line_senders_3r5s(truth.measurements(), &solutions, &reason);
    ASSERT_GE(count, 1) << "trial " << trial << ": " << reason;
    ASSERT_LE(count, 13);
    total += count;
    double best = std::numeric_limits<double>::infinity();
    for (const MinimalSolution& s : solutions) {
      EXPECT_LT(s.max_residual, 1e-6);
      // Senders on the x-axis, receivers at y >= 0, receiver 1 at x = 0.
      EXPECT_LT(s.senders.bottomRows(2).norm(), 1e-12);
      EXPECT_GE(s.receivers.row(1).minCoeff(), 0);
      EXPECT_LT(std::abs(s.receivers(0, 0)), 1e-12);
      Eigen::MatrixXd estimate(2, 8), expected(2, 8);
      estimate.leftCols(3) = s.receivers.topRows(2);
      estimate.rightCols(5) = s.senders.topRows(2);
      expected.leftCols(3) = truth.receivers.topRows(2);
      expected.rightCols(5) = truth.senders.topRows(2);
      const RigidTransform map = best_rigid_transform(estimate, expected);
      best = std::min(best, std::max(((map.rotation * estimate).colwise() + map.translation - expected).colwise().norm().maxCoeff(),
                                     (s.offsets - truth.offsets).cwiseAbs().maxCoeff()));
    }
    if (best < 1e-6) ++accurate;
    worst = std::max(worst, best);
  }
  std::printf("tdoa_plane_receivers_line_senders_3r5s: worst error %.3g, %d of 100 within 1e-6, %.2f real solutions on average\n",
              worst, accurate, total / 100.0);
  EXPECT_LT(worst, 1e-3);
  EXPECT_GE(accurate, 95);
}

// Receivers in the unit cube (or square), senders in the unit square z = 0.
Truth space_and_plane(sim::Random& random, int k, int n, bool receivers_in_plane) {
  Truth t = plane_and_space(random, n, k);  // swap the roles, then swap back
  Truth out;
  out.receivers = t.senders;
  out.senders = t.receivers;
  if (receivers_in_plane) out.receivers.row(2).setZero();
  out.offsets.resize(n);
  for (int j = 0; j < n; ++j) out.offsets(j) = random.uniform(-1, 1);
  return out;
}

TEST(SpaceReceiversPlaneSenders, FiveBySixReturnsTheTruthAmongItsSolutions) {
  for (const bool planar : {false, true}) {
    sim::Random random(planar ? 56 : 65);
    double worst = 0;
    int total = 0;
    for (int trial = 0; trial < 100; ++trial) {
      const Truth truth = space_and_plane(random, 5, 6, planar);
      std::vector<MinimalSolution> solutions;
      std::string reason;
      const int count = tdoa_space_receivers_plane_senders_5r6s(truth.measurements(), &solutions, &reason);
      ASSERT_GE(count, 1) << "trial " << trial << ": " << reason;
      ASSERT_LE(count, 5);  // the table's count, over the complex numbers
      total += count;
      // Every returned solution reproduces the data; one of them is the truth (up to the gauge
      // and each receiver's side of the senders' plane, all on one side here).
      double best = std::numeric_limits<double>::infinity();
      for (const MinimalSolution& s : solutions) {
        EXPECT_LT(s.max_residual, 1e-8);
        EXPECT_LT(s.senders.row(2).norm(), 1e-12);
        EXPECT_GE(s.receivers.row(2).minCoeff(), 0);
        Eigen::MatrixXd estimate(3, 11), expected(3, 11);
        estimate.leftCols(5) = s.receivers;
        // All in one plane, the heights are square roots of rounding errors (about 1e-5): a
        // planar instance (dim 2) drops them, and so does the comparison.
        if (planar) estimate.block(2, 0, 1, 5).setZero();
        estimate.rightCols(6) = s.senders;
        expected.leftCols(5) = truth.receivers;
        expected.rightCols(6) = truth.senders;
        const RigidTransform map = best_rigid_transform(estimate, expected);
        best = std::min(best, ((map.rotation * estimate).colwise() + map.translation - expected).colwise().norm().maxCoeff() +
                                  (s.offsets - truth.offsets).cwiseAbs().maxCoeff());
      }
      worst = std::max(worst, best);
    }
    std::printf("tdoa_space_receivers_plane_senders_5r6s%s: worst error %.3g, %.2f real solutions on average\n",
                planar ? " (all in one plane)" : "", worst, total / 100.0);
    EXPECT_LT(worst, 1e-6);
  }
}

// The smallest distance between two columns: near-coincident sensors make an instance
// ill-conditioned (two senders 6e-4 apart cost a (5,2) instance 8e-3 of accuracy).
double closest_pair(const Eigen::MatrixXd& points) {
  double closest = std::numeric_limits<double>::infinity();
  for (Eigen::Index a = 0; a < points.cols(); ++a) {
    for (Eigen::Index b = a + 1; b < points.cols(); ++b) closest = std::min(closest, (points.col(a) - points.col(b)).norm());
  }
  return closest;
}

// Receivers on the x-axis of the unit square, senders in the square: the distance equations.
struct LineCase {
  const char* name;
  int receivers, senders, complex_solutions;
  Solver solver;
};

class LineReceiversPlaneSenders : public ::testing::TestWithParam<LineCase> {};

TEST_P(LineReceiversPlaneSenders, ReturnTheTruthAmongTheirSolutions) {
  const LineCase& c = GetParam();
  const int k = c.receivers, n = c.senders;
  sim::Random random(static_cast<std::uint64_t>(40 + 10 * k + n));
  double worst = 0;
  int total = 0, accurate = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Truth truth;
    do {
      truth = plane_and_line(random, n, k);       // n "receivers" in the square, k on the x-axis
      std::swap(truth.receivers, truth.senders);  // now k receivers on the line, n senders in the plane
    } while (closest_pair(truth.receivers) < 0.05 || closest_pair(truth.senders) < 0.05);  // not degenerate
    truth.offsets.resize(n);
    for (int j = 0; j < n; ++j) truth.offsets(j) = random.uniform(-1, 1);
    std::vector<MinimalSolution> solutions;
    std::string reason;
    const int count = c.solver(truth.measurements(), &solutions, &reason);
    ASSERT_GE(count, 1) << c.name << " trial " << trial << ": " << reason;
    ASSERT_LE(count, c.complex_solutions);
    total += count;
    double best = std::numeric_limits<double>::infinity();
    for (const MinimalSolution& s : solutions) {
      EXPECT_LT(s.max_residual, 1e-6);
      EXPECT_LT(s.receivers.bottomRows(2).norm(), 1e-12);
      EXPECT_GE(s.senders.row(1).minCoeff(), 0);
      Eigen::MatrixXd estimate(2, k + n), expected(2, k + n);
      estimate.leftCols(k) = s.receivers.topRows(2);
      estimate.rightCols(n) = s.senders.topRows(2);
      expected.leftCols(k) = truth.receivers.topRows(2);
      expected.rightCols(n) = truth.senders.topRows(2);
      const RigidTransform map = best_rigid_transform(estimate, expected);
      best = std::min(best, ((map.rotation * estimate).colwise() + map.translation - expected).colwise().norm().maxCoeff());
    }
    if (best < 1e-6) ++accurate;
    worst = std::max(worst, best);
  }
  std::printf("%s: worst error %.3g, %d of 100 within 1e-6, %.2f real solutions on average\n", c.name, worst, accurate,
              total / 100.0);
  // Distance equations of degree 4 in a Macaulay null space: now and then an instance loses
  // digits (error 3e-4 at residual 1e-10 for one (5,2) instance in 100), never the solution.
  EXPECT_LT(worst, 1e-3);
  EXPECT_GE(accurate, 95);
}

INSTANTIATE_TEST_SUITE_P(
    DistanceEquations, LineReceiversPlaneSenders,
    ::testing::Values(LineCase{"tdoa_line_receivers_plane_senders_4r3s", 4, 3, 6, tdoa_line_receivers_plane_senders_4r3s},
                      LineCase{"tdoa_line_receivers_plane_senders_5r2s", 5, 2, 9, tdoa_line_receivers_plane_senders_5r2s}),
    [](const ::testing::TestParamInfo<LineCase>& param) {
      return std::to_string(param.param.receivers) + "r" + std::to_string(param.param.senders) + "s";
    });

// How many solutions the linearized rank constraints have over the complex numbers, against
// the paper's table: equal for (7,4), (5,3) and (5,6); the paper's (6,5) solver uses a minimal
// subset of the constraints (10 solutions) where all of them give one; for (4,4) all 9
// constraints leave a two-dimensional null space, so at most 2 (the paper: 5).
TEST(RankConstraints, SolutionCountsAgainstTheTable) {
  struct Expected {
    int receivers, senders, receiver_dim, sender_dim, count;
  };
  for (const Expected& e : {Expected{7, 4, 2, 3, 1}, Expected{6, 5, 2, 3, 1}, Expected{5, 3, 2, 1, 1},
                            Expected{4, 4, 2, 1, 2}, Expected{5, 6, 3, 2, 5}}) {
    sim::Random random(static_cast<std::uint64_t>(100 * e.receivers + e.senders));
    for (int trial = 0; trial < 10; ++trial) {
      Truth t;
      t.receivers = Eigen::MatrixXd::Zero(3, e.receivers);
      t.senders = Eigen::MatrixXd::Zero(3, e.senders);
      t.offsets.resize(e.senders);
      for (int i = 0; i < e.receivers; ++i) t.receivers.col(i).head(e.receiver_dim) = random.in_box(Eigen::VectorXd::Ones(e.receiver_dim));
      for (int j = 0; j < e.senders; ++j) {
        t.senders.col(j).head(e.sender_dim) = random.in_box(Eigen::VectorXd::Ones(e.sender_dim));
        t.offsets(j) = random.uniform(-1, 1);
      }
      const Eigen::MatrixXd f = t.measurements();
      const auto result = minimal::solve_offsets_linearized(
          minimal::rank_constraints(f / f.maxCoeff(), std::min(e.receiver_dim, e.sender_dim)), e.senders);
      EXPECT_EQ(result.null_dimension, e.count) << e.receivers << " x " << e.senders;
      EXPECT_EQ(result.complex_solutions, e.count) << e.receivers << " x " << e.senders << ": " << result.reason;
      // The truth is among the real ones.
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::VectorXd& o : result.solutions) best = std::min(best, (o - t.offsets / f.maxCoeff()).norm());
      EXPECT_LT(best, 1e-8) << e.receivers << " x " << e.senders;
    }
  }
}

// The cases solved with the distance equations, against the counts of a Groebner basis over a
// prime field (docs/minimal/count_solutions.py): (4,3) 6 (the paper: 6), (5,2) 9 (10), (3,5) 13
// in its (o_0, mu) chart (16), (9,3) 75 (75). Each action matrix finds that many complex roots
// that refine (Newton) to different roots of the system, the truth among them.
double relative_residual(const std::vector<minimal::OffsetPolynomial>& system, const Eigen::VectorXcd& root) {
  double worst = 0;
  for (const minimal::OffsetPolynomial& p : system) {
    std::complex<double> value = 0;
    double size = 0;
    for (const auto& [e, c] : p.terms()) {
      std::complex<double> term = c;
      for (std::size_t v = 0; v < e.size(); ++v) term *= std::pow(root(static_cast<Eigen::Index>(v)), e[v]);
      value += term;
      size += std::abs(term);
    }
    worst = std::max(worst, std::abs(value) / std::max(size, 1e-300));
  }
  return worst;
}

// Gauss-Newton over the complex numbers: an approximate root of a template converges to a
// root of the system in a few steps; a spurious eigenvalue would not.
Eigen::VectorXcd refine_root(const std::vector<minimal::OffsetPolynomial>& system, Eigen::VectorXcd root) {
  const Eigen::Index variables = root.size();
  for (int iteration = 0; iteration < 40; ++iteration) {
    Eigen::VectorXcd value = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(system.size()));
    Eigen::MatrixXcd jacobian = Eigen::MatrixXcd::Zero(static_cast<Eigen::Index>(system.size()), variables);
    for (std::size_t r = 0; r < system.size(); ++r) {
      const auto row = static_cast<Eigen::Index>(r);
      double size = 0;
      for (const auto& [e, c] : system[r].terms()) size += std::abs(c);
      for (const auto& [e, c] : system[r].terms()) {
        std::complex<double> term = c / size;
        for (Eigen::Index v = 0; v < variables; ++v) term *= std::pow(root(v), e[static_cast<std::size_t>(v)]);
        value(row) += term;
        for (Eigen::Index v = 0; v < variables; ++v) {
          const int power = e[static_cast<std::size_t>(v)];
          if (power == 0) continue;
          std::complex<double> derivative = c / size * static_cast<double>(power);
          for (Eigen::Index w = 0; w < variables; ++w) {
            derivative *= std::pow(root(w), e[static_cast<std::size_t>(w)] - (w == v ? 1 : 0));
          }
          jacobian(row, v) += derivative;
        }
      }
    }
    root -= jacobian.colPivHouseholderQr().solve(value);
  }
  return root;
}

// `distinct`: how many of them must refine to different roots.
void expect_roots(const char* name, const std::vector<minimal::OffsetPolynomial>& system, int variables,
                  const minimal::ActionMatrixOptions& options, const Eigen::VectorXd& truth, int distinct) {
  const minimal::ActionMatrixRoots roots = minimal::solve_by_action_matrix(system, variables, options);
  ASSERT_EQ(static_cast<int>(roots.all.size()), options.solutions) << name << ": " << roots.reason;
  std::vector<Eigen::VectorXcd> refined;
  double nearest = std::numeric_limits<double>::infinity(), moved = 0;
  for (std::size_t a = 0; a < roots.all.size(); ++a) {
    refined.push_back(refine_root(system, roots.all[a]));
    EXPECT_LT(relative_residual(system, refined.back()), 1e-10) << name << " root " << a;
    moved = std::max(moved, (refined.back() - roots.all[a]).norm() / std::max(1.0, refined.back().norm()));
    nearest = std::min(nearest, (roots.all[a] - truth.cast<std::complex<double>>()).norm());
  }
  int different = 0;
  for (std::size_t a = 0; a < refined.size(); ++a) {
    bool repeated = false;
    for (std::size_t b = 0; b < a; ++b) repeated = repeated || (refined[a] - refined[b]).norm() < 1e-6 * std::max(1.0, refined[a].norm());
    if (!repeated) ++different;
  }
  std::printf("%s: %zu eigenvalues, refined to %d different roots of the system (moved by up to %.1e), the truth within %.1e\n",
              name, refined.size(), different, moved, nearest);
  EXPECT_LT(nearest, 1e-4) << name;
  EXPECT_GE(different, distinct) << name;
}

Truth line_and_plane(sim::Random& random, int k, int n) {
  Truth t;
  t.receivers = Eigen::MatrixXd::Zero(3, k);
  t.senders = Eigen::MatrixXd::Zero(3, n);
  t.offsets.resize(n);
  for (int i = 0; i < k; ++i) t.receivers(0, i) = random.uniform(0, 1);
  for (int j = 0; j < n; ++j) {
    t.senders(0, j) = random.uniform(0, 1);
    t.senders(1, j) = random.uniform(0, 1);
    t.offsets(j) = random.uniform(-1, 1);
  }
  return t;
}

TEST(DistanceConstraints, SolutionCountsAgainstTheTable) {
  sim::Random random(2024);
  for (int trial = 0; trial < 3; ++trial) {
    {  // (4,3): action matrix
      const Truth t = line_and_plane(random, 4, 3);
      const double scale = t.measurements().maxCoeff();
      const Eigen::MatrixXd f = t.measurements() / scale;
      expect_roots("4r3s", minimal::system_4r3s(f), 3, minimal::template_4r3s(), t.offsets / scale, 6);
    }
    {  // (5,2): the Macaulay null space is exactly 9-dimensional (no solution at infinity)
      const Truth t = line_and_plane(random, 5, 2);
      const double scale = t.measurements().maxCoeff();
      const Eigen::MatrixXd f = t.measurements() / scale;
      for (const int degree : {6, 8}) {
        const auto result = minimal::solve_offsets_linearized(minimal::macaulay_expand(minimal::distance_constraints(f, 1, true), degree), 2);
        EXPECT_EQ(result.null_dimension, 9) << "degree " << degree;
        double best = std::numeric_limits<double>::infinity();
        for (const Eigen::VectorXd& o : result.solutions) best = std::min(best, (o - t.offsets / scale).norm());
        EXPECT_LT(best, 1e-4) << result.reason;
      }
    }
    {  // (3,5): the (o_0, mu) chart
      Truth t = plane_and_line(random, 3, 5);
      const double scale = t.measurements().maxCoeff();
      const Eigen::MatrixXd f = t.measurements() / scale;
      const Eigen::VectorXd offsets = t.offsets / scale;
      // mu = F^_q1 / F^_p1 at the truth; the chart where |mu| <= 1.
      const auto entry = [&](int i) {
        return f(i, 1) * f(i, 1) - f(0, 1) * f(0, 1) - f(i, 0) * f(i, 0) + f(0, 0) * f(0, 0) -
               2 * offsets(1) * (f(i, 1) - f(0, 1)) + 2 * offsets(0) * (f(i, 0) - f(0, 0));
      };
      const bool first = std::abs(entry(2)) <= std::abs(entry(1));
      const minimal::ProportionalRowsChart chart = minimal::proportional_rows_chart(f, first ? 1 : 2, first ? 2 : 1);
      ASSERT_TRUE(chart.ok);
      const double mu = first ? entry(2) / entry(1) : entry(1) / entry(2);
      expect_roots("3r5s", chart.constraints, 2, minimal::template_3r5s(), Eigen::Vector2d(offsets(0), mu), 13);
    }
  }
  {  // (9,3): one instance (half a second)
    const Truth t = plane_and_space(random, 9, 3);
    const double scale = t.measurements().maxCoeff();
    // The template is large and some of its 75 eigenvalues are poor: on random instances 53 to
    // 74 of them refine to different roots (63 here), while a Groebner basis over a prime field
    // has exactly 75 distinct ones (a squarefree characteristic polynomial). The physical root
    // is among the good ones (the solver's test).
    expect_roots("9r3s", minimal::distance_constraints(t.measurements() / scale, 2, true), 3, minimal::template_9r3s(), t.offsets / scale, 55);
  }
}

// Every implemented case on degenerate layouts (everything on one line, two receivers at one
// place, two senders at one place): no solution with a reason, or solutions that reproduce the
// data, never garbage.
TEST(MinimalCases, DegenerateLayoutsNeverGiveGarbage) {
  sim::Random random(99);
  for (const MinimalCase& c : minimal_cases()) {
    if (!c.solver) continue;
    for (int layout = 0; layout < 3; ++layout) {
      Truth t = plane_and_space(random, c.receivers, c.senders);
      if (layout == 0) {
        for (int i = 0; i < c.receivers; ++i) t.receivers.col(i) << 0.1 * i, 0.05 * i, 0;
        for (int j = 0; j < c.senders; ++j) t.senders.col(j) << 0.3 * j - 0.2, 0.15 * j - 0.1, 0;
      } else if (layout == 1) {
        t.receivers.col(2) = t.receivers.col(1);
      } else {
        t.senders.col(1) = t.senders.col(0);
      }
      std::vector<MinimalSolution> solutions;
      std::string reason;
      const int count = c.solver(t.measurements(), &solutions, &reason);
      EXPECT_EQ(count, static_cast<int>(solutions.size()));
      if (count == 0) {
        EXPECT_FALSE(reason.empty()) << c.name << " layout " << layout;
      }
      for (const MinimalSolution& s : solutions) {
        EXPECT_LT(s.max_residual, 1e-6 * t.measurements().cwiseAbs().maxCoeff()) << c.name << " layout " << layout;
        EXPECT_TRUE(s.receivers.allFinite() && s.senders.allFinite() && s.offsets.allFinite());
      }
    }
  }
}

// The case table: names unique, dimensions differ by at most one, and every implemented case is
// found from its own dimensions and sizes.
TEST(MinimalCases, TableIsConsistent) {
  std::set<std::string> names;
  for (const MinimalCase& c : minimal_cases()) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name;
    EXPECT_LE(std::abs(c.receiver_dim - c.sender_dim), 1) << c.name;
    EXPECT_EQ(find_minimal_case(c.name), &c);
    EXPECT_EQ(find_minimal_case(c.receiver_dim, c.sender_dim, c.receivers, c.senders), &c) << c.name;
    EXPECT_FALSE(c.note.empty());
  }
  EXPECT_EQ(find_minimal_case("p3p"), nullptr);
}

TEST(MinimalCases, SolveMinimalOnTheBundledExample) {
  const Instance instance = read_instance(std::string(TDOA_DATA_DIR) + "/plane-receivers.csv");
  const Configuration truth = read_truth(std::string(TDOA_DATA_DIR) + "/plane-receivers.truth.json");
  const MinimalCase* c = find_minimal_case(2, 3, 7, 4);
  ASSERT_NE(c, nullptr);
  const Result result = solve_minimal(instance, *c, *instance.eps);
  ASSERT_EQ(result.status, "SOLVED") << result.message;
  ASSERT_EQ(result.solutions.size(), 1u);
  EXPECT_TRUE(result.solutions[0].verified);
  EXPECT_LT(compare_configurations(result.solutions[0].configuration, truth).receiver_max, 1e-9);
  // Gauge frame: receiver 1 at the origin, receiver 2 on the x-axis.
  EXPECT_LT(result.solutions[0].configuration.receivers.col(0).norm(), 1e-15);
  EXPECT_THROW(solve_minimal(instance, *find_minimal_case(2, 3, 6, 5), 1e-9), std::invalid_argument);
  EXPECT_THROW(solve_minimal(instance, *find_minimal_case(2, 3, 9, 3), 1e-9), std::invalid_argument);
}

TEST(RankConstraints, VanishAtTheTruth) {
  sim::Random random(9);
  const Truth t = plane_and_space(random, 7, 4);
  const auto constraints = minimal::rank_constraints(t.measurements(), 2);
  EXPECT_EQ(constraints.size(), 20u);  // C(6, 3) C(3, 3)
  for (const auto& p : constraints) {
    EXPECT_EQ(p.degree(), 3);
    EXPECT_LT(std::abs(p.evaluate(t.offsets)), 1e-10);
  }
  Eigen::VectorXd wrong = t.offsets;
  wrong(2) += 0.1;
  double largest = 0;
  for (const auto& p : constraints) largest = std::max(largest, std::abs(p.evaluate(wrong)));
  EXPECT_GT(largest, 1e-4);
}

}  // namespace
}  // namespace tdoa
