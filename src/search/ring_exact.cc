// The exact fallback of the ring certificate (ring_exact.h), in exact.h's number type.
#include "search/ring_exact.h"

#include "search/exact.h"
#include "search/ring_kernel.h"

namespace tdoa::search {
namespace {

constexpr int kExtraDepth = 4;       // an undecided piece is split into quadrants this much further
constexpr int kMaxExactPieces = 512;  // exact piece tests per call; beyond, the answer is "not certain"

}  // namespace

bool exactly_outside(const RingProblem& problem, const std::vector<Ring>& rings, const std::vector<PointBox>& boxes,
                     const std::vector<QuadPiece>& pieces) {
  const RoundToNearest nearest;
  const Exact c = speed_per_unit_in<Exact>(problem);
  const Exact tau = c * Exact(problem.eps);
  // Each ring's distance range, exactly.
  std::vector<Exact> lo, hi;
  for (const Ring& ring : rings) {
    if (ring.extent) {
      lo.emplace_back(0), hi.emplace_back(ring.radius);
      continue;
    }
    const PointBox& p = boxes[static_cast<std::size_t>(ring.point)];
    const Exact d = c * Exact(ring.time);
    lo.push_back(d - tau - Exact(p.w_hi));
    hi.push_back(d + tau - Exact(p.w_lo));
  }
  struct Piece {
    QuadPiece quad;
    int extra;
  };
  std::vector<Piece> stack;
  for (const QuadPiece& piece : pieces) stack.push_back({piece, 0});
  int budget = kMaxExactPieces;
  while (!stack.empty()) {
    const Piece piece = stack.back();
    stack.pop_back();
    if (--budget < 0) return false;
    const QuadPiece& q = piece.quad;
    bool outside = false;
    for (std::size_t k = 0; k < rings.size() && !outside; ++k) {
      outside = kernel::quad_outside_ring<ExactOps, Exact>(q.x_lo, q.x_hi, q.y_lo, q.y_hi,
                                                           boxes[static_cast<std::size_t>(rings[k].point)], lo[k], hi[k]);
    }
    if (outside) continue;
    if (piece.extra >= kExtraDepth) return false;
    const double mx = 0.5 * (q.x_lo + q.x_hi), my = 0.5 * (q.y_lo + q.y_hi);
    for (const QuadPiece& quarter : {QuadPiece{q.x_lo, mx, q.y_lo, my}, QuadPiece{mx, q.x_hi, q.y_lo, my},
                                     QuadPiece{q.x_lo, mx, my, q.y_hi}, QuadPiece{mx, q.x_hi, my, q.y_hi}}) {
      stack.push_back({quarter, piece.extra + 1});
    }
  }
  return true;
}

}  // namespace tdoa::search
