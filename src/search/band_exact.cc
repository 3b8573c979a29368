// The exact fallback of the band certificate (band_exact.h), in exact.h's number type.
#include "search/band_exact.h"

#include "search/band_linear.h"
#include "search/exact.h"

#include <algorithm>

namespace tdoa::search {
namespace {

constexpr int kExtraDepth = 6;        // an undecided piece is split this much further
constexpr int kMaxExactCones = 512;   // exact cone tests per call; beyond, the answer is "not certain"

// The box's radius around its centre, exactly.
Exact exact_radius(const ReceiverBox& box) {
  const Exact dx = ExactOps::max(Exact(box.x_hi) - Exact(box.cx), Exact(box.cx) - Exact(box.x_lo));
  const Exact dy = ExactOps::max(Exact(box.y_hi) - Exact(box.cy), Exact(box.cy) - Exact(box.y_lo));
  return CGAL::sqrt(dx * dx + dy * dy);
}

}  // namespace

bool exactly_empty(const BandProblem& problem, const SignalData& signal, const std::vector<ReceiverBox>& boxes,
                   const kernel::Member<double>* guide, const std::vector<ConePiece>& pieces) {
  const RoundToNearest nearest;
  const KernelSignal<Exact> s = kernel_signal<ExactOps>(problem, signal, boxes, exact_radius);
  // Like the intervals, a piece that stays undecided is split in direction a few times more.
  struct Piece {
    ConePiece cone;
    int extra;
  };
  std::vector<Piece> stack;
  for (const ConePiece& piece : pieces) stack.push_back({piece, 0});
  int budget = kMaxExactCones;
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    if (--budget < 0) return false;
    const ConePiece& c = piece.cone;
    if (kernel::cone_is_empty_linear<ExactOps, Exact>(s.bands, s.count, s.members, guide, c.t0, c.t1, c.rho0,
                                                      std::min(c.rho1, s.rho_max))) {
      continue;
    }
    if (piece.extra >= kExtraDepth) return false;
    const double middle = 0.5 * (c.t0 + c.t1);
    stack.push_back({{c.t0, middle, c.rho0, c.rho1}, piece.extra + 1});
    stack.push_back({{middle, c.t1, c.rho0, c.rho1}, piece.extra + 1});
  }
  return true;
}

}  // namespace tdoa::search
