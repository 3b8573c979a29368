// The per-signal band test, written once for any number type: double for the fast test and
// CGAL::Interval_nt for the certificate (band_certificate.cc).
//
// Geometry. Fix one heard receiver as the focus F (its box centre). For another heard receiver k
// with box centre C_k, the signal allows the source S only where
//     a_k <= |C_k - S| - |F - S| <= b_k,   [a_k, b_k] = (d_k - d_F) -+ (2 c eps + r_k + r_F),
// a hyperbolic band widened by the radii r of both receivers' boxes (each |M - S| moves by at
// most the radius of M's box) and by the timing tolerance of both entries. Along a ray
// S = F + rho e, f_k(rho) = |C' - rho e| - rho (C' = C_k - F) falls monotonically from |C'| to
// -C'.e, so each band is one interval of rho, with ends g(x) = (|C'|^2 - x^2) / (2 (C'.e + x)).
// A cone of directions is empty when the largest lower end exceeds the smallest upper end for
// every direction in it; bounding C'.e over the cone makes that a test of a few flops per band.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tdoa::search::kernel {

// Directions are points p(t) on the boundary of the square [-1, 1]^2, t in [0, 8]: side s = t/2
// is traversed counter-clockwise, and t = 8, where the last cone ends, is the point of t = 0. A
// cone [t0, t1] never crosses a corner of the square.
inline void square_point(double t, double* x, double* y) {
  const int side = static_cast<int>(t / 2);
  const double u = t - 2 * side;  // exact for the dyadic t the search produces
  switch (side & 3) {
    case 0: *x = 1, *y = -1 + u; break;
    case 1: *x = 1 - u, *y = 1; break;
    case 2: *x = -1, *y = 1 - u; break;
    default: *x = -1 + u, *y = -1; break;
  }
}

// The square roots of a and b, in one instruction where SSE2 has it (every x86-64): the tests are
// bound by the square root unit, and a packed pair costs what one root does.
inline void two_roots(double a, double b, double* root_a, double* root_b) {
#if defined(__SSE2__)
  const __m128d roots = _mm_sqrt_pd(_mm_set_pd(b, a));
  *root_a = _mm_cvtsd_f64(roots);
  *root_b = _mm_cvtsd_f64(_mm_unpackhi_pd(roots, roots));
#else
  *root_a = std::sqrt(a), *root_b = std::sqrt(b);
#endif
}

// Number-type policy: "certainly" and "possibly" comparisons and the bounds of a value; sqrt2
// takes two independent square roots at once.
struct DoubleOps {
  using NT = double;
  static bool certainly_less(double a, double b) { return a < b; }
  static bool possibly_less_equal(double a, double b) { return a <= b; }
  static double lower(double a) { return a; }
  static double upper(double a) { return a; }
  static double sqrt(double a) { return std::sqrt(a); }
  static void sqrt2(double a, double b, double* root_a, double* root_b) { two_roots(a, b, root_a, root_b); }
  static double from(double a) { return a; }
  static double max(double a, double b) { return std::max(a, b); }
  static double min(double a, double b) { return std::min(a, b); }
};

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The offsets (x, y) - N and (x, y) - F from the point N of the box [x_lo, x_hi] x [y_lo, y_hi]
// nearest to (x, y) and from its corner F farthest from it: their lengths are the least and the
// greatest distance, and their directions those distances' gradients.
inline void box_offsets(double x_lo, double x_hi, double y_lo, double y_hi, double x, double y, double* nx,
                        double* ny, double* fx, double* fy) {
  *nx = x - std::clamp(x, x_lo, x_hi), *ny = y - std::clamp(y, y_lo, y_hi);
  *fx = x - (x - x_lo > x_hi - x ? x_lo : x_hi), *fy = y - (y - y_lo > y_hi - y ? y_lo : y_hi);
}

// One band of one signal around the focus, in the form the cone test uses.
template <class NT>
struct Band {
  NT cx, cy;   // C' = C_k - F
  NT norm;     // |C'|
  NT squared;  // |C'|^2
  NT a, b;     // the band: a <= f_k <= b
};

