// Refinement of a far-field solution: min sum_ij (D_ij - z_i . n_j - C_j)^2 subject to
// |n_j| = 1, with z_1 = 0 (Kuang et al., section 2.3, Problem 3). The offsets are free, which is
// the same as the paper's cost on data reduced by their least-squares values (the column means).
#pragma once

#include <tdoa/far_field.h>

#include <functional>
#include <vector>

namespace tdoa {

struct FarFieldRefineOptions {
  int max_iterations = 200;
  // Stop when an iteration changes the cost by less than this fraction of it.
  double tolerance = 1e-12;
  // Levenberg-Marquardt: damping of (J^T J + lambda diag(J^T J)) delta = -J^T r. With
  // adapt_lambda it is divided by 10 after a step that lowers the cost and multiplied by 10 (the
  // step rejected) after one that does not. Without, it stays fixed and every step is taken, as
  // the paper's Algorithm 3 (lambda = 1 throughout); the lowest-cost point is returned.
  double lambda = 1.0;
  bool adapt_lambda = true;
  // Called after every iteration (iteration 1, 2, ...) with the current solution; for studies
  // of convergence. Return false to stop.
  std::function<bool(int iteration, const FarFieldSolution& solution)> callback;

  std::string validate() const;  // empty when valid, else the reason
};

struct FarFieldRefineSummary {
  int iterations = 0;
  double initial_cost = 0;        // 1/2 sum of squared residuals, units of D squared
  double final_cost = 0;
  bool converged = false;         // the tolerance was met before max_iterations
  std::vector<double> cost_history;  // after each iteration
};

// (b) of the issue: Levenberg-Marquardt over positions, offsets and directions, the directions
// moved by the exponential map of the sphere (a rotation of n_j about an axis orthogonal to it,
// the paper's n exp(S) without the rotation about n itself, which does not move n). The normal
// equations are reduced to the positions by a Schur complement over the per-signal blocks.
FarFieldRefineSummary refine_far_field_lm(const Eigen::MatrixXd& distances, FarFieldSolution* solution,
                                          const FarFieldRefineOptions& options = {});

// (a) Alternating optimization: positions and offsets by linear least squares given the
// directions, then each direction by the global minimum of its constrained problem
// min |d_j - Z n|^2, |n| = 1 (the tangency of an ellipsoid and the unit sphere). The cost never
// increases.
FarFieldRefineSummary refine_far_field_alternating(const Eigen::MatrixXd& distances,
                                                   FarFieldSolution* solution,
                                                   const FarFieldRefineOptions& options = {});

// 1/2 sum_ij (D_ij - z_i . n_j - C_j)^2 with the least-squares offsets.
double far_field_cost(const Eigen::MatrixXd& distances, const Eigen::MatrixXd& positions,
                      const Eigen::MatrixXd& directions);

}  // namespace tdoa
