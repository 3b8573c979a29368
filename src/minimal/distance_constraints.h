// The distance equations of Ask, Kuang & Astrom (section 4.2, eqs. (6)-(7)) as polynomials in the
// offsets, and the Macaulay expansion that lets the null-space solver handle the systems they
// form with the rank constraints.
#pragma once

#include "minimal/offset_polynomial.h"

#include <Eigen/Core>

#include <vector>

namespace tdoa::minimal {

// Receivers on a line (the lower set), senders spanning a plane. With r~_i(o) = F^_i1 (affine in
// the offsets), r_i = lambda r~_i for one unknown scale, and sender 0's distances give
// d_i0^2 - d_00^2 = H r~_i^2 - 2 b r~_i with H = lambda^2 and b = lambda p_0, i = 1..k-1: the
// matrix W(o) with rows (r~_i^2, -2 r~_i, -(d_i0^2 - d_00^2)) has the null vector (H, b, 1), so
// all its 3 x 3 minors vanish (degree 4 in the offsets).
std::vector<OffsetPolynomial> line_distance_constraints(const Eigen::MatrixXd& f);

// Every constraint multiplied by every monomial that keeps its degree at most `degree`.
std::vector<OffsetPolynomial> macaulay_expand(const std::vector<OffsetPolynomial>& constraints, int degree);

}  // namespace tdoa::minimal