// Every heard receiver of the signal, for the exact condition: some emission w and some receiver
// position M_i in its box have |d_i - w - |M_i - S|| <= c eps for all i (the bands above only use
// the pairs with the focus and the boxes' radii, which lets the implied emission times spread by
// 4 eps and more).
template <class NT>
struct Member {
  NT cx, cy;                  // box centre (the focus's is the apex of the cones)
  NT x_lo, x_hi, y_lo, y_hi;  // the receiver's box
  NT d;                       // range c * t
  NT tau;                     // c * eps
  NT radius;                  // of the box around its centre
  // Sources lie within this distance of the receiver (the scene's diameter), or any distance.
  double reach = std::numeric_limits<double>::infinity();
};

#if defined(__SSE2__)
// Two receivers' boxes side by side, one in each lane: a and b point to a box's x_lo, which
// x_hi, y_lo and y_hi follow.
struct BoxLanes {
  __m128d x_lo, x_hi, y_lo, y_hi;
};
inline BoxLanes box_lanes(const double* a, const double* b) {
  const __m128d ax = _mm_loadu_pd(a), ay = _mm_loadu_pd(a + 2), bx = _mm_loadu_pd(b), by = _mm_loadu_pd(b + 2);
  return {_mm_unpacklo_pd(ax, bx), _mm_unpackhi_pd(ax, bx), _mm_unpacklo_pd(ay, by), _mm_unpackhi_pd(ay, by)};
}
// The least and greatest distances between the box [x_lo, x_hi] x [y_lo, y_hi] (a point where
// lo = hi, the same doubles as box_reach then) and each lane's box.
inline void box_distances(const BoxLanes& m, __m128d x_lo, __m128d x_hi, __m128d y_lo, __m128d y_hi, __m128d* near,
                          __m128d* far) {
  const __m128d zero = _mm_setzero_pd();
  const __m128d gx = _mm_max_pd(_mm_max_pd(_mm_sub_pd(x_lo, m.x_hi), _mm_sub_pd(m.x_lo, x_hi)), zero);
  const __m128d gy = _mm_max_pd(_mm_max_pd(_mm_sub_pd(y_lo, m.y_hi), _mm_sub_pd(m.y_lo, y_hi)), zero);
  const __m128d fx = _mm_max_pd(_mm_sub_pd(m.x_hi, x_lo), _mm_sub_pd(x_hi, m.x_lo));
  const __m128d fy = _mm_max_pd(_mm_sub_pd(m.y_hi, y_lo), _mm_sub_pd(y_hi, m.y_lo));
  *near = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(gx, gx), _mm_mul_pd(gy, gy)));
  *far = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(fx, fx), _mm_mul_pd(fy, fy)));
}
// The larger and the smaller of a register's two lanes.
inline double lane_max(__m128d v) { return std::max(_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v))); }
inline double lane_min(__m128d v) { return std::min(_mm_cvtsd_f64(v), _mm_cvtsd_f64(_mm_unpackhi_pd(v, v))); }
#endif

#if defined(__SSE2__)
// spread_is_empty in double precision, two receivers per packed instruction (an odd last one in
// both lanes: max and min do not mind a repeat) and no exit before the end: the same doubles, so
// the same verdicts (the latest lower end only grows and the earliest upper end only shrinks, so
// comparing them once at the end decides as comparing them after every receiver does).
inline bool spread_is_empty_packed(const Member<double>* members, int count, double x_lo, double x_hi, double y_lo,
                                   double y_hi) {
  if (!(x_lo <= x_hi && y_lo <= y_hi)) return false;  // NaN: undecided, as the loop below
  const __m128d box_x_lo = _mm_set1_pd(x_lo), box_x_hi = _mm_set1_pd(x_hi);
  const __m128d box_y_lo = _mm_set1_pd(y_lo), box_y_hi = _mm_set1_pd(y_hi);
  __m128d late = _mm_set1_pd(-kInfinity), early = _mm_set1_pd(kInfinity), beyond = _mm_set1_pd(-kInfinity);
  for (int i = 0; i < count; i += 2) {
    const Member<double>& a = members[i];
    const Member<double>& b = members[i + 1 < count ? i + 1 : i];
    __m128d nearest, farthest;
    box_distances(box_lanes(&a.x_lo, &b.x_lo), box_x_lo, box_x_hi, box_y_lo, box_y_hi, &nearest, &farthest);
    const __m128d reach = _mm_set_pd(b.reach, a.reach);
    farthest = _mm_min_pd(farthest, reach);
    const __m128d d = _mm_set_pd(b.d, a.d), tau = _mm_set_pd(b.tau, a.tau);
    beyond = _mm_max_pd(beyond, _mm_sub_pd(nearest, reach));
    late = _mm_max_pd(late, _mm_sub_pd(_mm_sub_pd(d, tau), farthest));
    early = _mm_min_pd(early, _mm_sub_pd(_mm_add_pd(d, tau), nearest));
  }
  return lane_max(beyond) > 0 || lane_min(early) < lane_max(late);
}
#endif

