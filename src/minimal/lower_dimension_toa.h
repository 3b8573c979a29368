// The TOA step once the offsets are known (Ask, Kuang & Astrom, eqs. (6)-(7); Kuang et al.'s
// difference-in-dimension TOA): receivers spanning `low` dimensions, senders `low + 1` (or `low`).
#pragma once

#include <Eigen/Core>

#include <string>

namespace tdoa::minimal {

struct LowerDimensionToa {
  bool ok = false;
  std::string reason;               // when not ok
  Eigen::MatrixXd receivers;        // low x k, receiver 1 at the origin, receiver 2 on the +x axis
  Eigen::MatrixXd senders;          // (low + 1) x n: coordinates in the receivers' span, then the
                                    // distance from it (>= 0: its sign is not observable)
  double max_height_deficit = 0;    // the most negative h_j^2 clipped to 0, relative to d^2
};

// d: k x n distances |r_i - s_j|. The compacted matrix d^_ij = (d_ij^2 - d_0j^2) -
// (d_i0^2 - d_00^2) = -2 r_i . (p_j - p_0) (r_0 = 0, p_j the senders' coordinates in the
// receivers' span) is factored as U~^T V~ with r_i = A^T u~_i and p_j - p_0 = -A^-1 v~_j / 2;
// then d_i0^2 - d_00^2 = u~_i^T H u~_i - 2 u~_i^T b is linear in H = A A^T and b = A p_0, and a
// Cholesky factor of H gives A up to the rotation of the gauge. Needs k - 1 >= low (low + 3) / 2.
LowerDimensionToa solve_lower_dimension_toa(const Eigen::MatrixXd& d, int low);

}  // namespace tdoa::minimal
