// The (o_0, mu) chart of the (3, 5) case (plane receivers, line senders): see
// plane_receivers_line_senders_3r5s.cc.
#pragma once

#include "minimal/offset_polynomial.h"

#include <Eigen/Core>

#include <vector>

namespace tdoa::minimal {

// The rows p and q (1 or 2) of the compacted matrix proportional, F^_qj = mu F^_pj.
struct ProportionalRowsChart {
  std::vector<OffsetPolynomial> constraints;  // the distance equations in (o_0, mu)
  Eigen::VectorXd a_p, c_p, a_q, c_q;         // F^ entries of senders 1..4 in rows p and q
  double b_p = 0, b_q = 0;
  bool ok = false;                            // false when some c_pj vanishes (degenerate)
};

// g: 3 x 5 unit-scaled measurements.
ProportionalRowsChart proportional_rows_chart(const Eigen::MatrixXd& g, int p, int q);

// The offsets o_0..o_4 from a root (o_0, mu) of a chart.
Eigen::VectorXd offsets_of(const ProportionalRowsChart& chart, const Eigen::Vector2d& root);

}  // namespace tdoa::minimal