// Whether no emission time fits for any source in the box [x_lo, x_hi] x [y_lo, y_hi]: with the
// distances between that box and each receiver's box bounded below and above, the latest
// earliest emission max_i (d_i - tau - far_i) exceeds the earliest latest one min_i (d_i + tau -
// near_i). With a reach, the distances lie in [near_i, min(far_i, reach)], which must not be empty.
template <class Ops, class NT, class Members>
bool spread_is_empty(const Members& members, int count, double x_lo, double x_hi, double y_lo, double y_hi) {
#if defined(__SSE2__)
  if constexpr (std::is_same_v<NT, double> && std::is_same_v<Members, const Member<double>*>) {
    return spread_is_empty_packed(members, count, x_lo, x_hi, y_lo, y_hi);
  }
#endif
  // Compared in NT, so that exact arithmetic decides what rounding to doubles would not.
  NT latest_lower, earliest_upper;
  for (int i = 0; i < count; ++i) {
    const auto& m = members[i];
    const NT gx = Ops::max(Ops::max(NT(x_lo) - m.x_hi, m.x_lo - x_hi), Ops::from(0));
    const NT gy = Ops::max(Ops::max(NT(y_lo) - m.y_hi, m.y_lo - y_hi), Ops::from(0));
    const NT fx = Ops::max(m.x_hi - x_lo, NT(x_hi) - m.x_lo);
    const NT fy = Ops::max(m.y_hi - y_lo, NT(y_hi) - m.y_lo);
    NT nearest, farthest;
    Ops::sqrt2(gx * gx + gy * gy, fx * fx + fy * fy, &nearest, &farthest);
    if (m.reach < kInfinity) {
      if (Ops::certainly_less(Ops::from(m.reach), nearest)) return true;
      farthest = Ops::min(farthest, Ops::from(m.reach));
    }
    const NT lower = m.d - m.tau - farthest, upper = m.d + m.tau - nearest;
    latest_lower = i == 0 ? lower : Ops::max(latest_lower, lower);
    earliest_upper = i == 0 ? upper : Ops::min(earliest_upper, upper);
    if (Ops::certainly_less(earliest_upper, latest_lower)) return true;
  }
  return false;
}

// Lower end of the rho-interval allowed by f <= b, for C'.e <= q_hi on the cone.
template <class Ops, class NT>
double rho_lower(const Band<NT>& band, const NT& q_hi) {
  if (Ops::possibly_less_equal(band.norm, band.b)) return 0;  // f(0) = |C'| <= b
  const NT denominator = q_hi + band.b;
  if (Ops::certainly_less(Ops::from(0), denominator)) {
    return std::max(0.0, Ops::lower((band.squared - band.b * band.b) / (2 * denominator)));
  }
  if (Ops::certainly_less(denominator, Ops::from(0))) return kInfinity;  // f > -C'.e > b
  return 0;
}

// Upper end of the rho-interval allowed by f >= a, for C'.e >= q_lo on the cone.
template <class Ops, class NT>
double rho_upper(const Band<NT>& band, const NT& q_lo) {
  if (Ops::certainly_less(band.norm, band.a)) return -kInfinity;  // f <= |C'| < a
  const NT denominator = q_lo + band.a;
  if (!Ops::certainly_less(Ops::from(0), denominator)) return kInfinity;  // f > -C'.e >= a
  return Ops::upper((band.squared - band.a * band.a) / (2 * denominator));
}

