// The per-signal step of the alternating refinement: the unit direction n minimizing
// |d - Z n|^2, found globally.
#pragma once

#include <Eigen/Core>

namespace tdoa::far_field {

// argmin over |n| = 1 of |d - Z n|^2, Z: rows x dim. The level sets of the cost are ellipsoids
// centred at the unconstrained minimum; the optimum is where one touches the unit sphere. With
// G = Z^T Z = Q diag(g_1 <= ... ) Q^T and h = Q^T Z^T d, the tangency points are
// n = (G - mu I)^-1 Z^T d with sum_i h_i^2 / (g_i - mu)^2 = 1 (clearing denominators: a
// polynomial of degree 2 dim in mu). The global minimum is the root with mu <= g_1, unique, found
// by safeguarded Newton; when h_1 = 0 and that root does not exist (the "hard case"), n has a
// free component along q_1.
Eigen::VectorXd fit_unit_direction(const Eigen::MatrixXd& positions, const Eigen::VectorXd& distances);

}  // namespace tdoa::far_field
