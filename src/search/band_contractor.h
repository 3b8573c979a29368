// Narrowing a receiver cell before it is split: an interval Newton step (Hansen-Sengupta form) on
// the equations |M_i - S_j| + w_j = c t_ij (+- c eps), with the sources S_j and emissions w_j
// eliminated signal by signal. Near a solution it shrinks a cell quadratically, where bisection
// alone would leave the cluster of boxes around it that no per-box test can discard.
//
// Each signal j needs an enclosure of its source, a SourceRegion from BandTester::source_region or
// from an earlier step on an enclosing cell; S_j is taken in the region's frame, as the
// coordinates (alpha_j, beta_j) along and across it (band_test.h), written s_j below. With it, the
// emission w_j lies in the intersection of d_ij +- c eps - |M_i - S_j| over the boxes, and the
// mean value theorem over the cell gives
//     e(z) in e(z0) + [J](z - z0)   for every z = (M, s_j, w_j) in the boxes, z0 their centre.
// A left null vector v of the centre's Jacobian in (s_j, w_j) leaves one linear condition on the
// receivers per vector: v.[J_M] (M - M0) in v.([-c eps, c eps] - e(z0)) - v.[J_sw] (sw - sw0),
// where the last term is second order. Stacked over signals, preconditioned by the centre
// matrix's pseudo-inverse and solved by Gauss-Seidel, they narrow the cell, and checked together
// (a Farkas certificate: weighted sums of the rows that no point of the cell satisfies), they
// empty cells where the signals contradict each other though each alone is explainable. The same
// form in (s_j, w_j) then narrows each source, also by the dual rows that see where a signal's
// slabs cut each other to a sliver. All of it is interval arithmetic under protected rounding, so
// a narrowed (or emptied) cell is a certified statement; preconditioners and weights are any doubles.
#pragma once

#include "search/band_test.h"

#include <vector>

namespace tdoa::search {

enum class Narrowing {
  kEmpty,     // certified: no solution in the cell
  kNarrowed,  // the cell (or a source region) shrank
  kSame,      // nothing gained
};

// The receivers' gauge coordinates: receiver 1 at the origin, receiver 2 (x, 0), then (x, y).
// `lo`, `hi`: the cell (2n - 3 coordinates). `regions[j]`: signal j's source enclosure, with
// box.x_lo = NaN where there is none (that signal then does not take part). Both are narrowed in
// place; a region keeps its frame.
Narrowing narrow_cell(const BandProblem& problem, const std::vector<SignalData>& signals, int n,
                      std::vector<double>* lo, std::vector<double>* hi, std::vector<SourceRegion>* regions);

}  // namespace tdoa::search
