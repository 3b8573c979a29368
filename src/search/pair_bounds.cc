#include "search/pair_bounds.h"

#include <algorithm>
#include <cmath>

namespace tdoa::search {
namespace {

PlaneBox plane_box(const ReceiverBox& box) { return {box.x_lo, box.x_hi, box.y_lo, box.y_hi}; }
PlaneBox plane_box(const PointBox& box) { return {box.x_lo, box.x_hi, box.y_lo, box.y_hi}; }

// Widens `bound` by the entries (time_a, time_b) of one signal or free point.
void add_entries(double c, double eps, double time_a, double time_b, bool times_of_flight, PairBound* bound) {
  const double apart = c * std::abs(time_a - time_b) - 2 * c * eps;
  if (apart > bound->apart) bound->apart = apart, bound->time_a = time_a, bound->time_b = time_b;
  if (!times_of_flight) return;
  const double within = c * (time_a + time_b) + 2 * c * eps;
  if (within < bound->within) bound->within = within, bound->sum_a = time_a, bound->sum_b = time_b;
}

bool binds(const PairBound& bound) { return bound.apart > 0 || bound.within < std::numeric_limits<double>::infinity(); }

template <class Box>
bool exclude(const BandProblem& problem, const std::vector<PairBound>& bounds, const std::vector<Box>& boxes) {
  for (const PairBound& bound : bounds) {
    const PlaneBox a = plane_box(boxes[static_cast<std::size_t>(bound.a)]);
    const PlaneBox b = plane_box(boxes[static_cast<std::size_t>(bound.b)]);
    // The farthest two points of the boxes are corners, the nearest are apart by the gaps.
    const double fx = std::max(a.x_hi - b.x_lo, b.x_hi - a.x_lo), fy = std::max(a.y_hi - b.y_lo, b.y_hi - a.y_lo);
    if (fx * fx + fy * fy < bound.apart * bound.apart &&
        certainly_too_close(problem, a, b, bound.time_a, bound.time_b)) {
      return true;
    }
    const double gx = std::max({a.x_lo - b.x_hi, b.x_lo - a.x_hi, 0.0});
    const double gy = std::max({a.y_lo - b.y_hi, b.y_lo - a.y_hi, 0.0});
    if (gx * gx + gy * gy > bound.within * bound.within &&
        certainly_too_far(problem, a, b, bound.sum_a, bound.sum_b)) {
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<PairBound> make_pair_bounds(const Instance& instance, double eps) {
  const double c = instance.speed_per_time_unit();
  std::vector<PairBound> bounds;
  for (int a = 0; a < instance.num_receivers(); ++a) {
    for (int b = a + 1; b < instance.num_receivers(); ++b) {
      PairBound bound;
      bound.a = a, bound.b = b;
      for (int j = 0; j < instance.num_signals(); ++j) {
        if (!instance.heard(a, j) || !instance.heard(b, j)) continue;
        add_entries(c, eps, instance.times(a, j), instance.times(b, j), /*times_of_flight=*/false, &bound);
      }
      if (binds(bound)) bounds.push_back(bound);
    }
  }
  return bounds;
}

std::vector<PairBound> make_ring_pair_bounds(const std::vector<std::vector<Ring>>& rings, int centres,
                                             double speed_per_unit, double eps) {
  std::vector<PairBound> bounds;
  std::vector<double> times(static_cast<std::size_t>(centres));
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
        add_entries(speed_per_unit, eps, time_a, time_b, /*times_of_flight=*/true, &bound);
      }
      if (binds(bound)) bounds.push_back(bound);
    }
  }
  return bounds;
}

bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<ReceiverBox>& boxes) {
  return exclude(problem, bounds, boxes);
}

bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<PointBox>& boxes) {
  return exclude(problem, bounds, boxes);
}

}  // namespace tdoa::search
