#include "search/band_smear.h"

#include "search/search_side.h"

#include <cmath>

namespace tdoa::search {

void add_smear(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double sx, double sy,
               std::vector<double>* smear) {
  const std::size_t k = signal.heard.size();
  if (k < 4) return;
  double ux[4], uy[4];
  auto unit = [&](std::size_t slot, std::size_t heard) {
    const ReceiverBox& b = boxes[static_cast<std::size_t>(signal.heard[heard])];
    const double dx = b.cx - sx, dy = b.cy - sy;
    const double norm = std::sqrt(dx * dx + dy * dy);
    ux[slot] = norm > 0 ? dx / norm : 0, uy[slot] = norm > 0 ? dy / norm : 0;
  };
  for (std::size_t s = 0; s < 3; ++s) unit(s, s);
  // The 3 x 3 determinant of rows (-ux, -uy, 1) p, q, r.
  auto det = [&](int p, int q, int r) {
    return -ux[p] * (-uy[q] + uy[r]) + uy[p] * (-ux[q] + ux[r]) + (ux[q] * uy[r] - ux[r] * uy[q]);
  };
  for (std::size_t extra = 3; extra < k; ++extra) {
    unit(3, extra);
    const double v[4] = {-det(1, 2, 3), det(0, 2, 3), -det(0, 1, 3), det(0, 1, 2)};
    const double scale = std::abs(v[0]) + std::abs(v[1]) + std::abs(v[2]) + std::abs(v[3]);
    if (!(scale > 0)) continue;
    for (std::size_t s = 0; s < 4; ++s) {
      const int receiver = signal.heard[s < 3 ? s : extra];
      const double weight = std::abs(v[s]) / scale;
      if (const int x = gauge_x_index(receiver); x >= 0) (*smear)[static_cast<std::size_t>(x)] += weight * std::abs(ux[s]);
      if (const int y = gauge_y_index(receiver); y >= 0) (*smear)[static_cast<std::size_t>(y)] += weight * std::abs(uy[s]);
    }
  }
}

}  // namespace tdoa::search
