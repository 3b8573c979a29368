// The ring test's geometry, written once for any number type (double for the fast test,
// CGAL::Interval_nt for the certificate, CORE::Expr for its exact fallback): whether an axis-aligned box of free-point positions
// lies outside a ring around a box of centres. With the nearest and farthest distances between
// the two boxes, it is outside when the nearest exceeds the ring's outer radius or the farthest
// falls short of its inner radius; distances between boxes take every value in between.
#pragma once

#include "search/band_kernel.h"
#include "search/ring_test.h"

namespace tdoa::search::kernel {

// `lo` and `hi` bound the allowed distance from outside (the certificate rounds them outwards).
template <class Ops, class NT>
bool quad_outside_ring(double x_lo, double x_hi, double y_lo, double y_hi, const PointBox& p, const NT& lo,
                       const NT& hi) {
  const NT zero = Ops::from(0);
  if (Ops::certainly_less(hi, zero)) return true;
  const NT gx = Ops::max(Ops::max(NT(x_lo) - p.x_hi, NT(p.x_lo) - x_hi), zero);
  const NT gy = Ops::max(Ops::max(NT(y_lo) - p.y_hi, NT(p.y_lo) - y_hi), zero);
  if (Ops::certainly_less(hi * hi, gx * gx + gy * gy)) return true;
  if (!Ops::certainly_less(zero, lo)) return false;
  const NT fx = Ops::max(NT(x_hi) - p.x_lo, NT(p.x_hi) - x_lo);
  const NT fy = Ops::max(NT(y_hi) - p.y_lo, NT(p.y_hi) - y_lo);
  return Ops::certainly_less(fx * fx + fy * fy, lo * lo);
}

// The nearest and farthest distances between two boxes (offsets ignored).
template <class Ops, class NT>
void box_distances(const PointBox& a, const PointBox& b, NT* nearest, NT* farthest) {
  const NT zero = Ops::from(0);
  const NT gx = Ops::max(Ops::max(NT(a.x_lo) - b.x_hi, NT(b.x_lo) - a.x_hi), zero);
  const NT gy = Ops::max(Ops::max(NT(a.y_lo) - b.y_hi, NT(b.y_lo) - a.y_hi), zero);
  const NT fx = Ops::max(NT(a.x_hi) - b.x_lo, NT(b.x_hi) - a.x_lo);
  const NT fy = Ops::max(NT(a.y_hi) - b.y_lo, NT(b.y_hi) - a.y_lo);
  Ops::sqrt2(gx * gx + gy * gy, fx * fx + fy * fy, nearest, farthest);
}

}  // namespace tdoa::search::kernel
