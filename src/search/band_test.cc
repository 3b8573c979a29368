#include "search/band_test.h"

#include "search/band_kernel.h"
#include "search/band_linear.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace tdoa::search {
namespace {

constexpr int kMaxConeDepth = 12;      // below 2^-12 of a side, give up and keep the box
constexpr int kInitialCones = 8;       // half-sides of the square: 45 degrees each
constexpr std::size_t kMaxRegionCones = 32;  // source_region gives up beyond this many open cones
constexpr int kMendSteps = 5;           // Newton steps that try to mend an inherited source
constexpr double kMendOvershoot = 2.0;  // each aims at minus the gap: past zero, into the tolerance
// Cones this deep and deeper also try the linear relaxation (band_linear.h) before they are split:
// wider sectors are rarely decided by it (curvature), and it costs several cone tests.
constexpr int kLinearFromDepth = 4;
// From this depth on, an undecided cone whose sector is longer along its rays than across is split
// in distance from the focus rather than in direction: with wide cells the bands leave long thin
// sectors, whose bounds over the whole length stay loose however narrow the directions get.
constexpr int kRadialFromDepth = 4;

using kernel::Band;
using kernel::DoubleOps;

using kernel::Member;

// Every heard receiver with its range and tolerance; the focus first. Sources lie within `reach`
// of every receiver (the diameter, or infinity).
void make_members(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double eps_len, double reach,
                  Member<double>* members) {
  for (std::size_t k = 0; k < signal.heard.size(); ++k) {
    const ReceiverBox& box = boxes[static_cast<std::size_t>(signal.heard[k])];
    members[k] = {box.cx,          box.cy,  box.x_lo,  box.x_hi,  box.y_lo, box.y_hi,
                  signal.range[k], eps_len, box.radius, reach};
  }
}

// Bands of the signal around its focus, in double precision.
int make_bands(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double eps_len,
               Band<double>* bands) {
  const ReceiverBox& focus = boxes[static_cast<std::size_t>(signal.heard[0])];
  const int count = static_cast<int>(signal.heard.size()) - 1;
  for (int k = 0; k < count; ++k) {
    const ReceiverBox& other = boxes[static_cast<std::size_t>(signal.heard[static_cast<std::size_t>(k) + 1])];
    Band<double>& band = bands[k];
    band.cx = other.cx - focus.cx;
    band.cy = other.cy - focus.cy;
    band.squared = band.cx * band.cx + band.cy * band.cy;
    band.norm = std::sqrt(band.squared);
    const double delta = signal.range[static_cast<std::size_t>(k) + 1] - signal.range[0];
    const double tolerance = 2 * eps_len + other.radius + focus.radius;
    band.a = delta - tolerance;
    band.b = delta + tolerance;
  }
  return count;
}

double rho_max_of(const SignalData& signal, const std::vector<ReceiverBox>& boxes, const BandProblem& problem) {
  // Sources lie within the extent of receiver 1 (the origin), so |S - F| <= extent + |F|, and
  // within the diameter of the focus's receiver.
  const ReceiverBox& focus = boxes[static_cast<std::size_t>(signal.heard[0])];
  const double by_diameter = problem.diameter + focus.radius;
  if (signal.heard[0] == 0) return std::min(problem.extent, by_diameter);
  return std::min(problem.extent + std::sqrt(focus.cx * focus.cx + focus.cy * focus.cy) + focus.radius, by_diameter);
}

// The least and greatest distance from (x, y) to the box [x_lo, x_hi] x [y_lo, y_hi].
inline void box_reach(double x_lo, double x_hi, double y_lo, double y_hi, double x, double y, double* near,
                      double* far) {
  const double gx = std::max({x_lo - x, x - x_hi, 0.0}), gy = std::max({y_lo - y, y - y_hi, 0.0});
  const double fx = std::max(x_hi - x, x - x_lo), fy = std::max(y_hi - y, y - y_lo);
  kernel::two_roots(gx * gx + gy * gy, fx * fx + fy * fy, near, far);
}

// Whether an emission time fits every receiver for a source at (x, y), with the distances to the
// receivers' boxes: the exact condition. `box(k)` points to receiver k's x_lo, which x_hi, y_lo and
// y_hi follow; `range(k)` is its range; the tolerance `tau` and the `reach` are common to all. No
// exit at the first receiver that leaves no emission time, and two receivers per packed SSE2
// instruction (an odd last one in both lanes: max and min do not mind a repeat): on
// `tdoa-bench band` (inherited points, every one feasible) about 1.3 times faster than that loop
// with its exits, and the same doubles, so the same verdicts.
template <class BoxOf, class RangeOf>
bool emission_fits(std::size_t count, const BoxOf& box, const RangeOf& range, double tau, double reach, double x,
                   double y) {
  if (!(std::isfinite(x) && std::isfinite(y))) return false;
#if defined(__SSE2__)
  const __m128d px = _mm_set1_pd(x), py = _mm_set1_pd(y), cap = _mm_set1_pd(reach), tolerance = _mm_set1_pd(tau);
  __m128d late = _mm_set1_pd(-kernel::kInfinity), early = _mm_set1_pd(kernel::kInfinity), near_most = _mm_setzero_pd();
  for (std::size_t k = 0; k < count; k += 2) {
    const std::size_t l = k + 1 < count ? k + 1 : k;  // an odd last receiver in both lanes
    __m128d near, far;
    kernel::box_distances(kernel::box_lanes(box(k), box(l)), px, px, py, py, &near, &far);
    far = _mm_min_pd(far, cap);
    const __m128d d = _mm_set_pd(range(l), range(k));
    near_most = _mm_max_pd(near_most, near);
    late = _mm_max_pd(late, _mm_sub_pd(_mm_sub_pd(d, tolerance), far));
    early = _mm_min_pd(early, _mm_sub_pd(_mm_add_pd(d, tolerance), near));
  }
  return kernel::lane_max(near_most) <= reach && kernel::lane_max(late) <= kernel::lane_min(early);
#else
  double latest = -kernel::kInfinity, earliest = kernel::kInfinity, nearest = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double* r = box(k);
    double near, far;
    box_reach(r[0], r[1], r[2], r[3], x, y, &near, &far);
    nearest = std::max(nearest, near);
    latest = std::max(latest, range(k) - tau - std::min(far, reach));
    earliest = std::min(earliest, range(k) + tau - near);
  }
  return nearest <= reach && latest <= earliest;
#endif
}

