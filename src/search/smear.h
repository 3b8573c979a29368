// Smear bisection, after IBEX's smear bisectors: split the coordinate along which the cell's
// conditions vary most, smear[k] (how strongly they vary per unit of coordinate k, summed over
// the conditions) times the coordinate's width. A side computes smear (band_smear.h for the
// receiver side's signals); this picks the coordinate.
#pragma once

#include "search/engine.h"

#include <algorithm>
#include <vector>

namespace tdoa::search {

// Only coordinates at least this share of the widest compete (4 and 16 gave the same node counts
// on the paper's protocol, 2 a tenth more), so that no coordinate is left far wider than the rest.
constexpr double kSmearRatio = 4;

// The coordinate with the largest smear times width among those not much narrower than the
// widest; -1 if no condition varies (the engine then bisects the widest).
inline int smear_axis(const Cell& cell, const std::vector<double>& smear) {
  double widest = 0;
  for (std::size_t k = 0; k < cell.lo.size(); ++k) widest = std::max(widest, cell.hi[k] - cell.lo[k]);
  int axis = -1;
  double best = 0;
  for (std::size_t k = 0; k < cell.lo.size(); ++k) {
    const double w = cell.hi[k] - cell.lo[k];
    if (w * kSmearRatio < widest || !(smear[k] * w > best)) continue;
    best = smear[k] * w;
    axis = static_cast<int>(k);
  }
  return axis;
}

}  // namespace tdoa::search
