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

#include <functional>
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
// (band_test.h) confirm it in intervals. Receiver boxes carry no offsets; point boxes do, and
// `rigorous()` gives them with rigorously enclosed offsets for the certificate.
bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<ReceiverBox>& boxes);
bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<PointBox>& boxes,
                         const std::function<const std::vector<PointBox>&()>& rigorous);

}  // namespace tdoa::search
