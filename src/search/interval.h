// Interval arithmetic for the certificates (band_certificate.cc, ring_certificate.cc): the number
// type, its policy for the kernels, and the unit conversion enclosed. Include only from
// translation units compiled with -frounding-math, and evaluate under Protect_FPU_rounding.
#pragma once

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

// The square root of an interval under the upward rounding that every operation on Interval
// runs in, without switching the rounding mode (CGAL::sqrt switches it twice, which took a third
// of the time of the certificate's cone tests): the rounded-up root of the upper end bounds it
// above, and the double just below the rounded-up root of the lower end lies below that end's
// exact root (the rounded-up root is the least double at or above it).
inline Interval upward_sqrt(const Interval& a) {
  CGAL_assertion(CGAL::FPU_get_cw() == CGAL_FE_UPWARD);
  const double upper = std::sqrt(a.sup());
  double lower = 0;
  if (a.inf() > 0) {
    const double above = std::sqrt(a.inf());  // positive; finite unless a.inf() is
    lower = above == std::numeric_limits<double>::infinity()
                ? std::numeric_limits<double>::max()
                : std::bit_cast<double>(std::bit_cast<std::uint64_t>(above) - 1);
  }
  return Interval(lower, upper);
}

// Number-type policy of the kernels (band_kernel.h, ring_kernel.h) for intervals.
struct IntervalOps {
  using NT = Interval;
  static bool certainly_less(const Interval& a, const Interval& b) { return a.sup() < b.inf(); }
  static bool possibly_less_equal(const Interval& a, const Interval& b) { return a.inf() <= b.sup(); }
  static double lower(const Interval& a) { return a.inf(); }
  static double upper(const Interval& a) { return a.sup(); }
  static Interval sqrt(const Interval& a) { return upward_sqrt(a); }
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
