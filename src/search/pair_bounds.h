// Receivers closer than a range difference between them. The difference of one source's
// distances to two receivers never exceeds their distance, so every signal j heard by receivers a
// and b bounds |M_a - M_b| below by c |t_aj - t_bj| - 2 c eps. A cell whose boxes for a and b are
// certainly closer than that holds no solution, whatever the other signals say. Checked before
// any signal's test (default strategy): a few flops per pair, where the band proof it spares costs
// thousands of cycles (on exact and jittered m = 20 protocol instances 12 to 19 % of the pruned
// cells fail it). The band test implies the same bound, so it discards what the bands would (and
// the few cells they leave undecided at their depth limit).
#pragma once

#include "search/band_test.h"

#include <tdoa/instance.h>

#include <vector>

namespace tdoa::search {

// For one pair of receivers (a < b), the signal heard by both whose arrival times differ most.
struct PairBound {
  int a = 0, b = 0;
  double time_a = 0, time_b = 0;  // as in the instance
  double apart = 0;  // c |time_a - time_b| - 2 c eps in double: selects the cells to certify
};

// Every pair of receivers with a positive bound, from the instance's heard entries.
std::vector<PairBound> make_pair_bounds(const Instance& instance, double eps);

// Certified: true only if some pair's boxes are certainly closer than its bound
// (certainly_too_close in band_test.h confirms the double-precision check).
bool pair_bounds_exclude(const BandProblem& problem, const std::vector<PairBound>& bounds,
                         const std::vector<ReceiverBox>& boxes);

}  // namespace tdoa::search
