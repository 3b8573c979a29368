// The certificate behind every pruned box: the emptiness proof of the fast test, re-checked in
// interval arithmetic under protected rounding (CGAL::Interval_nt). This is the only translation
// unit of the search that includes CGAL; it is compiled with -frounding-math.
#include "search/band_kernel.h"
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

bool BandTester::certify_last_empty(const SignalData& signal, const std::vector<ReceiverBox>& boxes) const {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem_);
  const Interval eps_len = c * Interval(problem_.eps);

  auto radius = [&](int receiver) {
    const ReceiverBox& box = boxes[static_cast<std::size_t>(receiver)];
    return radius_interval(box.x_lo, box.x_hi, box.y_lo, box.y_hi, box.cx, box.cy);
  };
  const int focus_index = signal.heard[0];
  const ReceiverBox& focus = boxes[static_cast<std::size_t>(focus_index)];
  const Interval focus_radius = radius(focus_index);
  const Interval focus_range = c * Interval(signal.time[0]);

  const int count = static_cast<int>(signal.heard.size()) - 1;
  std::vector<kernel::Member<Interval>> members(signal.heard.size());
  for (std::size_t k = 0; k < signal.heard.size(); ++k) {
    const ReceiverBox& box = boxes[static_cast<std::size_t>(signal.heard[k])];
    members[k] = {Interval(box.cx), Interval(box.cy), Interval(box.x_lo), Interval(box.x_hi),
                  Interval(box.y_lo), Interval(box.y_hi), c * Interval(signal.time[k]), eps_len,
                  radius(signal.heard[k])};
  }
  std::vector<kernel::Band<Interval>> bands(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    const int receiver = signal.heard[static_cast<std::size_t>(k) + 1];
    const ReceiverBox& other = boxes[static_cast<std::size_t>(receiver)];
    kernel::Band<Interval>& band = bands[static_cast<std::size_t>(k)];
    band.cx = Interval(other.cx) - focus.cx;
    band.cy = Interval(other.cy) - focus.cy;
    band.squared = CGAL::square(band.cx) + CGAL::square(band.cy);
    band.norm = CGAL::sqrt(band.squared);
    const Interval delta = c * Interval(signal.time[static_cast<std::size_t>(k) + 1]) - focus_range;
    const Interval tolerance = 2 * eps_len + radius(receiver) + focus_radius;
    band.a = delta - tolerance;
    band.b = delta + tolerance;
  }
  double rho_max = problem_.extent;
  if (focus_index != 0) {
    rho_max = (Interval(problem_.extent) + CGAL::sqrt(CGAL::square(Interval(focus.cx)) + CGAL::square(Interval(focus.cy))) +
               focus_radius).sup();
  }

  // Every leaf of the double proof must be empty for certain; undecided leaves get split a little.
  struct Piece {
    double t0, t1;
    int extra;
  };
  std::vector<Piece> pieces;
  for (const Cone& leaf : empty_leaves_) pieces.push_back({leaf.t0, leaf.t1, 0});
  while (!pieces.empty()) {
    const Piece piece = pieces.back();
    pieces.pop_back();
    if (kernel::cone_is_empty<IntervalOps, Interval>(bands, count, members, piece.t0, piece.t1, rho_max)) continue;
    if (piece.extra >= kExtraDepth) return false;
    const double middle = 0.5 * (piece.t0 + piece.t1);
    pieces.push_back({piece.t0, middle, piece.extra + 1});
    pieces.push_back({middle, piece.t1, piece.extra + 1});
  }
  return true;
}

}  // namespace tdoa::search
