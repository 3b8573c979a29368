// Case (4, 3) of Ask, Kuang & Astrom: 4 receivers on a line, 3 senders in a plane. The 3
// quadratic rank constraints leave a curve of offsets; the distance equation det W = 0 (degree 4)
// cuts it in 6 points, as the paper counts (a Groebner basis over a prime field,
// docs/minimal/count_solutions.py). Solved by the action matrix of an elimination template;
// the null space of the Macaulay matrix would also hold 3 solutions at infinity.
#include "minimal/case_templates.h"
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_line_receivers_plane_senders_4r3s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                           std::string* reason) {
  const minimal::OffsetSolver offsets = [](const Eigen::MatrixXd& g) {
    const minimal::ActionMatrixRoots roots =
        minimal::solve_by_action_matrix(minimal::system_4r3s(g), 3, minimal::template_4r3s());
    return minimal::OffsetCandidates{roots.real, roots.reason};
  };
  return minimal::solve_from_offsets(f, 1, true, 4, 3, offsets, solutions, reason);
}

}  // namespace tdoa
