// Bounds on the distance of two searched points from the data alone. The difference of one
// point's distances to two others never exceeds their distance, so every signal j heard by
// receivers a and b bounds |M_a - M_b| below by c |t_aj - t_bj| - 2 c eps; with times of flight
// (TOA), one point's two distances also bound it above, by c (t_aj + t_bj) + 2 c eps. A cell
// whose boxes for a and b are certainly closer than the lower bound, or certainly farther apart
// than the upper one, holds no solution, whatever the rest. Checked before any signal's test
// (default strategy): a few flops per pair, where the band or ring proof it spares costs
// thousands of cycles (on exact and jittered m = 20 protocol instances 12 to 19 % of the pruned
// cells fail it). Every signal's test implies the same bounds, so they discard what the tests
// would (and the few cells a test leaves undecided at its depth limit).
#pragma once

#include "search/band_test.h"
#include "search/ring_test.h"

#include <tdoa/instance.h>

#include <limits>
#include <vector>

namespace tdoa::search {

// For one pair of searched points (a < b): the two entries (of one signal, or one free point)
// whose times differ most, and for times of flight the two whose sum is least.
struct PairBound {
  int a = 0, b = 0;
  double time_a = 0, time_b = 0;  // as in the instance
  double apart = 0;  // c |time_a - time_b| - 2 c eps in double (none if 0): selects the cells to certify
  double sum_a = 0, sum_b = 0;
  double within = std::numeric_limits<double>::infinity();  // c (sum_a + sum_b) + 2 c eps in double
};

// The TDOA receiver side: every pair of receivers with a positive lower bound, from the
// instance's heard entries (no upper bounds: the emission times are unknown).
std::vector<PairBound> make_pair_bounds(const Instance& instance, double eps);

// A TOA ring side: every pair of the `centres` searched points (senders, or receivers) from the
// free points' time-of-flight rings (extent rings ignored), both bounds.
std::vector<PairBound> make_ring_pair_bounds(const std::vector<std::vector<Ring>>& rings, int centres,
                                             double speed_per_unit, double eps);

// Certified: true only if some pair's boxes are certainly closer than its lower bound or farther
// apart than its upper one (certainly_too_close and certainly_too_far in band_test.h confirm
// the double-precision check).
bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<ReceiverBox>& boxes);
bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<PointBox>& boxes);

}  // namespace tdoa::search
