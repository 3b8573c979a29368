// The certificate behind every pruned box: the emptiness proof of the fast test, re-checked in
// interval arithmetic under protected rounding (CGAL::Interval_nt), and what the intervals cannot
// decide in exact arithmetic (band_exact.h). Compiled with -frounding-math.
#include "search/band_exact.h"
#include "search/band_kernel.h"
#include "search/band_linear.h"
#include "search/band_test.h"
#include "search/interval.h"
#include "search/ring_test.h"

#include <algorithm>
#include <vector>

namespace tdoa::search {
namespace {

Interval radius_interval(double x_lo, double x_hi, double y_lo, double y_hi, double cx, double cy) {
  const double dx = std::max((Interval(x_hi) - cx).sup(), (Interval(cx) - x_lo).sup());
  const double dy = std::max((Interval(y_hi) - cy).sup(), (Interval(cy) - y_lo).sup());
  return upward_sqrt(Interval(dx) * dx + Interval(dy) * dy);
}

constexpr int kExtraDepth = 6;  // a leaf the intervals cannot decide is split this much further
// Pieces still undecided then go to exact arithmetic (band_exact.h), unless there are more than
// this many: exact evaluation costs up to milliseconds a piece, and the box is kept instead.
constexpr std::size_t kMaxExactPieces = 16;

}  // namespace

double certified_radius(double x_lo, double x_hi, double y_lo, double y_hi, double cx, double cy) {
  CGAL::Protect_FPU_rounding<true> protect;
  return radius_interval(x_lo, x_hi, y_lo, y_hi, cx, cy).sup();
}

bool certainly_outside_extent(const ReceiverBox& box, double extent) {
  // Most boxes are clearly inside: decided in double without switching the rounding mode (the
  // margin far exceeds the few ulps by which the rounded squares can differ from the intervals').
  const double dx = box.x_lo > 0 ? box.x_lo : (box.x_hi < 0 ? -box.x_hi : 0.0);
  const double dy = box.y_lo > 0 ? box.y_lo : (box.y_hi < 0 ? -box.y_hi : 0.0);
  if (dx * dx + dy * dy < extent * extent * (1 - 1e-12)) return false;
  CGAL::Protect_FPU_rounding<true> protect;
  auto gap = [](double lo, double hi) { return lo > 0 ? Interval(lo) : (hi < 0 ? -Interval(hi) : Interval(0)); };
  const Interval gx = gap(box.x_lo, box.x_hi), gy = gap(box.y_lo, box.y_hi);
  return (gx * gx + gy * gy).inf() > (Interval(extent) * extent).sup();
}

bool certainly_apart(const ReceiverBox& a, const ReceiverBox& b, double distance) {
  return certainly_apart(PointBox{a.x_lo, a.x_hi, a.y_lo, a.y_hi}, PointBox{b.x_lo, b.x_hi, b.y_lo, b.y_hi},
                         distance);
}

bool certainly_too_close(const BandProblem& problem, const PlaneBox& a, const PlaneBox& b, double time_a,
                         double time_b, double w_a_hi, double w_b_lo) {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem);
  const Interval apart = c * (Interval(time_a) - Interval(time_b)) - Interval(2) * c * Interval(problem.eps) -
                         Interval(w_a_hi) + Interval(w_b_lo);
  if (!(apart.inf() > 0)) return false;
  // The farthest two points of the boxes are corners: their offsets along each axis.
  const Interval fx = CGAL::max(Interval(a.x_hi) - b.x_lo, Interval(b.x_hi) - a.x_lo);
  const Interval fy = CGAL::max(Interval(a.y_hi) - b.y_lo, Interval(b.y_hi) - a.y_lo);
  return (fx * fx + fy * fy).sup() < (apart * apart).inf();
}

bool certainly_too_far(const BandProblem& problem, const PlaneBox& a, const PlaneBox& b, double time_a,
                       double time_b, double w_a_lo, double w_b_lo) {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem);
  const Interval within = c * (Interval(time_a) + Interval(time_b)) + Interval(2) * c * Interval(problem.eps) -
                          Interval(w_a_lo) - Interval(w_b_lo);
  // The nearest two points of the boxes are apart by the gaps between them along each axis.
  const Interval gx = CGAL::max(CGAL::max(Interval(a.x_lo) - b.x_hi, Interval(b.x_lo) - a.x_hi), Interval(0));
  const Interval gy = CGAL::max(CGAL::max(Interval(a.y_lo) - b.y_hi, Interval(b.y_lo) - a.y_hi), Interval(0));
  const double most = within.sup();
  if (most < 0) return true;  // no distance is negative
  return (gx * gx + gy * gy).inf() > (Interval(most) * most).sup();
}

