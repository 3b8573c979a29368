// Case (4, 3) of Ask, Kuang & Astrom: 4 receivers on a line, 3 senders in a plane. The 3
// quadratic rank constraints leave a curve of offsets; the distance equation det W = 0 (degree 4)
// cuts it. Expanded to degree 5 (Macaulay), the system's null space has dimension 9 on random
// data: 9 complex solutions, of which the data check keeps the real ones that reproduce the
// measurements (the paper counts 6 for its formulation).
#include "minimal/distance_constraints.h"
#include "minimal/linearized_offset_solver.h"
#include "minimal/rank_constraints.h"

namespace tdoa {

int tdoa_line_receivers_plane_senders_4r3s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason) {
  const auto constraints = [](const Eigen::MatrixXd& g) {
    std::vector<minimal::OffsetPolynomial> all = minimal::rank_constraints(g, 1);
    for (auto& p : minimal::distance_constraints(g, 1, true)) all.push_back(std::move(p));
    return minimal::macaulay_expand(all, 5);
  };
  return minimal::solve_with_linearized_offsets(f, 1, true, 4, 3, 9, solutions, reason, constraints);
}

}  // namespace tdoa
