// Case (7, 4) of Ask, Kuang & Astrom: 7 receivers in a plane, 4 senders in space.
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_plane_receivers_space_senders_7r4s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason) {
  return minimal::solve_with_linearized_offsets(f, 2, true, 7, 4, 1, solutions, reason);
}

}  // namespace tdoa
