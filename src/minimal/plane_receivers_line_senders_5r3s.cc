// Case (5, 3) of Ask, Kuang & Astrom: 5 receivers in a plane, 3 senders on a line.
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_plane_receivers_line_senders_5r3s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason) {
  return minimal::solve_with_linearized_offsets(f, 1, false, 5, 3, 1, solutions, reason);
}

}  // namespace tdoa
