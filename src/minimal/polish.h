// Gauss-Newton polish of a minimal solution on the measurement equations themselves,
// f_ij = |r_i - s_j| + o_j, with every sensor kept in its set's span: the linearized solvers
// amplify noise (the rank constraints are solved as if exact), the equations do not.
#pragma once

#include <tdoa/minimal.h>

namespace tdoa::minimal {

// Receivers move in their first `receiver_span` coordinates, senders in their first
// `sender_span`, offsets freely; Levenberg-Marquardt (damping relative to diag(J^T J), which also
// absorbs the gauge's free directions) for at most `iterations` steps. Updates max_residual.
void polish_minimal_solution(const Eigen::MatrixXd& f, int receiver_span, int sender_span, MinimalSolution* solution,
                             int iterations = 20);

}  // namespace tdoa::minimal
