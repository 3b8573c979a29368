// Roots of a zero-dimensional polynomial system by an action matrix built from its Macaulay
// matrix (Byrod, Josephson & Astrom, "Fast and stable polynomial equation solving and its
// application to computer vision", IJCV 2009: elimination template with basis selection).
// Unlike the null space of the Macaulay matrix, this is not disturbed by solutions at infinity
// or large null spaces: only the low-degree monomials take part in the action.
#pragma once

#include "minimal/offset_polynomial.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace tdoa::minimal {

struct ActionMatrixOptions {
  int degree = 0;           // the constraints are multiplied by monomials up to this degree
  int basis_degree = 0;     // the permissible monomials (candidates for the basis): degree <= this
  int solutions = 0;        // the number of affine solutions of the system (the basis size)
  int action_variable = 0;  // multiplication by this variable gives the action matrix
};

struct ActionMatrixRoots {
  std::vector<Eigen::VectorXd> real;      // real roots, in the order of the eigenvalues
  std::vector<Eigen::VectorXcd> all;      // every affine root over the complex numbers
  int complex = 0;                    // roots found over the complex numbers (= solutions when it worked)
  std::string reason;                 // when it did not work
};

ActionMatrixRoots solve_by_action_matrix(const std::vector<OffsetPolynomial>& constraints, int variables,
                                         const ActionMatrixOptions& options);

}  // namespace tdoa::minimal
