#include "search/pair_bounds.h"

#include <cmath>

namespace tdoa::search {
namespace {

// Widens `bound` by one signal's or free point's entries (time_a, time_b).
void add_entries(double time_a, double time_b, bool upper, PairBound* bound) {
  TimePair& a_later = bound->a_later;
  if (std::isnan(a_later.a) || time_a - time_b > a_later.a - a_later.b) a_later = {time_a, time_b};
  TimePair& b_later = bound->b_later;
  if (std::isnan(b_later.a) || time_b - time_a > b_later.b - b_later.a) b_later = {time_a, time_b};
  TimePair& nearest = bound->nearest;
  if (upper && (std::isnan(nearest.a) || time_a + time_b < nearest.a + nearest.b)) nearest = {time_a, time_b};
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

}  // namespace tdoa::search