// Receivers' boxes are read from their x_lo on.
static_assert(offsetof(ReceiverBox, x_hi) == offsetof(ReceiverBox, x_lo) + sizeof(double) &&
              offsetof(ReceiverBox, y_lo) == offsetof(ReceiverBox, x_lo) + 2 * sizeof(double) &&
              offsetof(ReceiverBox, y_hi) == offsetof(ReceiverBox, x_lo) + 3 * sizeof(double));
static_assert(offsetof(Member<double>, x_hi) == offsetof(Member<double>, x_lo) + sizeof(double) &&
              offsetof(Member<double>, y_lo) == offsetof(Member<double>, x_lo) + 2 * sizeof(double) &&
              offsetof(Member<double>, y_hi) == offsetof(Member<double>, x_lo) + 3 * sizeof(double));

// Whether an emission time fits every receiver for a source at (x, y). With `central`, distances
// are taken to the boxes' centres give or take their radii: looser, so that the point found stays
// central; it seeds representatives. Otherwise to the boxes themselves, the exact condition, which
// leaves more cells to the cone proofs and so prunes more. Every member has the same tolerance and
// reach (make_members).
bool point_explains(int count, const Member<double>* members, double x, double y, bool central) {
  if (!central) {
    return emission_fits(
        static_cast<std::size_t>(count) + 1, [members](std::size_t k) { return &members[k].x_lo; },
        [members](std::size_t k) { return members[k].d; }, members[0].tau, members[0].reach, x, y);
  }
  double latest = -kernel::kInfinity, earliest = kernel::kInfinity;
  for (int i = 0; i <= count; ++i) {
    const Member<double>& r = members[i];
    const double dx = r.cx - x, dy = r.cy - y;
    const double near = std::sqrt(dx * dx + dy * dy) - r.radius;
    if (near > r.reach) return false;
    const double far = std::min(near + 2 * r.radius, r.reach);
    latest = std::max(latest, r.d - r.tau - far);
    earliest = std::min(earliest, r.d + r.tau - near);
    if (latest > earliest) return false;
  }
  return latest <= earliest;  // false for NaN
}