// The range [q_lo, q_hi] of C'.e over the cone of directions between unit vectors e0 and e1
// (counter-clockwise, less than a half turn apart). It is attained at an end of the cone unless
// C' (for the maximum) or -C' (for the minimum) points into the cone.
template <class Ops, class NT>
void dot_range(const Band<NT>& band, const NT& e0x, const NT& e0y, const NT& e1x, const NT& e1y,
               NT* q_lo, NT* q_hi) {
  const NT q0 = band.cx * e0x + band.cy * e0y;
  const NT q1 = band.cx * e1x + band.cy * e1y;
  const NT cross0 = e0x * band.cy - e0y * band.cx;  // > 0: C' is counter-clockwise of e0
  const NT cross1 = band.cx * e1y - band.cy * e1x;  // > 0: C' is clockwise of e1
  const bool maybe_inside = Ops::possibly_less_equal(Ops::from(0), cross0) &&
                            Ops::possibly_less_equal(Ops::from(0), cross1);
  const bool maybe_opposite = Ops::possibly_less_equal(cross0, Ops::from(0)) &&
                              Ops::possibly_less_equal(cross1, Ops::from(0));
  *q_hi = maybe_inside ? band.norm : Ops::max(q0, q1);
  *q_lo = maybe_opposite ? NT(-band.norm) : Ops::min(q0, q1);
}

// The bounding box of the sources the focus bands leave in the cone of directions [t0, t1] and
// the window [rho_min, rho_max] of distances from the focus: the sector {F + rho e : rho in
// [lower, upper], e in the cone}. False when the bands alone leave nothing there: some lower end
// exceeds some upper end (or the window, or is infinite) for every direction. With `rho_range`,
// also writes [lower, upper].
template <class Ops, class NT, class Bands, class Members>
bool cone_sector(const Bands& bands, int count, const Members& members, double t0, double t1, double rho_min,
                 double rho_max, double* box, double* rho_range = nullptr) {
  double p0x, p0y, p1x, p1y;
  square_point(t0, &p0x, &p0y);
  square_point(t1, &p1x, &p1y);
  NT n0, n1;
  Ops::sqrt2(NT(p0x) * p0x + NT(p0y) * p0y, NT(p1x) * p1x + NT(p1y) * p1y, &n0, &n1);
  const NT e0x = NT(p0x) / n0, e0y = NT(p0y) / n0, e1x = NT(p1x) / n1, e1y = NT(p1y) / n1;
  double lower = rho_min, upper = rho_max;  // rho_max: an upper bound, rounded up by the caller
  for (int k = 0; k < count; ++k) {
    NT q_lo, q_hi;
    dot_range<Ops>(bands[k], e0x, e0y, e1x, e1y, &q_lo, &q_hi);
    lower = std::max(lower, rho_lower<Ops>(bands[k], q_hi));
    upper = std::min(upper, rho_upper<Ops>(bands[k], q_lo));
    if (lower > upper) return false;
  }
  // The sector's bounding box is spanned by its four corners: cones start and end on the axes and
  // diagonals, so no cone's arc passes an axis inside.
  double x_lo = kInfinity, x_hi = -kInfinity, y_lo = kInfinity, y_hi = -kInfinity;
  for (const double rho : {lower, upper}) {
    for (int end = 0; end < 2; ++end) {
      const NT x = members[0].cx + NT(rho) * (end == 0 ? e0x : e1x);
      const NT y = members[0].cy + NT(rho) * (end == 0 ? e0y : e1y);
      x_lo = std::min(x_lo, Ops::lower(x)), x_hi = std::max(x_hi, Ops::upper(x));
      y_lo = std::min(y_lo, Ops::lower(y)), y_hi = std::max(y_hi, Ops::upper(y));
    }
  }
  box[0] = x_lo, box[1] = x_hi, box[2] = y_lo, box[3] = y_hi;
  if (rho_range) rho_range[0] = lower, rho_range[1] = upper;
  return true;
}

}  // namespace tdoa::search::kernel
