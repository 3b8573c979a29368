// Does any source position explain one signal, given boxes for the receivers? The fast test in
// double precision, and the certificate that must confirm every "empty" before a box is pruned.
#pragma once

#include "search/band_kernel.h"
#include "search/band_linear.h"

#include <tdoa/instance.h>

#include <vector>

namespace tdoa::search {

// One receiver's box in the plane, with a centre and a radius: every point of the box is within
// `radius` of (cx, cy). The certificate recomputes the radius rigorously from the bounds.
struct ReceiverBox {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  double cx = 0, cy = 0, radius = 0;
};

// What the test needs of the instance, fixed for a whole search.
struct BandProblem {
  double speed = 1;                   // length units per second
  TimeUnit time_unit = TimeUnit::kSeconds;
  double sample_rate = 0;
  double eps = 0;                     // time units
  double extent = 1;                  // sources lie within this distance of receiver 1
  // Sources lie within this distance of every receiver (the scene's diameter), or any distance.
  double diameter = std::numeric_limits<double>::infinity();
  double speed_per_unit = 1;          // double approximation of speed per time unit
  // Certificates the intervals cannot decide are decided in exact arithmetic (band_exact.h);
  // false keeps such boxes instead (for tests that compare the two).
  bool exact_fallback = true;
};

// One signal: the receivers that heard it (the first is the focus) and their arrival times.
struct SignalData {
  std::vector<int> heard;
  std::vector<double> time;           // time units, as in the instance
  std::vector<double> range;          // speed_per_unit * time, double
};

// A box in the plane.
struct PlaneBox {
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
};

// Where a signal's source may lie, in a frame of its own: t = (a, b) and n = (-b, a), exactly
// orthogonal and of equal length (|t| close to 1), with coordinates alpha = S . t and
// beta = S . n, so that S = (alpha t + beta n) / |t|^2; `box` bounds (alpha, beta) (x: alpha,
// y: beta; x_lo NaN: no region). A source the receivers localize poorly lies on a sliver: in a
// frame along it the region stays as thin as the sliver, where an axis-aligned box is as wide as
// the sliver is long, and the narrowing's second-order terms grow with the region's widths.
struct SourceRegion {
  double a = 1, b = 0;
  PlaneBox box;
};

// An axis-aligned box holding the region (interval arithmetic, rounded outwards).
PlaneBox region_hull(const SourceRegion& region);

// [*lo, *hi] holds S . (wx, wy) for every S = (cx, cy) + rho e with e a unit direction of the cone
// [t0, t1] (band_kernel.h) and rho in [rho_lo, rho_hi] (interval arithmetic, rounded outwards):
// how a source region's box is bounded along its frame, cone by cone.
void sector_range(double cx, double cy, double t0, double t1, double rho_lo, double rho_hi, double wx, double wy,
                  double* lo, double* hi);

enum class RegionVerdict {
  kEmpty,    // certified: no source position explains the signal
  kFound,    // the region encloses every source position that does
  kTooWide,  // the feasible directions did not narrow to a few cones: no region
};

enum class Verdict {
  kFeasible,  // a source position was found for which an emission time fits every receiver
  kEmpty,     // in double precision no direction admits one (still to be certified)
  kUnknown,   // neither could be shown within the cone depth limit: keep the box
};

// The source that would explain the signal exactly if the receivers sat at their boxes' centres,
// from the linear equations |C_i - S|^2 - |C_F - S|^2 = (r_F + delta_i)^2 - r_F^2 in (S, r_F)
// (F the focus, the first receiver that heard it; r_F = |S - C_F|, delta_i the range difference
// to the focus; least squares when more than three receivers besides the focus heard it). False
// if they do not fix it (fewer than four receivers, or centres that leave the equations
// singular). Only a candidate for a feasible verdict: the caller checks the exact condition.
bool centre_source(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* x, double* y);

// Scratch space and the last proof of emptiness; one per thread.
class BandTester {
 public:
  explicit BandTester(const BandProblem& problem) : problem_(problem) {}

  // Tests signal `signal` against the receiver boxes. `witness` is a direction parameter in
  // [0, 8) (see band_kernel.h): tried first, and updated when a feasible direction is found.
  // `point`, if given, is a source position (x, y; NaN: none) tried before that, and set to the
  // source found whenever the verdict is kFeasible.
  Verdict test(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* witness,
               double* point = nullptr);

  // After test() returned kEmpty: re-checks every cone of that proof in interval arithmetic
  // under protected rounding, with data, tolerance and radii enclosed rigorously, and what the
  // intervals cannot decide in exact arithmetic (band_exact.h) unless problem.exact_fallback is
  // false. Returns true only if emptiness is certain.
  bool certify_last_empty(const SignalData& signal, const std::vector<ReceiverBox>& boxes) const;