// point_explains(..., central = false) straight from the boxes, without making members: the
// exact condition at a source inherited from the parent cell, the test's most frequent question.
bool boxes_explain(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double eps_len, double reach,
                   double x, double y) {
  const int* heard = signal.heard.data();
  const double* range = signal.range.data();
  return emission_fits(
      signal.heard.size(), [&boxes, heard](std::size_t k) { return &boxes[static_cast<std::size_t>(heard[k])].x_lo; },
      [range](std::size_t k) { return range[k]; }, eps_len, reach, x, y);
}

// The least and greatest distances from (x, y) to receiver k's box (x_lo, x_hi, y_lo, y_hi from
// box(k) on), for k < count: two receivers per packed SSE2 instruction, the same doubles as
// box_reach (and as kernel::box_offsets with kernel::two_roots).
template <class BoxOf>
void box_reach_all(std::size_t count, const BoxOf& box, double x, double y, double* near, double* far) {
  std::size_t k = 0;
#if defined(__SSE2__)
  const __m128d px = _mm_set1_pd(x), py = _mm_set1_pd(y);
  for (; k + 1 < count; k += 2) {
    __m128d n, f;
    kernel::box_distances(kernel::box_lanes(box(k), box(k + 1)), px, px, py, py, &n, &f);
    _mm_storeu_pd(near + k, n), _mm_storeu_pd(far + k, f);
  }
#endif
  for (; k < count; ++k) {
    const double* r = box(k);
    box_reach(r[0], r[1], r[2], r[3], x, y, &near[k], &far[k]);
  }
}

// How far the source (x, y) is from explaining the signal with the exact condition: the latest
// earliest emission less the earliest latest one, or where larger how far the source is beyond
// `reach` of a receiver's box (at most 0: it explains it), and the gradient of that in (x, y)
// (from the receivers that set it, the first on ties; zero where it is not smooth). Only the
// distances are taken for every receiver; the offsets behind the gradient only for those that
// set it (the same doubles: kernel::box_offsets).
double emission_gap(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double eps_len, double reach,
                    double x, double y, double* gx, double* gy) {
  const std::size_t count = signal.heard.size();
  constexpr std::size_t kOnStack = 32;
  double near_on_stack[kOnStack], far_on_stack[kOnStack];
  std::vector<double> on_heap(count > kOnStack ? 2 * count : 0);
  double* near = count > kOnStack ? on_heap.data() : near_on_stack;
  double* far = count > kOnStack ? on_heap.data() + count : far_on_stack;
  const int* heard = signal.heard.data();
  const auto box_of = [&boxes, heard](std::size_t k) { return &boxes[static_cast<std::size_t>(heard[k])].x_lo; };
  box_reach_all(count, box_of, x, y, near, far);
  double latest = -kernel::kInfinity, earliest = kernel::kInfinity, beyond = -kernel::kInfinity;
  std::size_t late = 0, early = 0, far_out = 0;
  for (std::size_t k = 0; k < count; ++k) {
    const double lower = signal.range[k] - eps_len - std::min(far[k], reach);
    const double upper = signal.range[k] + eps_len - near[k];
    if (lower > latest) latest = lower, late = k;
    if (upper < earliest) earliest = upper, early = k;
    if (near[k] - reach > beyond) beyond = near[k] - reach, far_out = k;
  }
  // Unit vectors from the receivers' nearest points and farthest corners to the source, where
  // the distance moves with it (not where it is capped at the reach).
  const auto away = [](double dx, double dy, double length, double* ux, double* uy) {
    *ux = length > 0 ? dx / length : 0, *uy = length > 0 ? dy / length : 0;
  };
  // Receiver k's offsets from its nearest point (nearest = true) or its farthest corner.
  const auto offset = [&box_of, x, y](std::size_t k, bool nearest, double* dx, double* dy) {
    const double* r = box_of(k);
    double nx, ny, fx, fy;
    kernel::box_offsets(r[0], r[1], r[2], r[3], x, y, &nx, &ny, &fx, &fy);
    *dx = nearest ? nx : fx, *dy = nearest ? ny : fy;
  };
  double dx, dy;
  if (beyond > 0 && beyond > latest - earliest) {
    offset(far_out, true, &dx, &dy);
    away(dx, dy, near[far_out], gx, gy);
    return beyond;
  }
  double late_x = 0, late_y = 0, early_x, early_y;
  if (!(far[late] > reach)) {
    offset(late, false, &dx, &dy);
    away(dx, dy, far[late], &late_x, &late_y);
  }
  offset(early, true, &dx, &dy);
  away(dx, dy, near[early], &early_x, &early_y);
  *gx = early_x - late_x, *gy = early_y - late_y;
  return latest - earliest;
}

