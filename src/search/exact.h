// Exact arithmetic for the certificates' last resort (band_exact.cc, ring_exact.cc): CGAL's
// number type with exact square roots (CORE::Expr, from
// Exact_predicates_exact_constructions_kernel_with_sqrt) and its policy for the kernels. Heavy to
// compile and slow to run: only for what interval arithmetic could not decide. Needs GMP and MPFR.
#pragma once

#include "search/band_signal.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel_with_sqrt.h>
#include <CGAL/FPU.h>

namespace tdoa::search {

using Exact = CGAL::Exact_predicates_exact_constructions_kernel_with_sqrt::FT;

// Number-type policy of the kernels for exact values: comparisons are decided, and the bounds a
// kernel takes in double are CORE's enclosures, rounded outwards.
struct ExactOps {
  using NT = Exact;
  static bool certainly_less(const Exact& a, const Exact& b) { return a < b; }
  static bool possibly_less_equal(const Exact& a, const Exact& b) { return a <= b; }
  static double lower(const Exact& a) { return CGAL::to_interval(a).first; }
  static double upper(const Exact& a) { return CGAL::to_interval(a).second; }
  static Exact sqrt(const Exact& a) { return CGAL::sqrt(a); }
  static void sqrt2(const Exact& a, const Exact& b, Exact* root_a, Exact* root_b) {
    *root_a = CGAL::sqrt(a), *root_b = CGAL::sqrt(b);
  }
  static Exact from(double a) { return Exact(a); }
  static Exact max(const Exact& a, const Exact& b) { return a < b ? b : a; }
  static Exact min(const Exact& a, const Exact& b) { return b < a ? b : a; }
};

// Sets rounding to nearest for its lifetime (CORE's own floating-point filters assume it) and
// then restores the caller's mode, which may be the certificates' upward rounding.
class RoundToNearest {
 public:
  RoundToNearest() : guard_(CGAL_FE_TONEAREST) {}

 private:
  CGAL::Protect_FPU_rounding<true> guard_;
};

}  // namespace tdoa::search
