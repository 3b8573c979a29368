// Does any position of one free point satisfy all its rings, given boxes for the searched points?
// The sender side's per-receiver test (and the receiver side's per-source test for TOA data): the
// free point Q must lie in every annulus | |Q - P_k| - (c t_k - w_k) | <= c eps, for some P_k in its
// box and some offset w_k (an emission time, in range units) in its interval. The fast test in
// double precision, and the certificate that must confirm every "empty" before a box is pruned.
#pragma once

#include "search/band_test.h"

#include <tdoa/instance.h>

#include <vector>

namespace tdoa::search {

// A searched point's box, and the interval of its offset (zero width and value without offsets).
struct PointBox {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  double w_lo = 0, w_hi = 0;
};

// One constraint on the free point: its distance to searched point `point` lies in
// [c time - c eps - w_hi, c time + c eps - w_lo], or, for an extent ring, in [0, radius].
struct Ring {
  int point = 0;
  double time = 0;       // time units, as in the instance
  bool extent = false;
  double radius = 0;     // extent rings: the extent or the diameter
};

// What the test needs of the instance, fixed for a whole search: the band test's, and the square
// the free point lies in.
struct RingProblem : BandProblem {
  double bound = 1;  // the free point lies in [-bound, bound]^2
};

// Scratch space and the last proof of emptiness; one per thread.
class RingTester {
 public:
  explicit RingTester(const RingProblem& problem) : problem_(problem) {}

  // Tests one free point. (*wx, *wy) is a position tried first (skipped if NaN) and updated to
  // the feasible position found.
  Verdict test(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes, double* wx, double* wy);

  // After test() returned kEmpty: re-checks every quadrant of that proof in interval arithmetic
  // under protected rounding, with data and tolerance enclosed rigorously. True only if certain.
  // Quadrants the intervals cannot decide are re-checked in exact arithmetic (ring_exact.h)
  // unless problem.exact_fallback is false.
  bool certify_last_empty(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes) const;

  // After test() returned kEmpty: every quadrant of that proof checked in exact arithmetic alone,
  // without the intervals first. For tests and diagnostics; slow.
  bool certify_last_empty_exactly(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes) const;

  // Quadrants the last test() visited: 0 when the given position, or one mended from it by a few
  // Newton steps, satisfied every ring.
  int last_quadrants() const { return quadrants_; }

 private:
  struct Quad {
    double x_lo, x_hi, y_lo, y_hi;
    int depth;
    int ring = -1;  // in a proof: the ring it lies outside of in double precision, tried first
  };
  const RingProblem& problem_;
  std::vector<double> lo_, hi_;  // each ring's distance range, double precision
  std::vector<Quad> stack_, empty_leaves_;
  int quadrants_ = 0;
};

// Certified: true only if no point of box a is within `distance` of a point of box b.
bool certainly_apart(const PointBox& a, const PointBox& b, double distance);

// For TDOA senders whose emission times are bounded through an anchor receiver A that heard
// them: w_j = c t_aj - |A - S_j| within c eps, so w_j lies in [c t_aj - c eps - far, c t_aj + c eps
// - near] with near and far the distances between A's box and S_j's. Sets the offsets of
// boxes[j] for every j with a finite anchor_times[j], in double precision for the fast test...
void bound_offsets(const RingProblem& problem, const PointBox& anchor, const std::vector<double>& anchor_times,
                   std::vector<PointBox>* boxes);
// ... and enclosed by interval arithmetic, rounded outwards, for certificates.
void certified_offsets(const RingProblem& problem, const PointBox& anchor, const std::vector<double>& anchor_times,
                       std::vector<PointBox>* boxes);

}  // namespace tdoa::search
