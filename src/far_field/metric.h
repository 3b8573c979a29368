// The metric upgrade of a factorization D = Z~ N~: the linear map A with N = A N~ of unit
// columns. B = A^T A solves n~_j^T B n~_j = 1, which is linear in the dim (dim + 1) / 2 entries
// of the symmetric B (Kuang et al., Algorithm 1 steps 5-6 and section 2.3).
#pragma once

#include <Eigen/Core>

#include <optional>

namespace tdoa::far_field {

// Number of unknowns of a symmetric dim x dim matrix.
constexpr int symmetric_size(int dim) { return dim * (dim + 1) / 2; }

// One row per column n of `directions`: the coefficients of B's upper triangle (row-major, the
// off-diagonal ones doubled) in n^T B n.
Eigen::MatrixXd metric_constraints(const Eigen::MatrixXd& directions);
Eigen::MatrixXd symmetric_from_upper(const Eigen::VectorXd& upper, int dim);

struct MetricEstimate {
  bool unique = false;             // the constraints have full column rank
  Eigen::MatrixXd metric;          // B: the least-squares solution (when unique)
  Eigen::MatrixXd cone;            // not unique: Omega with n~^T Omega n~ = 0 (unit norm)
  double relative_singular = 0;    // smallest / largest singular value of the constraints
  double max_constraint_error = 0; // max_j |n~_j^T B n~_j - 1|
};

// Needs at least symmetric_size(dim) columns.
MetricEstimate estimate_metric(const Eigen::MatrixXd& directions, double cone_tolerance);

// Smallest over largest singular value (0 for a zero matrix): how far from rank deficient.
double inverse_condition(const Eigen::MatrixXd& matrix);

// A (upper triangular) with A^T A = B, when B is positive definite.
std::optional<Eigen::MatrixXd> factor_metric(const Eigen::MatrixXd& metric);

// A minimizing sum_j (|A n~_j|^2 - 1)^2 by Levenberg-Marquardt, started from A = I (the paper)
// and from the factor of the nearest positive definite B (eigenvalues clipped at 1e-3 of the
// largest): the best of the two fits and the two starts whose condition number is at most 1e3
// (A = I always is), so never worse than the paper's start.
Eigen::MatrixXd fit_metric_factor(const Eigen::MatrixXd& directions, const Eigen::MatrixXd& metric);

}  // namespace tdoa::far_field
