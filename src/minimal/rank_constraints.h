// The rank constraints on the offsets (Ask, Kuang & Astrom, section 4.1). With
// f_ij = |r_i - s_j| + o_j (receiver i, sender j) and g_ij = f_ij^2 - 2 f_ij o_j
// = |r_i|^2 - 2 r_i . s_j + |s_j|^2 - o_j^2, the compacted matrix
// F^_ij = g_ij - g_0j - g_i0 + g_00 = -2 (r_i - r_0) . (s_j - s_0) (i, j >= 1) has rank at most
// the smaller of the two dimensions, while each entry is affine in the offsets o_0 and o_j.
#pragma once

#include "minimal/offset_polynomial.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace tdoa::minimal {

// F^ ((k-1) x (n-1)) as affine polynomials in the n offsets.
std::vector<std::vector<OffsetPolynomial>> compacted_measurements(const Eigen::MatrixXd& f);

// Every (rank + 1) x (rank + 1) minor of F^: polynomials of degree rank + 1 that vanish at the
// true offsets.
std::vector<OffsetPolynomial> rank_constraints(const Eigen::MatrixXd& f, int rank);

// Treats every monomial of the constraints as an unknown. Every solution's monomial vector lies
// in the null space of their coefficient matrix. A one-dimensional null space gives the offsets
// directly (the monomial 1 scaled to 1); in a two-dimensional one, v(t) = a + t b, the
// solutions are the t at which v(t) is consistent as monomials (v[o_v m] = v[o_v] v[m]): common
// roots of quadratics in t, so there are at most two, and all real ones are returned. Larger
// null spaces are solved as an eigenvalue problem (the null-space / Stetter method).
struct LinearizedOffsets {
  std::vector<Eigen::VectorXd> solutions;  // offsets, best fitting first
  int monomials = 0;
  int null_dimension = 0;     // numerically: singular values below tolerance * the largest
  int complex_solutions = 0;  // solutions over the complex numbers found in the null space
  double gap = 0;             // smallest nonzero / largest singular value (the margin)
  std::string reason;         // when there is no solution
};
// `expected_null`: the null space's dimension for exact generic data of the case (0: detect it
// with `tolerance`). With it, noisy data use the singular vectors closest to the null space,
// and a null space larger than expected (beyond `tolerance`) is reported as degenerate input.
LinearizedOffsets solve_offsets_linearized(const std::vector<OffsetPolynomial>& constraints, int variables,
                                           int expected_null = 0, double tolerance = 1e-10);

}  // namespace tdoa::minimal
