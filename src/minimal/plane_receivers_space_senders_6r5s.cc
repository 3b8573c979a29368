// Case (6, 5) of Ask, Kuang & Astrom: 6 receivers in a plane, 5 senders in space.
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_plane_receivers_space_senders_6r5s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason) {
  return minimal::solve_with_linearized_offsets(f, 2, true, 6, 5, 1, solutions, reason);
}

}  // namespace tdoa
