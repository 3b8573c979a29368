// The certificate behind every box the ring sides prune: each quadrant of the fast test's proof
// re-checked in interval arithmetic under protected rounding (CGAL::Interval_nt), with the unit
// conversion, c eps and the offsets enclosed. Compiled with -frounding-math.
#include "search/ring_kernel.h"
#include "search/ring_test.h"

#include <CGAL/Interval_nt.h>

#include <cmath>
#include <vector>

namespace tdoa::search {
namespace {

using Interval = CGAL::Interval_nt<false>;  // needs the rounding mode set: Protect_FPU_rounding

struct IntervalOps {
  static bool certainly_less(const Interval& a, const Interval& b) { return a.sup() < b.inf(); }
  static Interval from(double a) { return Interval(a); }
  static Interval max(const Interval& a, const Interval& b) {
    return Interval(std::max(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
  }
};

Interval speed_per_unit(const RingProblem& problem) {
  const Interval speed(problem.speed);
  switch (problem.time_unit) {
    case TimeUnit::kSeconds: return speed;
    case TimeUnit::kMilliseconds: return speed / Interval(1000);
    case TimeUnit::kMicroseconds: return speed / Interval(1000000);
    case TimeUnit::kSamples: return speed / Interval(problem.sample_rate);
  }
  return speed;
}

constexpr int kExtraDepth = 4;  // a quadrant the intervals cannot decide is split this much further

}  // namespace

bool RingTester::certify_last_empty(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes) const {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem_);
  const Interval tau = c * Interval(problem_.eps);
  // Each ring's distance range, rounded outwards.
  std::vector<double> lo(rings.size()), hi(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    if (rings[k].extent) {
      lo[k] = 0, hi[k] = problem_.extent;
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
  };
  std::vector<Piece> pieces;
  for (const Quad& q : empty_leaves_) pieces.push_back({q.x_lo, q.x_hi, q.y_lo, q.y_hi, 0});
  while (!pieces.empty()) {
    const Piece q = pieces.back();
    pieces.pop_back();
    bool outside = false;
    for (std::size_t k = 0; k < rings.size() && !outside; ++k) {
      outside = kernel::quad_outside_ring<IntervalOps, Interval>(
          q.x_lo, q.x_hi, q.y_lo, q.y_hi, boxes[static_cast<std::size_t>(rings[k].point)], lo[k], hi[k]);
    }
    if (outside) continue;
    if (q.extra >= kExtraDepth) return false;
    const double mx = 0.5 * (q.x_lo + q.x_hi), my = 0.5 * (q.y_lo + q.y_hi);
    pieces.push_back({q.x_lo, mx, q.y_lo, my, q.extra + 1});
    pieces.push_back({mx, q.x_hi, q.y_lo, my, q.extra + 1});
    pieces.push_back({q.x_lo, mx, my, q.y_hi, q.extra + 1});
    pieces.push_back({mx, q.x_hi, my, q.y_hi, q.extra + 1});
  }
  return true;
}

namespace {

// Nearest and farthest distances between two boxes, as intervals (enclosures).
template <class NT, class Ops>
void box_distances(const PointBox& a, const PointBox& b, NT* nearest, NT* farthest) {
  const NT zero = Ops::from(0);
  const NT gx = Ops::max(Ops::max(NT(a.x_lo) - b.x_hi, NT(b.x_lo) - a.x_hi), zero);
  const NT gy = Ops::max(Ops::max(NT(a.y_lo) - b.y_hi, NT(b.y_lo) - a.y_hi), zero);
  const NT fx = Ops::max(NT(a.x_hi) - b.x_lo, NT(b.x_hi) - a.x_lo);
  const NT fy = Ops::max(NT(a.y_hi) - b.y_lo, NT(b.y_hi) - a.y_lo);
  *nearest = Ops::sqrt(gx * gx + gy * gy);
  *farthest = Ops::sqrt(fx * fx + fy * fy);
}

struct IntervalDistanceOps : IntervalOps {
  static Interval sqrt(const Interval& a) { return CGAL::sqrt(a); }
};

}  // namespace

bool certainly_apart(const PointBox& a, const PointBox& b, double distance) {
  CGAL::Protect_FPU_rounding<true> protect;
  Interval nearest, farthest;
  box_distances<Interval, IntervalDistanceOps>(a, b, &nearest, &farthest);
  return nearest.inf() > distance;
}

void bound_offsets(const RingProblem& problem, const PointBox& anchor, const std::vector<double>& anchor_times,
                   bool rigorous, std::vector<PointBox>* boxes) {
  if (!rigorous) {
    const double c = problem.speed_per_unit, tau = c * problem.eps;
    for (std::size_t j = 0; j < anchor_times.size(); ++j) {
      if (!std::isfinite(anchor_times[j])) continue;
      PointBox& b = (*boxes)[j];
      double nearest, farthest;
      box_distances<double, kernel::DoubleOps>(anchor, b, &nearest, &farthest);
      b.w_lo = c * anchor_times[j] - tau - farthest;
      b.w_hi = c * anchor_times[j] + tau - nearest;
    }
    return;
  }
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem);
  const Interval tau = c * Interval(problem.eps);
  for (std::size_t j = 0; j < anchor_times.size(); ++j) {
    if (!std::isfinite(anchor_times[j])) continue;
    PointBox& b = (*boxes)[j];
    Interval nearest, farthest;
    box_distances<Interval, IntervalDistanceOps>(anchor, b, &nearest, &farthest);
    const Interval d = c * Interval(anchor_times[j]);
    b.w_lo = (d - tau - farthest).inf();
    b.w_hi = (d + tau - nearest).sup();
  }
}

}  // namespace tdoa::search
