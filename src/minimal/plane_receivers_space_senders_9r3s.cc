// Case (9, 3) of Ask, Kuang & Astrom: 9 receivers in a plane, 3 senders in space.
//
// The compacted matrix is 8 x 2: no rank constraints. The distance equations (the 28 maximal
// minors of the 8 x 6 matrix W, degree 9 in the 3 offsets) have 75 solutions, as the paper
// says: a Groebner basis over a prime field (docs/minimal/count_solutions.py) finds 75 standard
// monomials, all of degree <= 6. The system also vanishes on three lines at infinity (where
// two offsets dominate the third, the points r~_i degenerate), which is why the null space of
// its Macaulay matrix grows with the degree; the action matrix of an elimination template does
// not see them. Template: every minor times the monomials up to degree 14 (3360 x 680),
// basis chosen among the monomials of degree <= 6. The template is large and not every one of
// its 75 eigenvalues is accurate (on random instances 53 to 74 refine to different roots), so
// it is solved twice, with the action of o_1 and of o_3, and the real roots of both are tried:
// on 100 random instances one template lost the physical root twice, the pair never.
#include "minimal/case_templates.h"
#include "minimal/linearized_offset_solver.h"

namespace tdoa {

int tdoa_plane_receivers_space_senders_9r3s(const Eigen::MatrixXd& f, std::vector<MinimalSolution>* solutions,
                                            std::string* reason) {
  const minimal::OffsetSolver offsets = [](const Eigen::MatrixXd& g) {
    minimal::ActionMatrixOptions options = minimal::template_9r3s();
    const auto constraints = minimal::distance_constraints(g, 2, true);
    minimal::OffsetCandidates out;
    for (const int variable : {0, 2}) {
      options.action_variable = variable;
      const minimal::ActionMatrixRoots roots = minimal::solve_by_action_matrix(constraints, 3, options);
      out.offsets.insert(out.offsets.end(), roots.real.begin(), roots.real.end());
      if (roots.real.empty()) out.reason = roots.reason;
    }
    return out;
  };
  return minimal::solve_from_offsets(f, 2, true, 9, 3, offsets, solutions, reason);
}

}  // namespace tdoa
