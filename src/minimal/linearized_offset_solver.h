// The shape shared by the solvers whose rank constraints determine the offsets linearly:
// constraints -> offsets -> distances -> the lower-dimension TOA step -> checked solution.
#pragma once

#include "minimal/offset_polynomial.h"

#include <tdoa/minimal.h>

#include <functional>

namespace tdoa::minimal {

// One set spans `low` dimensions, the other `low + 1`: the receivers are the lower one when
// `receivers_lower`. f is k x n. Returns the number of solutions.
// `null_dimension` is the case's (see rank_constraints.h). Every candidate is polished on the
// equations and must then reproduce the data: to 0.1 % of the largest measurement in an exactly
// determined case (as many equations as unknowns: every real solution fits even noisy data to
// rounding), to 1 % in the cases with one equation more; otherwise it is dropped as degenerate.
// Candidates more than 10 times worse than the best one (and above 1e-8 of the largest
// measurement) are dropped too: exact data reproduce to rounding, noisy data by about the noise.
// The constraints on the offsets of (unit-scaled) measurements; by default the rank constraints.
using OffsetConstraints = std::function<std::vector<OffsetPolynomial>(const Eigen::MatrixXd& scaled)>;

int solve_with_linearized_offsets(const Eigen::MatrixXd& f, int low, bool receivers_lower, int receivers, int senders,
                                  int null_dimension, std::vector<MinimalSolution>* solutions, std::string* reason,
                                  const OffsetConstraints& constraints = {});

// The same pipeline for a case that finds its candidate offsets (of the unit-scaled
// measurements) its own way; an empty list with a reason when there are none.
struct OffsetCandidates {
  std::vector<Eigen::VectorXd> offsets;
  std::string reason;
};
using OffsetSolver = std::function<OffsetCandidates(const Eigen::MatrixXd& scaled)>;

int solve_from_offsets(const Eigen::MatrixXd& f, int low, bool receivers_lower, int receivers, int senders,
                       const OffsetSolver& offset_solver, std::vector<MinimalSolution>* solutions, std::string* reason);

}  // namespace tdoa::minimal
