// Bounds on the distance of two searched points from the data alone. The difference of one
// point's distances to two others never exceeds their distance: every signal j heard by
// receivers a and b bounds |M_a - M_b| below by c (t_aj - t_bj) - 2 c eps (the emission time
// cancels), and every free point Q with rings |Q - P| in [c t - c eps - w, c t + c eps - w] around
// two centres bounds |P_a - P_b| below by c (t_a - t_b) - 2 c eps - w_a + w_b and above by
// c (t_a + t_b) + 2 c eps - w_a - w_b (w the centres' offsets: zero for times of flight, the
// emission times' enclosures for TDOA senders). A cell whose two boxes are certainly closer than
// a lower bound, or certainly farther apart than the upper one, holds no solution, whatever the
// rest. Checked before any signal or free point is tested (default strategy): a few flops per
// pair, where the band or ring proof it spares costs thousands of cycles. Every test implies the
// same bounds, so they discard what the tests would (and the few cells a test leaves undecided at
// its depth limit).
#pragma once

#include "search/band_test.h"
#include "search/ring_test.h"

#include <tdoa/instance.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace tdoa::search {

// Two entries' times (of one signal, or one free point), as in the instance; NaN: none.
struct TimePair {
  double a = std::numeric_limits<double>::quiet_NaN(), b = std::numeric_limits<double>::quiet_NaN();
};

// For one pair of searched points (a < b), the entries that bound their distance most: t_a - t_b
// largest, t_b - t_a largest, and (rings only: the upper bound) t_a + t_b least.
struct PairBound {
  int a = 0, b = 0;
  TimePair a_later, b_later, nearest;
};

// The TDOA receiver side: every pair of receivers heard together, from the instance's entries
// (lower bounds only: the emission times are unknown, but shared by the two entries).
std::vector<PairBound> make_pair_bounds(const Instance& instance);

// A ring side: every pair of the `centres` searched points (senders, or receivers) from the free
// points' rings (extent rings ignored), both bounds.
std::vector<PairBound> make_ring_pair_bounds(const std::vector<std::vector<Ring>>& rings, int centres);

// Certified: true only if some pair's boxes are certainly closer than a lower bound or farther
// apart than the upper one. The check runs in double; certainly_too_close and certainly_too_far
// (band_test.h) confirm it in intervals, with the boxes `rigorous()` returns when first asked
// (point boxes with their offsets enclosed rigorously; receiver boxes carry no offsets).
template <class Box, class Rigorous>
bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds, const std::vector<Box>& boxes,
                         const Rigorous& rigorous);
inline bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                                const std::vector<ReceiverBox>& boxes) {
  return pair_bounds_exclude(problem, bounds, boxes, [&boxes]() -> const std::vector<ReceiverBox>& { return boxes; });
}

namespace pair_bounds_detail {
inline PlaneBox plane_box(const ReceiverBox& box) { return {box.x_lo, box.x_hi, box.y_lo, box.y_hi}; }
inline PlaneBox plane_box(const PointBox& box) { return {box.x_lo, box.x_hi, box.y_lo, box.y_hi}; }
inline double w_lo(const ReceiverBox&) { return 0; }
inline double w_hi(const ReceiverBox&) { return 0; }
inline double w_lo(const PointBox& box) { return box.w_lo; }
inline double w_hi(const PointBox& box) { return box.w_hi; }
}  // namespace pair_bounds_detail

template <class Box, class Rigorous>
bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds, const std::vector<Box>& boxes,
                         const Rigorous& rigorous) {
  using pair_bounds_detail::plane_box, pair_bounds_detail::w_lo, pair_bounds_detail::w_hi;
  const double c = problem.speed_per_unit, tau = 2 * c * problem.eps;
  for (const PairBound& bound : bounds) {
    const auto ua = static_cast<std::size_t>(bound.a), ub = static_cast<std::size_t>(bound.b);
    const PlaneBox a = plane_box(boxes[ua]), b = plane_box(boxes[ub]);
    // The farthest two points of the boxes are corners, the nearest are apart by the gaps.
    const double fx = std::max(a.x_hi - b.x_lo, b.x_hi - a.x_lo), fy = std::max(a.y_hi - b.y_lo, b.y_hi - a.y_lo);
    const double far2 = fx * fx + fy * fy;
    // The lower bound with `later` (index into boxes) heard after `earlier`.
    const auto too_close = [&](double t_later, double t_earlier, std::size_t later, std::size_t earlier) {
      const double apart = c * (t_later - t_earlier) - tau - w_hi(boxes[later]) + w_lo(boxes[earlier]);
      if (!(apart > 0 && far2 < apart * apart)) return false;  // false for NaN (no entries)
      const auto& sure = rigorous();
      return certainly_too_close(problem, a, b, t_later, t_earlier, w_hi(sure[later]), w_lo(sure[earlier]));
    };
    if (too_close(bound.a_later.a, bound.a_later.b, ua, ub) || too_close(bound.b_later.b, bound.b_later.a, ub, ua)) {
      return true;
    }
    const double within = c * (bound.nearest.a + bound.nearest.b) + tau - w_lo(boxes[ua]) - w_lo(boxes[ub]);
    const double gx = std::max({a.x_lo - b.x_hi, b.x_lo - a.x_hi, 0.0});
    const double gy = std::max({a.y_lo - b.y_hi, b.y_lo - a.y_hi, 0.0});
    if (gx * gx + gy * gy > std::max(within, 0.0) * std::max(within, 0.0)) {  // false for NaN
      const auto& sure = rigorous();
      if (certainly_too_far(problem, a, b, bound.nearest.a, bound.nearest.b, w_lo(sure[ua]), w_lo(sure[ub]))) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace tdoa::search
