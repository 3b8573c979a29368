// The distance equations of Ask, Kuang & Astrom (section 4.2, eqs. (6)-(7)) as polynomials in the
// offsets, and the Macaulay expansion that lets the null-space solver handle the systems they
// form with the rank constraints.
#pragma once

#include "minimal/offset_polynomial.h"

#include <Eigen/Core>

#include <vector>

namespace tdoa::minimal {

// One set spans `low` dimensions (1 or 2), the other low + 1; f is k x n (receivers x senders,
// unit-scaled). Say the receivers are the lower set. The first `low` columns of the compacted
// matrix F^(o) (affine in the offsets) give r~_i(o) with r_i = L r~_i (receiver 0 at the origin)
// for one unknown invertible L, and sender 0's distances give
//   d_i0^2 - d_00^2 = r~_i^T H r~_i - 2 b^T r~_i,   H = L^T L, b = L^T s_0,   i = 1..k-1,
// linear in the low (low + 3) / 2 unknowns of H and b. So the matrix W(o) with rows
// (the monomials of r~_i^T H r~_i, -2 r~_i, -(d_i0^2 - d_00^2)) has a null vector and all its
// maximal minors vanish. With d = f - o, d_i0^2 - d_00^2 is affine in o_0 here; when the senders
// are the lower set the roles swap (rows of F^, receiver 0's distances d_0j^2 - d_00^2, which are
// quadratic in o_0 and o_j). Degree of a minor: 2 low (low + 1) / 2 + low + (1 or 2).
// `first_axis` picks which columns (rows) of F^ serve as r~: columns first_axis.. first_axis +
// low - 1. Each choice has its own spurious solutions, where those columns vanish (W then loses
// rank whatever the data): with several choices together only the true ones are common.
std::vector<OffsetPolynomial> distance_constraints(const Eigen::MatrixXd& f, int low, bool receivers_lower,
                                                  int first_axis = 0);

// Every maximal (columns x columns) minor of a tall matrix of polynomials, each row subset in
// increasing order; expanded along the columns with the sub-minors shared between minors.
std::vector<OffsetPolynomial> maximal_minors(const std::vector<std::vector<OffsetPolynomial>>& matrix);

// Every constraint multiplied by every monomial that keeps its degree at most `degree`.
std::vector<OffsetPolynomial> macaulay_expand(const std::vector<OffsetPolynomial>& constraints, int degree);

}  // namespace tdoa::minimal
