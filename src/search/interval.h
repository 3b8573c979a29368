// Interval arithmetic for the certificates (band_certificate.cc, ring_certificate.cc): the number
// type, its policy for the kernels, and the unit conversion enclosed. Include only from
// translation units compiled with -frounding-math, and evaluate under Protect_FPU_rounding.
#pragma once

#include "search/band_kernel.h"
#include "search/band_signal.h"
#include "search/band_test.h"

#include <CGAL/Interval_nt.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace tdoa::search {

using Interval = CGAL::Interval_nt<false>;  // needs the rounding mode set: Protect_FPU_rounding

// Square roots of intervals under the upward rounding that every operation on Interval runs in,
// without switching the rounding mode (CGAL::sqrt switches it twice, which took a third of the
// time of the certificate's cone tests): the rounded-up root of the upper end bounds it above,
// and the double just below the rounded-up root of the lower end lies below that end's exact root
// (the rounded-up root is the least double at or above it).
namespace upward_detail {
// The lower end from the rounded-up root `above` of a lower end `end` (0 unless end > 0).
inline double below(double above, double end) {
  if (!(end > 0)) return 0;
  if (above == std::numeric_limits<double>::infinity()) return std::numeric_limits<double>::max();
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(above) - 1);  // positive: one double down
}
}  // namespace upward_detail

inline Interval upward_sqrt(const Interval& a) {
  CGAL_assertion(CGAL::FPU_get_cw() == CGAL_FE_UPWARD);
  const double low_end = a.inf() > 0 ? a.inf() : 0;
  return Interval(upward_detail::below(std::sqrt(low_end), a.inf()), std::sqrt(a.sup()));
}

// Two at once: the four roots in two packed instructions.
inline void upward_sqrt2(const Interval& a, const Interval& b, Interval* root_a, Interval* root_b) {
  CGAL_assertion(CGAL::FPU_get_cw() == CGAL_FE_UPWARD);
  double low_a, low_b, high_a, high_b;
  kernel::two_roots(a.inf() > 0 ? a.inf() : 0, b.inf() > 0 ? b.inf() : 0, &low_a, &low_b);
  kernel::two_roots(a.sup(), b.sup(), &high_a, &high_b);
  *root_a = Interval(upward_detail::below(low_a, a.inf()), high_a);
  *root_b = Interval(upward_detail::below(low_b, b.inf()), high_b);
}

// Number-type policy of the kernels (band_kernel.h, ring_kernel.h) for intervals.
struct IntervalOps {
  using NT = Interval;
  static bool certainly_less(const Interval& a, const Interval& b) { return a.sup() < b.inf(); }
  static bool possibly_less_equal(const Interval& a, const Interval& b) { return a.inf() <= b.sup(); }
  static double lower(const Interval& a) { return a.inf(); }
  static double upper(const Interval& a) { return a.sup(); }
  static Interval sqrt(const Interval& a) { return upward_sqrt(a); }
  static void sqrt2(const Interval& a, const Interval& b, Interval* root_a, Interval* root_b) {
    upward_sqrt2(a, b, root_a, root_b);
  }
  static Interval from(double a) { return Interval(a); }
  static Interval max(const Interval& a, const Interval& b) {
    return Interval(std::max(a.inf(), b.inf()), std::max(a.sup(), b.sup()));
  }
  static Interval min(const Interval& a, const Interval& b) {
    return Interval(std::min(a.inf(), b.inf()), std::min(a.sup(), b.sup()));
  }
};

// Length units per time unit, enclosed: the unit conversions (1e-3, 1/rate) are not doubles.
inline Interval speed_per_unit(const BandProblem& problem) { return speed_per_unit_in<Interval>(problem); }

}  // namespace tdoa::search
