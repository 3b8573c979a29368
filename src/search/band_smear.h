// Where to bisect a receiver cell: how strongly each signal's conditions on the receivers vary
// with each gauge coordinate ("smear", after IBEX's smear bisectors). Splitting the coordinate
// with the largest smear times width separates the signals' conditions fastest: on the paper's
// protocol it halves the nodes of bisecting the widest coordinate.
#pragma once

#include "search/band_test.h"

#include <vector>

namespace tdoa::search {

// Adds to smear[k] (one entry per gauge coordinate x2, x3, y3, ...) how strongly the signal's
// conditions on the receivers vary with coordinate k at a source (sx, sy) that explains it, the
// receivers at their boxes' centres. Heard by k receivers, the signal leaves k - 3 conditions
// once its source and emission are eliminated: with unit vectors u_i from the source to the
// receivers, the residuals |M_i - S| + w - d_i have Jacobian rows (-u_i, 1) in (S, w), and each
// left null vector v of that Jacobian (from the first three receivers and one more, closed form)
// gives the condition sum v_i u_i . dM_i, normalised by sum |v_i|. A heuristic: it only chooses
// where to split, never what is pruned.
void add_smear(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double sx, double sy,
               std::vector<double>* smear);

}  // namespace tdoa::search