  // After test() returned kEmpty: every cone of that proof checked in exact arithmetic alone
  // (band_exact.h), without the intervals first. For tests and diagnostics; slow.
  bool certify_last_empty_exactly(const SignalData& signal, const std::vector<ReceiverBox>& boxes) const;

  // Encloses every source position that explains `signal` for some receiver positions in their
  // boxes: the cones of a double-precision pass (split until their sectors are about as wide as
  // the receiver boxes), each re-bounded in interval arithmetic; the empty cones are re-certified,
  // and one that fails adds its sector instead. `within`, if given, is an enclosure known already
  // (from an enclosing cell, whose feasible sources include this one's): only the directions and
  // distances from the focus that reach it are searched, which spares re-proving the rest empty,
  // and the region keeps its frame. Otherwise the frame is the principal axis of the open cones'
  // sectors (any frame is sound; one along the sliver keeps the region thin).
  RegionVerdict source_region(const SignalData& signal, const std::vector<ReceiverBox>& boxes, SourceRegion* region,
                              const SourceRegion* within = nullptr);

  // A source position along direction `t` (from the focus) for which an emission time fits every
  // receiver within its tolerance (c eps + box radius), if the test finds one. Used to build
  // representatives.
  bool source_along(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double t,
                    double* x, double* y) const;

  // After test() returned kFeasible: the source position it found.
  double last_source_x() const { return last_x_; }
  double last_source_y() const { return last_y_; }

 private:
  // Directions [t0, t1] (see band_kernel.h) and distances [rho0, rho1] from the focus.
  struct Cone {
    double t0, t1;
    int depth;
    double rho0 = 0, rho1 = kernel::kInfinity;
  };
  // Pushes the cones from the focus (fx, fy) that reach `within` onto the stack; false (nothing
  // pushed) where the focus lies at or in it.
  bool cones_towards(const PlaneBox& within, double fx, double fy);
  // A cone of a proof of emptiness, and the step that emptied it, which its certificate re-checks
  // first.
  struct EmptyCone {
    double t0, t1, rho0, rho1;
    kernel::EmptyReason reason;
  };
  // The rest of test() once the inherited source (given only if within the extent) failed: mending
  // it, then the search of directions; does not update `point`.
  Verdict search(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* witness, const double* point);
  // Fills bands_ and members_ for the signal in double precision; returns the number of bands.
  int prepare(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* rho_max);

  const BandProblem& problem_;
  double last_x_ = 0, last_y_ = 0;
  std::vector<Cone> stack_;
  std::vector<kernel::Band<double>> bands_;
  std::vector<kernel::Member<double>> members_;
  std::vector<EmptyCone> empty_leaves_;
  std::vector<Cone> open_leaves_;  // source_region: cones that may hold sources

  // source_region's frame: the principal axis of the open cones' sectors.
  void principal_axis(const kernel::Band<double>* bands, int count, const kernel::Member<double>* members,
                      double rho_max, double* a, double* b) const;
  // The interval half of source_region: bounds open_leaves_ in the region's frame (a, b), which is
  // given, writes its box, and re-certifies empty_leaves_.
  RegionVerdict certify_region(const SignalData& signal, const std::vector<ReceiverBox>& boxes,
                               SourceRegion* region) const;
};

// Certified: true only if receiver box `box` has no point within `extent` of the origin.
bool certainly_outside_extent(const ReceiverBox& box, double extent);

// Certified: true only if no point of box `a` is within `distance` of a point of box `b`.
bool certainly_apart(const ReceiverBox& a, const ReceiverBox& b, double distance);

// Certified: true only if every point of box `a` is closer to every point of box `b` than
// c (time_a - time_b) - 2 c eps - w_a_hi + w_b_lo: then no point has distances to them in
// [c t - c eps - w, c t + c eps - w] with w_a <= w_a_hi and w_b >= w_b_lo (a difference of one
// point's distances to two others never exceeds their distance). Offsets 0: one signal's two
// arrival times, whose common emission time cancels.
bool certainly_too_close(const BandProblem& problem, const PlaneBox& a, const PlaneBox& b, double time_a,
                         double time_b, double w_a_hi = 0, double w_b_lo = 0);
// Certified: true only if every point of box `a` is farther from every point of box `b` than
// c (time_a + time_b) + 2 c eps - w_a_lo - w_b_lo: then no point is within those ranges of both.
bool certainly_too_far(const BandProblem& problem, const PlaneBox& a, const PlaneBox& b, double time_a,
                       double time_b, double w_a_lo = 0, double w_b_lo = 0);

// The tightest rigorous radius of a box around a centre (interval arithmetic, rounded up).
double certified_radius(double x_lo, double x_hi, double y_lo, double y_hi, double cx, double cy);

}  // namespace tdoa::search
