#include "search/pair_bounds.h"

#include <algorithm>
#include <cmath>

namespace tdoa::search {
namespace {

PlaneBox plane_box(const ReceiverBox& box) { return {box.x_lo, box.x_hi, box.y_lo, box.y_hi}; }
PlaneBox plane_box(const PointBox& box) { return {box.x_lo, box.x_hi, box.y_lo, box.y_hi}; }
double w_lo(const ReceiverBox&) { return 0; }
double w_hi(const ReceiverBox&) { return 0; }
double w_lo(const PointBox& box) { return box.w_lo; }
double w_hi(const PointBox& box) { return box.w_hi; }

// Widens `bound` by one signal's or free point's entries (time_a, time_b).
void add_entries(double time_a, double time_b, bool upper, PairBound* bound) {
  TimePair& a_later = bound->a_later;
  if (std::isnan(a_later.a) || time_a - time_b > a_later.a - a_later.b) a_later = {time_a, time_b};
  TimePair& b_later = bound->b_later;
  if (std::isnan(b_later.a) || time_b - time_a > b_later.b - b_later.a) b_later = {time_a, time_b};
  TimePair& nearest = bound->nearest;
  if (upper && (std::isnan(nearest.a) || time_a + time_b < nearest.a + nearest.b)) nearest = {time_a, time_b};
}

template <class Box, class Rigorous>
bool exclude(const BandProblem& problem, const std::vector<PairBound>& bounds, const std::vector<Box>& boxes,
             const Rigorous& rigorous) {
  const double c = problem.speed_per_unit, tau = 2 * c * problem.eps;
  for (const PairBound& bound : bounds) {
    const Box& box_a = boxes[static_cast<std::size_t>(bound.a)];
    const Box& box_b = boxes[static_cast<std::size_t>(bound.b)];
    const PlaneBox a = plane_box(box_a), b = plane_box(box_b);
    // The farthest two points of the boxes are corners, the nearest are apart by the gaps.
    const double fx = std::max(a.x_hi - b.x_lo, b.x_hi - a.x_lo), fy = std::max(a.y_hi - b.y_lo, b.y_hi - a.y_lo);
    const double far2 = fx * fx + fy * fy;
    auto too_close = [&](const TimePair& t, const Box& first, const Box& second, bool a_first) {
      if (std::isnan(t.a)) return false;
      const double t_first = a_first ? t.a : t.b, t_second = a_first ? t.b : t.a;
      const double apart = c * (t_first - t_second) - tau - w_hi(first) + w_lo(second);
      if (!(apart > 0 && far2 < apart * apart)) return false;
      const auto& sure = rigorous();
      const std::size_t i = static_cast<std::size_t>(a_first ? bound.a : bound.b);
      const std::size_t k = static_cast<std::size_t>(a_first ? bound.b : bound.a);
      return certainly_too_close(problem, a, b, t_first, t_second, w_hi(sure[i]), w_lo(sure[k]));
    };
    if (too_close(bound.a_later, box_a, box_b, true) || too_close(bound.b_later, box_b, box_a, false)) return true;
    if (std::isnan(bound.nearest.a)) continue;
    const double within = c * (bound.nearest.a + bound.nearest.b) + tau - w_lo(box_a) - w_lo(box_b);
    const double gx = std::max({a.x_lo - b.x_hi, b.x_lo - a.x_hi, 0.0});
    const double gy = std::max({a.y_lo - b.y_hi, b.y_lo - a.y_hi, 0.0});
    if (gx * gx + gy * gy > std::max(within, 0.0) * std::max(within, 0.0)) {
      const auto& sure = rigorous();
      if (certainly_too_far(problem, a, b, bound.nearest.a, bound.nearest.b,
                            w_lo(sure[static_cast<std::size_t>(bound.a)]), w_lo(sure[static_cast<std::size_t>(bound.b)]))) {
        return true;
      }
    }
  }
  return false;
}

}  // namespace

std::vector<PairBound> make_pair_bounds(const Instance& instance) {
  std::vector<PairBound> bounds;
  for (int a = 0; a < instance.num_receivers(); ++a) {
    for (int b = a + 1; b < instance.num_receivers(); ++b) {
      PairBound bound;
      bound.a = a, bound.b = b;
      for (int j = 0; j < instance.num_signals(); ++j) {
        if (!instance.heard(a, j) || !instance.heard(b, j)) continue;
        add_entries(instance.times(a, j), instance.times(b, j), /*upper=*/false, &bound);
      }
      if (!std::isnan(bound.a_later.a)) bounds.push_back(bound);
    }
  }
  return bounds;
}

std::vector<PairBound> make_ring_pair_bounds(const std::vector<std::vector<Ring>>& rings, int centres) {
  std::vector<PairBound> bounds;
  for (int a = 0; a < centres; ++a) {
    for (int b = a + 1; b < centres; ++b) {
      PairBound bound;
      bound.a = a, bound.b = b;
      for (const std::vector<Ring>& free_point : rings) {
        double time_a = std::nan(""), time_b = std::nan("");
        for (const Ring& ring : free_point) {
          if (ring.extent) continue;
          if (ring.point == a) time_a = ring.time;
          if (ring.point == b) time_b = ring.time;
        }
        if (std::isnan(time_a) || std::isnan(time_b)) continue;
        add_entries(time_a, time_b, /*upper=*/true, &bound);
      }
      if (!std::isnan(bound.a_later.a)) bounds.push_back(bound);
    }
  }
  return bounds;
}

bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<ReceiverBox>& boxes) {
  return exclude(problem, bounds, boxes, [&boxes]() -> const std::vector<ReceiverBox>& { return boxes; });
}

bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<PointBox>& boxes,
                         const std::function<const std::vector<PointBox>&()>& rigorous) {
  return exclude(problem, bounds, boxes, rigorous);
}

}  // namespace tdoa::search
