// The certificate behind every box the ring sides prune: each quadrant of the fast test's proof
// re-checked in interval arithmetic under protected rounding (CGAL::Interval_nt), with the unit
// conversion, c eps and the offsets enclosed, and what they cannot decide in exact arithmetic
// (ring_exact.h). Compiled with -frounding-math.
#include "search/interval.h"
#include "search/ring_exact.h"
#include "search/ring_kernel.h"
#include "search/ring_test.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tdoa::search {
namespace {

constexpr int kExtraDepth = 4;  // a quadrant the intervals cannot decide is split this much further
// Quadrants still undecided then go to exact arithmetic (ring_exact.h), unless there are more
// than this many: the box is kept instead.
constexpr std::size_t kMaxExactPieces = 16;

}  // namespace

bool RingTester::certify_last_empty(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes) const {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem_);
  const Interval tau = c * Interval(problem_.eps);
  // Each ring's distance range, rounded outwards.
  std::vector<double> lo(rings.size()), hi(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    if (rings[k].extent) {
      lo[k] = 0, hi[k] = rings[k].radius;
      continue;
    }
    const PointBox& p = boxes[static_cast<std::size_t>(rings[k].point)];
    const Interval d = c * Interval(rings[k].time);
    lo[k] = (d - tau - p.w_hi).inf();
    hi[k] = (d + tau - p.w_lo).sup();
  }
  struct Piece {
    double x_lo, x_hi, y_lo, y_hi;
    int extra;
    int ring;  // the ring the double pass found it outside of (-1: none), tried first
  };
  std::vector<Piece> pieces;
  for (const Quad& q : empty_leaves_) pieces.push_back({q.x_lo, q.x_hi, q.y_lo, q.y_hi, 0, q.ring});
  std::vector<QuadPiece> undecided;
  auto outside_ring = [&](const Piece& q, std::size_t k) {
    return kernel::quad_outside_ring<IntervalOps, Interval>(q.x_lo, q.x_hi, q.y_lo, q.y_hi,
                                                            boxes[static_cast<std::size_t>(rings[k].point)],
                                                            Interval(lo[k]), Interval(hi[k]));
  };
  while (!pieces.empty()) {
    const Piece q = pieces.back();
    pieces.pop_back();
    const bool hinted = q.ring >= 0 && static_cast<std::size_t>(q.ring) < rings.size();
    bool outside = hinted && outside_ring(q, static_cast<std::size_t>(q.ring));
    for (std::size_t k = 0; k < rings.size() && !outside; ++k) {
      if (!hinted || k != static_cast<std::size_t>(q.ring)) outside = outside_ring(q, k);
    }
    if (outside) continue;
    if (q.extra >= kExtraDepth) {
      // Left to exact arithmetic, unless there are too many such pieces.
      undecided.push_back({q.x_lo, q.x_hi, q.y_lo, q.y_hi});
      if (undecided.size() > kMaxExactPieces) return false;
      continue;
    }
    const double mx = 0.5 * (q.x_lo + q.x_hi), my = 0.5 * (q.y_lo + q.y_hi);
    pieces.push_back({q.x_lo, mx, q.y_lo, my, q.extra + 1, q.ring});
    pieces.push_back({mx, q.x_hi, q.y_lo, my, q.extra + 1, q.ring});
    pieces.push_back({q.x_lo, mx, my, q.y_hi, q.extra + 1, q.ring});
    pieces.push_back({mx, q.x_hi, my, q.y_hi, q.extra + 1, q.ring});
  }
  return undecided.empty() || (problem_.exact_fallback && exactly_outside(problem_, rings, boxes, undecided));
}

bool RingTester::certify_last_empty_exactly(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes) const {
  std::vector<QuadPiece> pieces;
  for (const Quad& q : empty_leaves_) pieces.push_back({q.x_lo, q.x_hi, q.y_lo, q.y_hi});
  return exactly_outside(problem_, rings, boxes, pieces);
}

bool certainly_apart(const PointBox& a, const PointBox& b, double distance) {
  // Most pairs are clearly close enough: decided in double without switching the rounding mode
  // (the margin far exceeds the few ulps by which the rounded squares can differ from intervals).
  const double dx = std::max({a.x_lo - b.x_hi, b.x_lo - a.x_hi, 0.0});
  const double dy = std::max({a.y_lo - b.y_hi, b.y_lo - a.y_hi, 0.0});
  if (dx * dx + dy * dy < distance * distance * (1 - 1e-12)) return false;
  CGAL::Protect_FPU_rounding<true> protect;
  Interval nearest, farthest;
  kernel::box_distances<IntervalOps, Interval>(a, b, &nearest, &farthest);
  return nearest.inf() > distance;
}

void certified_offsets(const RingProblem& problem, const PointBox& anchor, const std::vector<double>& anchor_times,
                       std::vector<PointBox>* boxes) {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem);
  const Interval tau = c * Interval(problem.eps);
  for (std::size_t j = 0; j < anchor_times.size(); ++j) {
    if (!std::isfinite(anchor_times[j])) continue;
    PointBox& b = (*boxes)[j];
    Interval nearest, farthest;
    kernel::box_distances<IntervalOps, Interval>(anchor, b, &nearest, &farthest);
    const Interval d = c * Interval(anchor_times[j]);
    b.w_lo = (d - tau - farthest).inf();
    b.w_hi = (d + tau - nearest).sup();
  }
}

}  // namespace tdoa::search
