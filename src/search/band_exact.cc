// The exact fallback of the band certificate (band_exact.h). The only translation unit that uses
// CGAL's exact number types; it needs GMP and MPFR.
#include "search/band_exact.h"

#include "search/band_linear.h"
#include "search/band_signal.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel_with_sqrt.h>
#include <CGAL/FPU.h>

#include <algorithm>

namespace tdoa::search {
namespace {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel_with_sqrt::FT;

constexpr int kExtraDepth = 6;        // an undecided piece is split this much further
constexpr int kMaxExactCones = 512;   // exact cone tests per call; beyond, the answer is "not certain"

// Number-type policy of the kernels for exact values: comparisons are decided, and the bounds a
// kernel takes in double are CORE's enclosures, rounded outwards.
struct ExactOps {
  using NT = Exact;
  static bool certainly_less(const Exact& a, const Exact& b) { return a < b; }
  static bool possibly_less_equal(const Exact& a, const Exact& b) { return a <= b; }
  static double lower(const Exact& a) { return CGAL::to_interval(a).first; }
  static double upper(const Exact& a) { return CGAL::to_interval(a).second; }
  static Exact sqrt(const Exact& a) { return CGAL::sqrt(a); }
  static Exact from(double a) { return Exact(a); }
  static Exact max(const Exact& a, const Exact& b) { return a < b ? b : a; }
  static Exact min(const Exact& a, const Exact& b) { return b < a ? b : a; }
};

// The box's radius around its centre, exactly.
Exact exact_radius(const ReceiverBox& box) {
  const Exact dx = ExactOps::max(Exact(box.x_hi) - Exact(box.cx), Exact(box.cx) - Exact(box.x_lo));
  const Exact dy = ExactOps::max(Exact(box.y_hi) - Exact(box.cy), Exact(box.cy) - Exact(box.y_lo));
  return CGAL::sqrt(dx * dx + dy * dy);
}

}  // namespace

bool exactly_empty(const BandProblem& problem, const SignalData& signal, const std::vector<ReceiverBox>& boxes,
                   const kernel::Member<double>* guide, const std::vector<ConePiece>& pieces) {
  // CORE's own floating-point filters assume rounding to nearest.
  CGAL::Protect_FPU_rounding<true> nearest(CGAL_FE_TONEAREST);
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