// Up to kMendSteps Newton steps on the emission gap from (x, y), each aimed past a gap of zero
// into the tolerance; true, with (x, y) there, as soon as a point within the extent explains the
// signal. A gap of at most 0 is the exact condition of boxes_explain (same distances; the sign of
// a difference of doubles is exact), so each point is evaluated once.
bool mend(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double eps_len, double reach,
          double extent2, double* x, double* y) {
  for (int step = 0;; ++step) {
    double gx, gy;
    const double gap = emission_gap(signal, boxes, eps_len, reach, *x, *y, &gx, &gy);
    if (step > 0 && gap <= 0) return *x * *x + *y * *y <= extent2;
    const double norm2 = gx * gx + gy * gy;
    if (step == kMendSteps || !(gap > 0) || !(norm2 > 1e-12)) return false;
    const double scale = kMendOvershoot * gap / norm2;
    *x -= scale * gx, *y -= scale * gy;
  }
}

// A source along direction t that satisfies the exact condition for every receiver: among a few
// points of the stretch of rho that the focus bands allow, the first where an emission time fits.
bool feasible_point(const Band<double>* bands, int count, const Member<double>* members, double t,
                    double rho_max, double* sx, double* sy, bool central = false, double rho_min = 0) {
  double px, py;
  kernel::square_point(t, &px, &py);
  const double norm = std::sqrt(px * px + py * py);
  const double ex = px / norm, ey = py / norm;
  double lower = rho_min, upper = rho_max;
  for (int k = 0; k < count; ++k) {
    const double q = bands[k].cx * ex + bands[k].cy * ey;
    lower = std::max(lower, kernel::rho_lower<DoubleOps>(bands[k], q));
    upper = std::min(upper, kernel::rho_upper<DoubleOps>(bands[k], q));
    if (lower > upper) return false;
  }
  for (const double share : {0.5, 0.25, 0.75, 0.0, 1.0}) {
    const double rho = lower + share * (upper - lower);
    const double x = members[0].cx + rho * ex, y = members[0].cy + rho * ey;
    if (point_explains(count, members, x, y, central)) {
      *sx = x, *sy = y;
      return true;
    }
  }
  return false;
}

// The direction parameter t in [0, 8) of the direction (dx, dy) (not both zero): the inverse of
// kernel::square_point up to scale.
double square_parameter(double dx, double dy) {
  const double scale = std::max(std::abs(dx), std::abs(dy));
  const double x = dx / scale, y = dy / scale;
  if (std::abs(dx) >= std::abs(dy)) return dx > 0 ? 1 + y : 4 + (1 - y);  // sides 0, 2
  return dy > 0 ? 2 + (1 - x) : 6 + (x + 1);                                             // sides 1, 3
}

// Whether the cone certainly holds no source within [rho_min, rho_max] of the focus, in double
// precision: the bands and the box test (band_kernel.h), and from kLinearFromDepth on the linear
// relaxation too, which otherwise may leave in *candidate a source that satisfies it (NaN if
// none). Writes the sector's bounding box to `box` and its distances to `rho_range` when the
// bands leave one, and when the cone is empty, which step showed it to `reason`.
bool cone_is_empty(const Band<double>* bands, int count, const Member<double>* members, double t0, double t1,
                   int depth, double rho_min, double rho_max, double* box, double* rho_range, double* candidate,
                   kernel::EmptyReason* reason) {
  candidate[0] = candidate[1] = std::nan("");
  reason->step = kernel::EmptyStep::kBands;
  if (!kernel::cone_sector<DoubleOps, double>(bands, count, members, t0, t1, rho_min, rho_max, box, rho_range)) {
    return true;
  }
  reason->step = kernel::EmptyStep::kSpread;
  if (kernel::spread_is_empty<DoubleOps, double>(members, count + 1, box[0], box[1], box[2], box[3])) return true;
  if (depth < kLinearFromDepth) return false;
  kernel::LinearPiece<DoubleOps, double> piece;
  kernel::linear_relaxation<DoubleOps, double>(members, count + 1, box[0], box[1], box[2], box[3], &piece);
  double offset[2];
  reason->step = kernel::EmptyStep::kLinear;
  if (kernel::clip_is_empty(piece, &reason->farkas, offset)) return true;
  candidate[0] = piece.s0x + offset[0], candidate[1] = piece.s0y + offset[1];
  return false;
}

}  // namespace

