// The certificate behind every pruned box: the emptiness proof of the fast test, re-checked in
// interval arithmetic under protected rounding (CGAL::Interval_nt). This is the only translation
// unit of the search that includes CGAL; it is compiled with -frounding-math.
#include "search/band_kernel.h"
#include "search/band_linear.h"
#include "search/band_test.h"
#include "search/interval.h"

#include <vector>

namespace tdoa::search {
namespace {

Interval radius_interval(double x_lo, double x_hi, double y_lo, double y_hi, double cx, double cy) {
  const double dx = std::max((Interval(x_hi) - cx).sup(), (Interval(cx) - x_lo).sup());
  const double dy = std::max((Interval(y_hi) - cy).sup(), (Interval(cy) - y_lo).sup());
  return CGAL::sqrt(Interval(dx) * dx + Interval(dy) * dy);
}

constexpr int kExtraDepth = 6;  // a leaf the intervals cannot decide is split this much further

}  // namespace

double certified_radius(double x_lo, double x_hi, double y_lo, double y_hi, double cx, double cy) {
  CGAL::Protect_FPU_rounding<true> protect;
  return radius_interval(x_lo, x_hi, y_lo, y_hi, cx, cy).sup();
}

bool certainly_outside_extent(const ReceiverBox& box, double extent) {
  CGAL::Protect_FPU_rounding<true> protect;
  auto gap = [](double lo, double hi) { return lo > 0 ? Interval(lo) : (hi < 0 ? -Interval(hi) : Interval(0)); };
  const Interval gx = gap(box.x_lo, box.x_hi), gy = gap(box.y_lo, box.y_hi);
  return (gx * gx + gy * gy).inf() > (Interval(extent) * extent).sup();
}

namespace {

// A signal's bands and members in interval arithmetic, with the unit conversion, c eps, the
// ranges and the radii enclosed rigorously. Build and use under Protect_FPU_rounding.
struct IntervalSignal {
  std::vector<kernel::Band<Interval>> bands;
  std::vector<kernel::Member<Interval>> members;
  int count = 0;
  double rho_max = 0;
};

IntervalSignal interval_signal(const BandProblem& problem, const SignalData& signal,
                               const std::vector<ReceiverBox>& boxes) {
  const Interval c = speed_per_unit(problem);
  const Interval eps_len = c * Interval(problem.eps);
  auto radius = [&](int receiver) {
    const ReceiverBox& box = boxes[static_cast<std::size_t>(receiver)];
    return radius_interval(box.x_lo, box.x_hi, box.y_lo, box.y_hi, box.cx, box.cy);
  };
  const int focus_index = signal.heard[0];
  const ReceiverBox& focus = boxes[static_cast<std::size_t>(focus_index)];
  const Interval focus_radius = radius(focus_index);
  const Interval focus_range = c * Interval(signal.time[0]);

  IntervalSignal result;
  result.count = static_cast<int>(signal.heard.size()) - 1;
  result.members.resize(signal.heard.size());
  for (std::size_t k = 0; k < signal.heard.size(); ++k) {
    const ReceiverBox& box = boxes[static_cast<std::size_t>(signal.heard[k])];
    result.members[k] = {Interval(box.cx), Interval(box.cy), Interval(box.x_lo), Interval(box.x_hi),
                         Interval(box.y_lo), Interval(box.y_hi), c * Interval(signal.time[k]), eps_len,
                         radius(signal.heard[k])};
  }
  result.bands.resize(static_cast<std::size_t>(result.count));
  for (int k = 0; k < result.count; ++k) {
    const int receiver = signal.heard[static_cast<std::size_t>(k) + 1];
    const ReceiverBox& other = boxes[static_cast<std::size_t>(receiver)];
    kernel::Band<Interval>& band = result.bands[static_cast<std::size_t>(k)];
    band.cx = Interval(other.cx) - focus.cx;
    band.cy = Interval(other.cy) - focus.cy;
    band.squared = CGAL::square(band.cx) + CGAL::square(band.cy);
    band.norm = CGAL::sqrt(band.squared);
    const Interval delta = c * Interval(signal.time[static_cast<std::size_t>(k) + 1]) - focus_range;
    const Interval tolerance = 2 * eps_len + radius(receiver) + focus_radius;
    band.a = delta - tolerance;
    band.b = delta + tolerance;
  }
  result.rho_max = problem.extent;
  if (focus_index != 0) {
    result.rho_max = (Interval(problem.extent) +
                      CGAL::sqrt(CGAL::square(Interval(focus.cx)) + CGAL::square(Interval(focus.cy))) + focus_radius)
                         .sup();
  }
  return result;
}

// Re-checks the cones in intervals (bands, box test and linear relaxation, whose half-planes
// `guide`, the members in double, picks), splitting a piece they cannot decide up to kExtraDepth
// more times; calls undecided(t0, t1) for each piece still undecided then, and stops if it says
// false.
template <class Cones, class Undecided>
void recheck_empty(const IntervalSignal& s, const kernel::Member<double>* guide, const Cones& cones,
                   Undecided undecided) {
  struct Piece {
    double t0, t1, rho0, rho1;
    int extra;
  };
  std::vector<Piece> pieces;
  for (const auto& cone : cones) pieces.push_back({cone.t0, cone.t1, cone.rho0, cone.rho1, 0});
  while (!pieces.empty()) {
    const Piece piece = pieces.back();
    pieces.pop_back();
    // The window's ends are exact doubles; the rigorous rho_max still bounds it from above.
    if (kernel::cone_is_empty_linear<IntervalOps, Interval>(s.bands, s.count, s.members, guide, piece.t0, piece.t1,
                                                            piece.rho0, std::min(piece.rho1, s.rho_max))) {
      continue;
    }
    if (piece.extra >= kExtraDepth) {
      if (!undecided(piece.t0, piece.t1)) return;
      continue;
    }
    const double middle = 0.5 * (piece.t0 + piece.t1);
    pieces.push_back({piece.t0, middle, piece.rho0, piece.rho1, piece.extra + 1});
    pieces.push_back({middle, piece.t1, piece.rho0, piece.rho1, piece.extra + 1});
  }
}

}  // namespace

bool BandTester::certify_last_empty(const SignalData& signal, const std::vector<ReceiverBox>& boxes) const {
  CGAL::Protect_FPU_rounding<true> protect;
  const IntervalSignal s = interval_signal(problem_, signal, boxes);
  // Every leaf of the double proof must be empty for certain; undecided leaves get split a little.
  bool certain = true;
  recheck_empty(s, members_.data(), empty_leaves_, [&certain](double, double) { return certain = false; });
  return certain;
}

RegionVerdict BandTester::certify_region(const SignalData& signal, const std::vector<ReceiverBox>& boxes,
                                         PlaneBox* region) const {
  CGAL::Protect_FPU_rounding<true> protect;
  const IntervalSignal s = interval_signal(problem_, signal, boxes);
  PlaneBox hull{kernel::kInfinity, -kernel::kInfinity, kernel::kInfinity, -kernel::kInfinity};
  // Adds the sector of a cone unless the intervals prove it empty.
  auto add = [&](double t0, double t1) {
    double box[4];
    if (!kernel::cone_sector<IntervalOps, Interval>(s.bands, s.count, s.members, t0, t1, 0.0, s.rho_max, box)) return;
    if (kernel::spread_is_empty<IntervalOps, Interval>(s.members, s.count + 1, box[0], box[1], box[2], box[3])) return;
    hull.x_lo = std::min(hull.x_lo, box[0]), hull.x_hi = std::max(hull.x_hi, box[1]);
    hull.y_lo = std::min(hull.y_lo, box[2]), hull.y_hi = std::max(hull.y_hi, box[3]);
  };
  for (const Cone& leaf : open_leaves_) add(leaf.t0, leaf.t1);
  // An empty cone the intervals cannot decide adds its sector: the region stays an enclosure.
  recheck_empty(s, members_.data(), empty_leaves_, [&add](double t0, double t1) {
    add(t0, t1);
    return true;
  });
  // Sources lie within the extent of receiver 1, the origin.
  const double r = problem_.extent;
  hull.x_lo = std::max(hull.x_lo, -r), hull.x_hi = std::min(hull.x_hi, r);
  hull.y_lo = std::max(hull.y_lo, -r), hull.y_hi = std::min(hull.y_hi, r);
  if (!(hull.x_lo <= hull.x_hi && hull.y_lo <= hull.y_hi)) return RegionVerdict::kEmpty;
  *region = hull;
  return RegionVerdict::kFound;
}

}  // namespace tdoa::search
