// Case (4, 4) of Ask, Kuang & Astrom: 4 receivers in a plane, 4 senders on a line.
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_plane_receivers_line_senders_4r4s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason) {
  return minimal::solve_with_linearized_offsets(f, 1, false, 4, 4, 2, solutions, reason);
}

}  // namespace tdoa