bool centre_source(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* x, double* y) {
  const std::size_t heard = signal.heard.size();
  if (heard < 4) return false;
  const ReceiverBox& focus = boxes[static_cast<std::size_t>(signal.heard[0])];
  // Normal equations N z = v of the rows (u_x, u_y, delta) . z = (|u|^2 - delta^2) / 2, u = C_i - C_F
  // (for three rows the same solution as the square system).
  double n[3][3] = {}, v[3] = {};
  for (std::size_t k = 1; k < heard; ++k) {
    const ReceiverBox& b = boxes[static_cast<std::size_t>(signal.heard[k])];
    const double row[3] = {b.cx - focus.cx, b.cy - focus.cy, signal.range[k] - signal.range[0]};
    const double rhs = 0.5 * (row[0] * row[0] + row[1] * row[1] - row[2] * row[2]);
    for (int a = 0; a < 3; ++a) {
      v[a] += row[a] * rhs;
      for (int c = 0; c < 3; ++c) n[a][c] += row[a] * row[c];
    }
  }
  // Cramer's rule for the first two unknowns (the source's offset from the focus).
  const double m0 = n[1][1] * n[2][2] - n[1][2] * n[2][1];
  const double m1 = n[1][0] * n[2][2] - n[1][2] * n[2][0];
  const double m2 = n[1][0] * n[2][1] - n[1][1] * n[2][0];
  const double det = n[0][0] * m0 - n[0][1] * m1 + n[0][2] * m2;
  if (!(std::abs(det) > 1e-14 * (n[0][0] * n[1][1] * n[2][2] + 1e-300))) return false;
  const double dx = (v[0] * m0 - n[0][1] * (v[1] * n[2][2] - n[1][2] * v[2]) + n[0][2] * (v[1] * n[2][1] - n[1][1] * v[2])) / det;
  const double dy = (n[0][0] * (v[1] * n[2][2] - n[1][2] * v[2]) - v[0] * m1 + n[0][2] * (n[1][0] * v[2] - v[1] * n[2][0])) / det;
  *x = focus.cx + dx, *y = focus.cy + dy;
  return std::isfinite(*x) && std::isfinite(*y);
}

int BandTester::prepare(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* rho_max) {
  const std::size_t heard = signal.heard.size();
  if (bands_.size() < heard) bands_.resize(heard), members_.resize(heard);
  const double eps_len = problem_.speed_per_unit * problem_.eps;
  make_members(signal, boxes, eps_len, problem_.diameter, members_.data());
  *rho_max = rho_max_of(signal, boxes, problem_);
  return make_bands(signal, boxes, eps_len, bands_.data());
}

Verdict BandTester::test(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* witness,
                         double* point) {
  // The source that explained the signal in the parent cell often still does (sources lie within
  // the extent of receiver 1, the origin); checked here, before the search of directions, which
  // keeps the most frequent answer out of that large function.
  const bool usable = point && point[0] * point[0] + point[1] * point[1] <= problem_.extent * problem_.extent;
  if (usable &&
      boxes_explain(signal, boxes, problem_.speed_per_unit * problem_.eps, problem_.diameter, point[0], point[1])) {
    last_x_ = point[0], last_y_ = point[1];
    return Verdict::kFeasible;
  }
  const Verdict verdict = search(signal, boxes, witness, usable ? point : nullptr);
  if (point && verdict == Verdict::kFeasible) point[0] = last_x_, point[1] = last_y_;
  return verdict;
}

