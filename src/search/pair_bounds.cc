#include "search/pair_bounds.h"

#include <algorithm>
#include <cmath>

namespace tdoa::search {

std::vector<PairBound> make_pair_bounds(const Instance& instance, double eps) {
  const double c = instance.speed_per_time_unit();
  std::vector<PairBound> bounds;
  for (int a = 0; a < instance.num_receivers(); ++a) {
    for (int b = a + 1; b < instance.num_receivers(); ++b) {
      PairBound bound{a, b, 0, 0, 0};
      for (int j = 0; j < instance.num_signals(); ++j) {
        if (!instance.heard(a, j) || !instance.heard(b, j)) continue;
        const double apart = c * std::abs(instance.times(a, j) - instance.times(b, j)) - 2 * c * eps;
        if (apart > bound.apart) bound = {a, b, instance.times(a, j), instance.times(b, j), apart};
      }
      if (bound.apart > 0) bounds.push_back(bound);
    }
  }
  return bounds;
}

bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<ReceiverBox>& boxes) {
  for (const PairBound& bound : bounds) {
    const ReceiverBox& a = boxes[static_cast<std::size_t>(bound.a)];
    const ReceiverBox& b = boxes[static_cast<std::size_t>(bound.b)];
    // The farthest two points of the boxes are corners: their offsets along each axis.
    const double fx = std::max(a.x_hi - b.x_lo, b.x_hi - a.x_lo), fy = std::max(a.y_hi - b.y_lo, b.y_hi - a.y_lo);
    if (fx * fx + fy * fy < bound.apart * bound.apart &&
        certainly_too_close(problem, a, b, bound.time_a, bound.time_b)) {
      return true;
    }
  }
  return false;
}

}  // namespace tdoa::search
