#include "minimal/linearized_offset_solver.h"

#include "minimal/lower_dimension_toa.h"
#include "minimal/polish.h"
#include "minimal/rank_constraints.h"

#include <algorithm>
#include <cmath>

namespace tdoa::minimal {
namespace {

int fail(std::string* reason, const std::string& why) {
  if (reason) *reason = why;
  return 0;
}

// The polish may drift along the gauge: move back to the documented frame (the lower set's span
// on the first axes, receiver 1 at the origin of it, and for planar receivers receiver 2 on the
// positive x-axis with receiver 3 at y >= 0), and the higher set's distances from the span >= 0.
void restore_frame(int low, bool receivers_lower, MinimalSolution* s) {
  const Eigen::VectorXd shift = s->receivers.col(0).head(low);
  s->receivers.topRows(low).colwise() -= shift;
  s->senders.topRows(low).colwise() -= shift;
  if (receivers_lower && low == 2 && s->receivers.col(1).head(2).norm() > 0) {
    const Eigen::Vector2d e = s->receivers.col(1).head(2).normalized();
    Eigen::Matrix2d rotation;
    rotation << e(0), e(1), -e(1), e(0);
    if (s->receivers.cols() > 2 && (rotation * s->receivers.col(2).head(2))(1) < 0) rotation.row(1) *= -1;
    s->receivers.topRows(2) = rotation * s->receivers.topRows(2);
    s->senders.topRows(2) = rotation * s->senders.topRows(2);
  } else if (receivers_lower && low == 1 && s->receivers(0, 1) < 0) {
    s->receivers.row(0) *= -1;
    s->senders.row(0) *= -1;
  }
  Eigen::MatrixXd& higher = receivers_lower ? s->senders : s->receivers;
  higher.row(low) = higher.row(low).cwiseAbs();
}

}  // namespace

int solve_with_linearized_offsets(const Eigen::MatrixXd& f, int low, bool receivers_lower, int receivers, int senders,
                                  int null_dimension, std::vector<MinimalSolution>* solutions, std::string* reason,
                                  const OffsetConstraints& constraints) {
  const OffsetSolver linearized = [&](const Eigen::MatrixXd& g) {
    const LinearizedOffsets offsets = solve_offsets_linearized(constraints ? constraints(g) : rank_constraints(g, low),
                                                               static_cast<int>(senders), null_dimension);
    return OffsetCandidates{offsets.solutions, offsets.reason};
  };
  return solve_from_offsets(f, low, receivers_lower, receivers, senders, linearized, solutions, reason);
}

int solve_from_offsets(const Eigen::MatrixXd& f, int low, bool receivers_lower, int receivers, int senders,
                       const OffsetSolver& offset_solver, std::vector<MinimalSolution>* solutions, std::string* reason) {
  solutions->clear();
  if (f.rows() != receivers || f.cols() != senders) {
    return fail(reason, "expected " + std::to_string(receivers) + " receivers x " + std::to_string(senders) +
                            " senders, got " + std::to_string(f.rows()) + " x " + std::to_string(f.cols()));
  }
  if (!f.allFinite()) return fail(reason, "the measurements must be finite");
  // Work at unit scale: the monomials of a cubic constraint mix powers of the data.
  const double scale = f.cwiseAbs().maxCoeff();
  if (!(scale > 0)) return fail(reason, "all measurements are zero");
  const Eigen::MatrixXd g = f / scale;

  // An exactly determined case has as many equations as unknowns: each real solution
  // reproduces even noisy data to rounding. Noise can turn the physical solution complex (for
  // instance heights of nearly coplanar sensors); its polished real part then fits about as well
  // as the noise, which is still useful (a RANSAC sample), so 0.1 % is allowed, and the cases
  // with one equation more, which fit noisy data only approximately anyway, 1 %.
  const int higher = receivers_lower ? senders : receivers, lower = receivers_lower ? receivers : senders;
  const int gauge = low == 1 ? 1 : 3;  // motions of the lower set's span that keep the frame
  const int unknowns = low * lower + (low + 1) * higher - gauge + senders;
  const double tolerance = unknowns == receivers * senders ? 1e-3 : 1e-2;
  const OffsetCandidates offsets = offset_solver(g);
  if (offsets.offsets.empty()) return fail(reason, "offsets not determined: " + offsets.reason);

  // Candidates from several charts or templates can repeat: each distinct one is tried once.
  std::vector<Eigen::VectorXd> candidates;
  for (const Eigen::VectorXd& o : offsets.offsets) {
    bool seen = false;
    for (const Eigen::VectorXd& c : candidates) seen = seen || (c - o).cwiseAbs().maxCoeff() <= 1e-9;
    if (!seen) candidates.push_back(o);
  }
  std::string last_failure;
  for (const Eigen::VectorXd& o : candidates) {
    const Eigen::MatrixXd d = g.rowwise() - o.transpose();
    if (d.minCoeff() < -1e-2) {
      last_failure = "the offsets imply a negative distance: no real solution";
      continue;
    }
    // With the offsets known it is a TOA problem, symmetric in the two sets.
    const Eigen::MatrixXd distances = d.cwiseMax(0.0);
    const LowerDimensionToa toa = solve_lower_dimension_toa(receivers_lower ? distances : distances.transpose(), low);
    if (!toa.ok) {
      last_failure = toa.reason;
      continue;
    }
    MinimalSolution s;
    s.receivers = Eigen::MatrixXd::Zero(3, receivers);
    s.senders = Eigen::MatrixXd::Zero(3, senders);
    if (receivers_lower) {
      s.receivers.topRows(low) = scale * toa.receivers;
      s.senders.topRows(low + 1) = scale * toa.senders;
    } else {
      // The senders' span is the frame: move receiver 1 to the origin along it (the distances
      // from the span stay), so that the result's gauge starts at receiver 1.
      s.senders.topRows(low) = scale * toa.receivers;
      s.receivers.topRows(low + 1) = scale * toa.senders;
      const Eigen::VectorXd shift = s.receivers.col(0).head(low);
      s.senders.topRows(low).colwise() -= shift;
      s.receivers.topRows(low).colwise() -= shift;
    }
    s.offsets = scale * o;
    // The constraints were solved as if exact: polish on the equations themselves, each set in
    // its span (the lower set in `low` coordinates, the other in low + 1).
    polish_minimal_solution(f, receivers_lower ? low : low + 1, receivers_lower ? low + 1 : low, &s);
    restore_frame(low, receivers_lower, &s);
    // A solution that does not reproduce the data is degenerate input, not an answer.
    if (!(s.max_residual <= tolerance * scale)) {
      last_failure = "the reconstruction does not reproduce the data (max residual " +
                     std::to_string(s.max_residual / scale) +
                     " of the largest measurement): the input is degenerate or does not fit this case";
      continue;
    }
    solutions->push_back(std::move(s));
  }
  if (solutions->empty()) return fail(reason, last_failure);
  std::sort(solutions->begin(), solutions->end(),
            [](const MinimalSolution& a, const MinimalSolution& b) { return a.max_residual < b.max_residual; });
  // Candidates that polished to the same offsets are one solution (the TOA step is unique).
  std::vector<MinimalSolution> distinct;
  for (MinimalSolution& s : *solutions) {
    bool seen = false;
    for (const MinimalSolution& d : distinct) seen = seen || (d.offsets - s.offsets).cwiseAbs().maxCoeff() <= 1e-7 * scale;
    if (!seen) distinct.push_back(std::move(s));
  }
  *solutions = std::move(distinct);
  // Exact data reproduce to rounding: then a candidate missing them by 1e-8 is spurious. Noisy
  // data reproduce to about the noise: candidates much worse than the best are dropped.
  const double keep = std::max(1e-8 * scale, 10 * solutions->front().max_residual);
  while (solutions->size() > 1 && solutions->back().max_residual > keep) solutions->pop_back();
  return static_cast<int>(solutions->size());
}

}  // namespace tdoa::minimal
