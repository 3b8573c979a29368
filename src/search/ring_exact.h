// The ring certificate's last resort: quadrants of free-point positions that interval arithmetic
// could not show to lie outside some ring, re-checked in exact arithmetic (exact.h). Every
// quantity of the ring test is a rational function of the data, so the check is exact: only the
// offsets' intervals (PointBox::w_lo, w_hi), already rigorous enclosures, are taken as given.
#pragma once

#include "search/ring_test.h"

#include <vector>

namespace tdoa::search {

struct QuadPiece {
  double x_lo, x_hi, y_lo, y_hi;
};

// True only if every piece certainly lies outside some ring; a piece left undecided is split into
// quadrants up to 4 more times, within a budget of 512 pieces (beyond it: false). Callable under
// any rounding mode.
bool exactly_outside(const RingProblem& problem, const std::vector<Ring>& rings, const std::vector<PointBox>& boxes,
                     const std::vector<QuadPiece>& pieces);

}  // namespace tdoa::search