namespace {

using IntervalSignal = KernelSignal<Interval>;

// The signal in interval arithmetic (band_signal.h), each box's radius rounded up. Build and use
// under Protect_FPU_rounding.
IntervalSignal interval_signal(const BandProblem& problem, const SignalData& signal,
                               const std::vector<ReceiverBox>& boxes) {
  return kernel_signal<IntervalOps>(problem, signal, boxes, [](const ReceiverBox& box) {
    return radius_interval(box.x_lo, box.x_hi, box.y_lo, box.y_hi, box.cx, box.cy);
  });
}

// Re-checks the cones in intervals (bands, box test and linear relaxation, whose half-planes
// `guide`, the members in double, picks), splitting a piece they cannot decide up to kExtraDepth
// more times; calls undecided(piece) for each piece still undecided then, and stops if it says
// false.
template <class Cones, class Undecided>
void recheck_empty(const IntervalSignal& s, const kernel::Member<double>* guide, const Cones& cones,
                   Undecided undecided) {
  struct Piece {
    double t0, t1, rho0, rho1;
    int extra;
    const kernel::EmptyReason* reason;  // of the double pass; none for the pieces split here
  };
  std::vector<Piece> pieces;
  for (const auto& cone : cones) pieces.push_back({cone.t0, cone.t1, cone.rho0, cone.rho1, 0, &cone.reason});
  while (!pieces.empty()) {
    const Piece piece = pieces.back();
    pieces.pop_back();
    // The window's ends are exact doubles; the rigorous rho_max still bounds it from above.
    if (kernel::cone_is_empty_linear<IntervalOps, Interval>(s.bands, s.count, s.members, guide, piece.t0, piece.t1,
                                                            piece.rho0, std::min(piece.rho1, s.rho_max),
                                                            piece.reason)) {
      continue;
    }
    if (piece.extra >= kExtraDepth) {
      if (!undecided(ConePiece{piece.t0, piece.t1, piece.rho0, piece.rho1})) return;
      continue;
    }
    const double middle = 0.5 * (piece.t0 + piece.t1);
    pieces.push_back({piece.t0, middle, piece.rho0, piece.rho1, piece.extra + 1, nullptr});
    pieces.push_back({middle, piece.t1, piece.rho0, piece.rho1, piece.extra + 1, nullptr});
  }
}

}  // namespace

bool BandTester::certify_last_empty(const SignalData& signal, const std::vector<ReceiverBox>& boxes) const {
  CGAL::Protect_FPU_rounding<true> protect;
  const IntervalSignal s = interval_signal(problem_, signal, boxes);
  // Every leaf of the double proof must be empty for certain; undecided leaves get split a little,
  // and what the intervals still leave is decided in exact arithmetic.
  std::vector<ConePiece> undecided;
  recheck_empty(s, members_.data(), empty_leaves_, [&undecided](const ConePiece& piece) {
    undecided.push_back(piece);
    return undecided.size() <= kMaxExactPieces;
  });
  if (undecided.empty()) return true;
  if (!problem_.exact_fallback || undecided.size() > kMaxExactPieces) return false;
  return exactly_empty(problem_, signal, boxes, members_.data(), undecided);
}

bool BandTester::certify_last_empty_exactly(const SignalData& signal, const std::vector<ReceiverBox>& boxes) const {
  std::vector<ConePiece> pieces;
  for (const EmptyCone& leaf : empty_leaves_) pieces.push_back({leaf.t0, leaf.t1, leaf.rho0, leaf.rho1});
  return exactly_empty(problem_, signal, boxes, members_.data(), pieces);
}

PlaneBox region_hull(const SourceRegion& region) {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval alpha(region.box.x_lo, region.box.x_hi), beta(region.box.y_lo, region.box.y_hi);
  const Interval length2 = Interval(region.a) * region.a + Interval(region.b) * region.b;
  const Interval x = (alpha * region.a - beta * region.b) / length2, y = (alpha * region.b + beta * region.a) / length2;
  return {x.inf(), x.sup(), y.inf(), y.sup()};
}