Verdict BandTester::search(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* witness,
                           const double* point) {
  // Where the inherited source (within the extent; test() checked it) no longer explains the
  // signal, a few Newton steps on the emission gap usually bring it back into the child's
  // tolerance, which spares the search of directions.
  const double eps_len = problem_.speed_per_unit * problem_.eps;
  const double extent2 = problem_.extent * problem_.extent;
  if (point) {
    double x = point[0], y = point[1];
    if (mend(signal, boxes, eps_len, problem_.diameter, extent2, &x, &y)) {
      last_x_ = x, last_y_ = y;
      return Verdict::kFeasible;
    }
  }
  const int count = static_cast<int>(signal.heard.size()) - 1;
  if (members_.size() < signal.heard.size()) bands_.resize(signal.heard.size()), members_.resize(signal.heard.size());
  Member<double>* m = members_.data();
  make_members(signal, boxes, eps_len, problem_.diameter, m);
  const double rho_max = rho_max_of(signal, boxes, problem_);
  make_bands(signal, boxes, eps_len, bands_.data());
  Band<double>* b = bands_.data();

  double x, y;
  if (feasible_point(b, count, m, *witness, rho_max, &x, &y)) {
    last_x_ = x, last_y_ = y;
    return Verdict::kFeasible;
  }
  // Then the source that would explain the signal exactly with the receivers at their boxes'
  // centres, mended the same way: on exact and jittered m = 10 to 40 instances it explained the
  // signal in a third to a half of the tests that would otherwise search directions. Where it
  // does not, its direction is still where the search of directions starts.
  // The direction parameter of (px, py) seen from the focus; `otherwise` at the focus itself.
  const auto direction_of = [m](double px, double py, double otherwise) {
    return px != m[0].cx || py != m[0].cy ? square_parameter(px - m[0].cx, py - m[0].cy) : otherwise;
  };
  double start = *witness;
  const bool centred = centre_source(signal, boxes, &x, &y);
  if (centred) start = direction_of(x, y, start);
  if (centred && x * x + y * y <= extent2 &&
      (boxes_explain(signal, boxes, eps_len, problem_.diameter, x, y) ||
       mend(signal, boxes, eps_len, problem_.diameter, extent2, &x, &y))) {
    *witness = direction_of(x, y, *witness);
    last_x_ = x, last_y_ = y;
    return Verdict::kFeasible;
  }

  stack_.clear();
  empty_leaves_.clear();
  // The cone holding that direction (else the inherited one) first, then its neighbours outwards:
  // a feasible direction, if any, is most likely near it.
  const int home = std::clamp(static_cast<int>(start), 0, kInitialCones - 1);
  for (int k = kInitialCones - 1; k >= 0; --k) {
    // k = 0 is popped first: home, then home + 1, home - 1, home + 2, ...
    const int step = (k + 1) / 2 * (k % 2 == 1 ? 1 : -1);
    const int c = ((home + step) % kInitialCones + kInitialCones) % kInitialCones;
    stack_.push_back({c * 1.0, c + 1.0, 0});
  }
  while (!stack_.empty()) {
    const Cone cone = stack_.back();
    stack_.pop_back();
    double candidate[2];
    double box[4], rho[2];
    kernel::EmptyReason reason;
    if (cone_is_empty(b, count, m, cone.t0, cone.t1, cone.depth, cone.rho0, std::min(cone.rho1, rho_max), box, rho,
                      candidate, &reason)) {
      empty_leaves_.push_back({cone.t0, cone.t1, cone.rho0, cone.rho1, reason});
      continue;
    }
    // The relaxation's own solution first (within the extent, like every source): it often
    // explains the signal where the rays miss, which spares splitting the cone.
    const double dx = candidate[0] - m[0].cx, dy = candidate[1] - m[0].cy;
    if ((dx != 0 || dy != 0) && dx * dx + dy * dy <= rho_max * rho_max &&
        point_explains(count, m, candidate[0], candidate[1], false)) {
      *witness = square_parameter(dx, dy);
      last_x_ = candidate[0], last_y_ = candidate[1];
      return Verdict::kFeasible;
    }
    const double middle = 0.5 * (cone.t0 + cone.t1);
    if (feasible_point(b, count, m, middle, std::min(cone.rho1, rho_max), &x, &y, false, cone.rho0)) {
      *witness = middle;
      last_x_ = x, last_y_ = y;
      return Verdict::kFeasible;
    }
    if (cone.depth >= kMaxConeDepth) return Verdict::kUnknown;
    // The sector spans (t1 - t0) * pi / 4 radians, roughly, at distance up to rho[1].
    if (cone.depth >= kRadialFromDepth && rho[1] - rho[0] > (cone.t1 - cone.t0) * 0.785 * rho[1]) {
      // The two windows tile the cone's own (not the double-precision [rho[0], rho[1]]), so the
      // certificate's pieces cover everything the cone covered.
      const double split = 0.5 * (rho[0] + rho[1]);
      stack_.push_back({cone.t0, cone.t1, cone.depth + 1, split, cone.rho1});
      stack_.push_back({cone.t0, cone.t1, cone.depth + 1, cone.rho0, split});
      continue;
    }
    // The half nearer the inherited direction is searched first.
    const Cone low{cone.t0, middle, cone.depth + 1, cone.rho0, cone.rho1};
    const Cone high{middle, cone.t1, cone.depth + 1, cone.rho0, cone.rho1};
    const bool high_first = start >= middle;
    stack_.push_back(high_first ? low : high);
    stack_.push_back(high_first ? high : low);
  }
  return Verdict::kEmpty;
}

