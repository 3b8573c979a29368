// The certificate's last resort: cone pieces that interval arithmetic could not decide, re-checked
// with CGAL's exact number type with square roots (CORE::Expr, from
// Exact_predicates_exact_constructions_kernel_with_sqrt). The tests are those of the interval
// certificate (band_kernel.h, band_linear.h), evaluated exactly; only the double-valued
// quantities the kernel hands between its steps (distance windows, sector boxes) are rounded
// outwards, which keeps every step a sound relaxation. Slow (tens of microseconds to
// milliseconds a piece), so it only sees the few pieces the intervals leave.
#pragma once

#include "search/band_kernel.h"
#include "search/band_test.h"

#include <vector>

namespace tdoa::search {

// A cone of directions [t0, t1] (band_kernel.h) and a window [rho0, rho1] of distances from the
// focus.
struct ConePiece {
  double t0, t1, rho0, rho1;
};

// True only if no piece holds a source that explains `signal` for receivers in `boxes`; a piece
// the exact tests leave undecided is split in direction up to 6 times, within a budget of 512
// cone tests (beyond it: false). `guide`: the members in double precision, which pick the
// half-planes of the linear relaxation. Callable under any rounding mode: it rounds to nearest
// inside and restores the mode.
bool exactly_empty(const BandProblem& problem, const SignalData& signal, const std::vector<ReceiverBox>& boxes,
                   const kernel::Member<double>* guide, const std::vector<ConePiece>& pieces);

}  // namespace tdoa::search
