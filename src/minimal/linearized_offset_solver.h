// The shape shared by the solvers whose rank constraints determine the offsets linearly:
// constraints -> offsets -> distances -> the lower-dimension TOA step -> checked solution.
#pragma once

#include <tdoa/minimal.h>

namespace tdoa::minimal {

// One set spans `low` dimensions, the other `low + 1`: the receivers are the lower one when
// `receivers_lower`. f is k x n. Returns the number of solutions (at most 2).
int solve_with_linearized_offsets(const Eigen::MatrixXd& f, int low, bool receivers_lower, int receivers, int senders,
                                  std::vector<MinimalSolution>* solutions, std::string* reason);

}  // namespace tdoa::minimal
