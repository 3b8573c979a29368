// Case (5, 2) of Ask, Kuang & Astrom: 5 receivers on a line, 2 senders in a plane. The compacted
// matrix is 4 x 1, so there are no rank constraints: the 4 distance equations (the 3 x 3 minors
// of W, degree 4 in the 2 offsets) alone determine the offsets. They have 9 solutions (a
// Groebner basis over a prime field, docs/minimal/count_solutions.py; the paper's table counts
// 10 for the formulation of its reference [13]), none at infinity, so the null space of their
// degree-6 Macaulay matrix is exactly theirs (9-dimensional) and the eigenvalue method reads
// them off; it was as accurate here as an action matrix (98 of 100 instances to 1e-6 either way).
#include "minimal/distance_constraints.h"
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_line_receivers_plane_senders_5r2s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason) {
  const auto constraints = [](const Eigen::MatrixXd& g) {
    return minimal::macaulay_expand(minimal::distance_constraints(g, 1, true), 6);
  };
  return minimal::solve_with_linearized_offsets(f, 1, true, 5, 2, 9, solutions, reason, constraints);
}

}  // namespace tdoa
