// Case (3, 5) of Ask, Kuang & Astrom: 3 receivers in a plane, 5 senders on a line.
//
// The compacted matrix F^ (2 x 4, entries F^_ij = a_ij + b_i o_0 + c_ij o_j) has rank 1: its two
// rows are proportional, F^_qj = mu F^_pj. With the reference row p that fixes, for each sender,
// s~_j = F^_pj = A_j(o_0) / (mu - kappa_j) (A_j affine, kappa_j = c_qj / c_pj) and o_j linearly, so
// the 6 rank constraints are solved in closed form in the two unknowns (o_0, mu). The distance
// equations (the 3 x 3 minors of W with rows (s~_j^2, -2 s~_j, -(d_0j^2 - d_00^2)), each row
// multiplied by (mu - kappa_j)^2) are then 4 polynomials of degree 8 in (o_0, mu), with 13
// solutions on random data (a Groebner basis over a prime field, docs/minimal/count_solutions.py,
// and the action matrix agree; the paper counts 16 for its formulation). They are solved by the
// action matrix of an elimination template (minimal/action_matrix.h).
//
// mu is the ratio of the receivers' offsets along the senders' line: a root with |mu| > 1 is
// badly scaled in this chart, so the system is solved with either row as the reference and each
// root taken from the chart where |mu| <= 1.
#include "minimal/case_templates.h"
#include "minimal/distance_constraints.h"
#include "minimal/linearized_offset_solver.h"
#include "minimal/plane_receivers_line_senders_3r5s.h"

#include <cmath>

namespace tdoa::minimal {

ProportionalRowsChart proportional_rows_chart(const Eigen::MatrixXd& g, int p, int q) {
  ProportionalRowsChart chart;
  chart.a_p.resize(4);
  chart.c_p.resize(4);
  chart.a_q.resize(4);
  chart.c_q.resize(4);
  const auto a = [&](int i, int j) { return g(i, j) * g(i, j) - g(0, j) * g(0, j) - g(i, 0) * g(i, 0) + g(0, 0) * g(0, 0); };
  const auto c = [&](int i, int j) { return -2 * (g(i, j) - g(0, j)); };
  chart.b_p = 2 * (g(p, 0) - g(0, 0));
  chart.b_q = 2 * (g(q, 0) - g(0, 0));
  const auto constant = [](double v) { return OffsetPolynomial::constant(2, v); };
  const OffsetPolynomial o0 = OffsetPolynomial::affine(0, Eigen::Vector2d(1, 0));
  const OffsetPolynomial mu = OffsetPolynomial::affine(0, Eigen::Vector2d(0, 1));
  std::vector<std::vector<OffsetPolynomial>> w;
  for (int j = 1; j < 5; ++j) {
    const double ap = a(p, j), cp = c(p, j), aq = a(q, j), cq = c(q, j);
    chart.a_p(j - 1) = ap;
    chart.c_p(j - 1) = cp;
    chart.a_q(j - 1) = aq;
    chart.c_q(j - 1) = cq;
    if (!(std::abs(cp) > 1e-12)) return chart;  // receiver p as far from sender j as receiver 0
    const double kappa = cq / cp;
    const OffsetPolynomial big_a = constant(aq - kappa * ap) + constant(chart.b_q - kappa * chart.b_p) * o0;
    const OffsetPolynomial denominator = mu - constant(kappa);  // s~_j = A_j / denominator
    // o_j denominator = (A_j - (a_pj + b_p o_0) denominator) / c_pj
    const OffsetPolynomial scaled_offset =
        (big_a - (constant(ap) + constant(chart.b_p) * o0) * denominator) * constant(1 / cp);
    const OffsetPolynomial t = constant(g(0, j)) * denominator - scaled_offset;  // (f_0j - o_j) denominator
    const OffsetPolynomial t0 = constant(g(0, 0)) - o0;
    const OffsetPolynomial scaled_difference = t * t - t0 * t0 * denominator * denominator;
    w.push_back({big_a * big_a, constant(-2) * big_a * denominator, constant(0) - scaled_difference});
  }
  chart.constraints = maximal_minors(w);
  chart.ok = true;
  return chart;
}

Eigen::VectorXd offsets_of(const ProportionalRowsChart& chart, const Eigen::Vector2d& root) {
  const double o0 = root(0), mu = root(1);
  Eigen::VectorXd o(5);
  o(0) = o0;
  for (int j = 0; j < 4; ++j) {
    const double kappa = chart.c_q(j) / chart.c_p(j);
    const double big_a = chart.a_q(j) - kappa * chart.a_p(j) + (chart.b_q - kappa * chart.b_p) * o0;
    const double s = big_a / (mu - kappa);
    o(j + 1) = (s - chart.a_p(j) - chart.b_p * o0) / chart.c_p(j);
  }
  return o;
}

}  // namespace tdoa::minimal

namespace tdoa {

int tdoa_plane_receivers_line_senders_3r5s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason) {
  const minimal::OffsetSolver offsets = [](const Eigen::MatrixXd& g) {
    minimal::OffsetCandidates out;
    const minimal::ActionMatrixOptions options = minimal::template_3r5s();
    for (const auto& [p, q] : {std::pair{1, 2}, std::pair{2, 1}}) {
      const minimal::ProportionalRowsChart chart = minimal::proportional_rows_chart(g, p, q);
      if (!chart.ok) {
        out.reason = "a receiver is as far from a sender as receiver 1 (degenerate)";
        continue;
      }
      const minimal::ActionMatrixRoots roots = minimal::solve_by_action_matrix(chart.constraints, 2, options);
      if (roots.real.empty()) out.reason = roots.reason;
      for (const Eigen::VectorXd& root : roots.real) {
        if (std::abs(root(1)) > 1) continue;  // taken from the other chart
        const Eigen::VectorXd o = minimal::offsets_of(chart, root);
        if (o.allFinite()) out.offsets.push_back(o);
      }
    }
    if (!out.offsets.empty()) out.reason.clear();
    else if (out.reason.empty()) out.reason = "no real solution";
    return out;
  };
  return minimal::solve_from_offsets(f, 1, false, 3, 5, offsets, solutions, reason);
}

}  // namespace tdoa