bool BandTester::cones_towards(const PlaneBox& within, double fx, double fy) {
  // The directions from the focus to the box span its corners' (less than half a turn when the
  // focus lies outside it), the distances its nearest and farthest points. Both are widened far
  // beyond their rounding (a few units in the last place), so the cones cover every direction
  // and distance to the box; a cone never crosses a corner of the square (band_kernel.h).
  if (!(within.x_lo <= within.x_hi && within.y_lo <= within.y_hi)) return false;
  double near, far;
  box_reach(within.x_lo, within.x_hi, within.y_lo, within.y_hi, fx, fy, &near, &far);
  const double size = std::max(within.x_hi - within.x_lo, within.y_hi - within.y_lo);
  if (!(near > 1e-6 * size) || !std::isfinite(near + size)) return false;  // the focus is at or in the box
  double t[4];
  const double xs[2] = {within.x_lo, within.x_hi}, ys[2] = {within.y_lo, within.y_hi};
  for (int k = 0; k < 4; ++k) t[k] = square_parameter(xs[k & 1] - fx, ys[k >> 1] - fy);
  double lo = *std::min_element(t, t + 4), hi = *std::max_element(t, t + 4);
  if (hi - lo > 4) {  // the box straddles t = 0: count the small parameters a turn later
    for (double& value : t) value += value < 4 ? 8 : 0;
    lo = *std::min_element(t, t + 4), hi = *std::max_element(t, t + 4);
  }
  constexpr double kSlack = 1e-9;
  lo -= kSlack, hi += kSlack;
  const double rho0 = near * (1 - 1e-12), rho1 = far * (1 + 1e-12);
  if (hi - lo >= 4) return false;
  // Split at the corners of the square (integer parameters), a turn taken modulo 8; the first
  // cone ends on top of the stack.
  const std::size_t below = stack_.size();
  for (double start = lo; start < hi;) {
    const double end = std::min(hi, std::floor(start) + 1);
    double t0 = start, t1 = end;
    if (t0 < 0) t0 += 8, t1 += 8;
    if (t0 >= 8) t0 -= 8, t1 -= 8;
    stack_.push_back({t0, t1, kLinearFromDepth, rho0, rho1});
    start = end;
  }
  std::reverse(stack_.begin() + static_cast<std::ptrdiff_t>(below), stack_.end());
  return true;
}