namespace {

// The range of S . w over a cone's sector {C + rho e : e a unit direction of the cone [t0, t1],
// rho in [rho_lo, rho_hi]}. Over the cone (less than half a turn) e . w is least and greatest at
// its ends, unless w points into it (then it reaches |w|) or -w does (-|w|).
Interval sector_projection(const Interval& cx, const Interval& cy, double t0, double t1, double rho_lo, double rho_hi,
                           double wx, double wy) {
  const double length = upward_sqrt(Interval(wx) * wx + Interval(wy) * wy).sup();
  // The search's cones never cross a corner of the square (at most 45 degrees); a wider one gets
  // the whole circle's range rather than the ends' test below, which needs less than a half turn.
  if (!(t1 - t0 <= 2)) return cx * wx + cy * wy + Interval(rho_lo, rho_hi) * Interval(-length, length);
  double p0x, p0y, p1x, p1y;
  kernel::square_point(t0, &p0x, &p0y);
  kernel::square_point(t1, &p1x, &p1y);
  Interval n0, n1;
  upward_sqrt2(Interval(p0x) * p0x + Interval(p0y) * p0y, Interval(p1x) * p1x + Interval(p1y) * p1y, &n0, &n1);
  const Interval end0 = (Interval(p0x) * wx + Interval(p0y) * wy) / n0;
  const Interval end1 = (Interval(p1x) * wx + Interval(p1y) * wy) / n1;
  double lo = std::min(end0.inf(), end1.inf()), hi = std::max(end0.sup(), end1.sup());
  // w points into the cone when it lies counter-clockwise of p0 and clockwise of p1.
  const Interval after0 = Interval(p0x) * wy - Interval(p0y) * wx, before1 = Interval(wx) * p1y - Interval(wy) * p1x;
  if (after0.sup() >= 0 && before1.sup() >= 0) hi = std::max(hi, length);
  if (after0.inf() <= 0 && before1.inf() <= 0) lo = std::min(lo, -length);
  return cx * wx + cy * wy + Interval(rho_lo, rho_hi) * Interval(lo, hi);
}

}  // namespace

void sector_range(double cx, double cy, double t0, double t1, double rho_lo, double rho_hi, double wx, double wy,
                  double* lo, double* hi) {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval range = sector_projection(Interval(cx), Interval(cy), t0, t1, rho_lo, rho_hi, wx, wy);
  *lo = range.inf(), *hi = range.sup();
}

RegionVerdict BandTester::certify_region(const SignalData& signal, const std::vector<ReceiverBox>& boxes,
                                         SourceRegion* region) const {
  CGAL::Protect_FPU_rounding<true> protect;
  const IntervalSignal s = interval_signal(problem_, signal, boxes);
  PlaneBox hull{kernel::kInfinity, -kernel::kInfinity, kernel::kInfinity, -kernel::kInfinity};
  const double a = region->a, b = region->b;
  // Adds the sector of a cone unless the intervals prove it empty: its coordinates along t = (a, b)
  // and n = (-b, a).
  auto add = [&](double t0, double t1, double rho0, double rho1) {
    double box[4], rho[2];
    if (!kernel::cone_sector<IntervalOps, Interval>(s.bands, s.count, s.members, t0, t1, rho0, std::min(rho1, s.rho_max),
                                                    box, rho)) {
      return;
    }
    if (kernel::spread_is_empty<IntervalOps, Interval>(s.members, s.count + 1, box[0], box[1], box[2], box[3])) return;
    const Interval cx(s.members[0].cx), cy(s.members[0].cy);
    const Interval alpha = sector_projection(cx, cy, t0, t1, rho[0], rho[1], a, b);
    const Interval beta = sector_projection(cx, cy, t0, t1, rho[0], rho[1], -b, a);
    hull.x_lo = std::min(hull.x_lo, alpha.inf()), hull.x_hi = std::max(hull.x_hi, alpha.sup());
    hull.y_lo = std::min(hull.y_lo, beta.inf()), hull.y_hi = std::max(hull.y_hi, beta.sup());
  };
  for (const Cone& leaf : open_leaves_) add(leaf.t0, leaf.t1, leaf.rho0, leaf.rho1);
  // An empty cone the intervals cannot decide adds its sector: the region stays an enclosure.
  recheck_empty(s, members_.data(), empty_leaves_, [&add](const ConePiece& piece) {
    add(piece.t0, piece.t1, piece.rho0, piece.rho1);
    return true;
  });
  // Sources lie within the extent of receiver 1, the origin: |S . t| <= R |t|, likewise for n.
  const double r = (Interval(problem_.extent) * upward_sqrt(Interval(a) * a + Interval(b) * b)).sup();
  hull.x_lo = std::max(hull.x_lo, -r), hull.x_hi = std::min(hull.x_hi, r);
  hull.y_lo = std::max(hull.y_lo, -r), hull.y_hi = std::min(hull.y_hi, r);
  if (!(hull.x_lo <= hull.x_hi && hull.y_lo <= hull.y_hi)) return RegionVerdict::kEmpty;
  region->box = hull;
  return RegionVerdict::kFound;
}

}  // namespace tdoa::search
