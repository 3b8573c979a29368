// Interval arithmetic for the certificates (band_certificate.cc, ring_certificate.cc): the number
// type, its policy for the kernels, and the unit conversion enclosed. Include only from
// translation units compiled with -frounding-math, and evaluate under Protect_FPU_rounding.
#pragma once

#include "search/band_signal.h"
#include "search/band_test.h"

#include <CGAL/Interval_nt.h>

#include <algorithm>

namespace tdoa::search {

using Interval = CGAL::Interval_nt<false>;  // needs the rounding mode set: Protect_FPU_rounding

// Number-type policy of the kernels (band_kernel.h, ring_kernel.h) for intervals.
struct IntervalOps {
  using NT = Interval;
  static bool certainly_less(const Interval& a, const Interval& b) { return a.sup() < b.inf(); }
  static bool possibly_less_equal(const Interval& a, const Interval& b) { return a.inf() <= b.sup(); }
  static double lower(const Interval& a) { return a.inf(); }
  static double upper(const Interval& a) { return a.sup(); }
  static Interval sqrt(const Interval& a) { return CGAL::sqrt(a); }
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