RegionVerdict BandTester::source_region(const SignalData& signal, const std::vector<ReceiverBox>& boxes,
                                        SourceRegion* region, const SourceRegion* within) {
  double rho_max;
  const int count = prepare(signal, boxes, &rho_max);
  Band<double>* b = bands_.data();
  Member<double>* m = members_.data();
  // A cone is fine enough once its sector is no wider across than the receiver boxes.
  double scale = 0;
  for (int k = 0; k <= count; ++k) scale = std::max(scale, m[k].radius);

  stack_.clear();
  empty_leaves_.clear();
  open_leaves_.clear();
  int max_depth = kMaxConeDepth;
  if (within == nullptr || !cones_towards(region_hull(*within), m[0].cx, m[0].cy)) {
    for (int c = kInitialCones - 1; c >= 0; --c) stack_.push_back({c * 1.0, c + 1.0, 0});
  } else {
    max_depth += kLinearFromDepth;  // the cones start narrow: as deep again below them
  }
  while (!stack_.empty()) {
    const Cone cone = stack_.back();
    stack_.pop_back();
    double box[4];
    double candidate[2];
    kernel::EmptyReason reason;
    if (cone_is_empty(b, count, m, cone.t0, cone.t1, cone.depth, cone.rho0, std::min(cone.rho1, rho_max), box,
                      nullptr, candidate, &reason)) {
      empty_leaves_.push_back({cone.t0, cone.t1, cone.rho0, cone.rho1, reason});
      continue;
    }
    const double reach = std::max({std::abs(box[0] - m[0].cx), std::abs(box[1] - m[0].cx),
                                   std::abs(box[2] - m[0].cy), std::abs(box[3] - m[0].cy)});
    if (cone.depth < max_depth && (cone.t1 - cone.t0) * reach > 2 * scale) {
      const double middle = 0.5 * (cone.t0 + cone.t1);
      stack_.push_back({middle, cone.t1, cone.depth + 1, cone.rho0, cone.rho1});
      stack_.push_back({cone.t0, middle, cone.depth + 1, cone.rho0, cone.rho1});
      continue;
    }
    open_leaves_.push_back(cone);
    if (open_leaves_.size() > kMaxRegionCones) return RegionVerdict::kTooWide;
  }
  if (within != nullptr) {
    region->a = within->a, region->b = within->b;
  } else {
    principal_axis(b, count, m, rho_max, &region->a, &region->b);
  }
  return certify_region(signal, boxes, region);
}

// The direction along which the open cones' sectors extend most: the principal axis of their
// corners (in double; any non-zero vector gives a sound frame).
void BandTester::principal_axis(const Band<double>* bands, int count, const Member<double>* members, double rho_max,
                                double* a, double* b) const {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int corners = 0;
  for (const Cone& leaf : open_leaves_) {
    double box[4], rho[2];
    if (!kernel::cone_sector<DoubleOps, double>(bands, count, members, leaf.t0, leaf.t1, leaf.rho0,
                                                std::min(leaf.rho1, rho_max), box, rho)) {
      continue;
    }
    for (const double t : {leaf.t0, leaf.t1}) {
      double px, py;
      kernel::square_point(t, &px, &py);
      const double norm = std::hypot(px, py);
      for (const double r : {rho[0], rho[1]}) {
        const double x = members[0].cx + r * px / norm, y = members[0].cy + r * py / norm;
        sx += x, sy += y, sxx += x * x, sxy += x * y, syy += y * y;
        ++corners;
      }
    }
  }
  *a = 1, *b = 0;
  if (corners == 0) return;
  const double mx = sx / corners, my = sy / corners;
  const double p = sxx / corners - mx * mx, q = sxy / corners - mx * my, r = syy / corners - my * my;
  // The larger eigenvalue of [[p, q], [q, r]] and its eigenvector.
  const double largest = 0.5 * (p + r) + std::hypot(0.5 * (p - r), q);
  double vx = q, vy = largest - p;
  if (std::abs(p - largest) < std::abs(r - largest)) vx = largest - r, vy = q;
  const double length = std::hypot(vx, vy);
  if (!(length > 0) || !std::isfinite(length)) return;
  *a = vx / length, *b = vy / length;
}

bool BandTester::source_along(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double t,
                              double* x, double* y) const {
  std::vector<Band<double>> bands(signal.heard.size());
  std::vector<Member<double>> members(signal.heard.size());
  const double eps_len = problem_.speed_per_unit * problem_.eps;
  const int count = make_bands(signal, boxes, eps_len, bands.data());
  make_members(signal, boxes, eps_len, problem_.diameter, members.data());
  return feasible_point(bands.data(), count, members.data(), t, rho_max_of(signal, boxes, problem_), x, y,
                        /*central=*/true);
}

}  // namespace tdoa::search
