// The offset systems and elimination templates of the cases solved by action matrices, in one
// place so that the solvers and the tests of their solution counts use the same ones.
#pragma once

#include "minimal/action_matrix.h"
#include "minimal/distance_constraints.h"
#include "minimal/rank_constraints.h"

#include <vector>

namespace tdoa::minimal {

inline ActionMatrixOptions template_options(int degree, int basis_degree, int solutions) {
  ActionMatrixOptions options;
  options.degree = degree;
  options.basis_degree = basis_degree;
  options.solutions = solutions;
  return options;
}

// (4,3), receivers on a line: 3 rank constraints and det W in the 3 offsets; 6 solutions.
inline std::vector<OffsetPolynomial> system_4r3s(const Eigen::MatrixXd& scaled) {
  std::vector<OffsetPolynomial> system = rank_constraints(scaled, 1);
  for (auto& p : distance_constraints(scaled, 1, true)) system.push_back(std::move(p));
  return system;
}
inline ActionMatrixOptions template_4r3s() { return template_options(6, 2, 6); }

// (3,5): the 4 distance equations in the (o_0, mu) chart; 13 solutions.
inline ActionMatrixOptions template_3r5s() { return template_options(14, 4, 13); }

// (9,3): the 28 distance equations in the 3 offsets; 75 solutions.
inline ActionMatrixOptions template_9r3s() { return template_options(14, 6, 75); }

}  // namespace tdoa::minimal
