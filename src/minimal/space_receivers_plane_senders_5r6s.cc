// Case (5, 6) of Ask, Kuang & Astrom: 5 receivers in space, 6 senders in a plane; with the
// receivers in the senders' plane as well, the all-planar 5 x 6 case.
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_space_receivers_plane_senders_5r6s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason) {
  return minimal::solve_with_linearized_offsets(f, 2, false, 5, 6, 5, solutions, reason);
}

}  // namespace tdoa
