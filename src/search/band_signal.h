// One signal's bands and members (band_kernel.h) in a rigorous number type, for the certificate
// (CGAL::Interval_nt, band_certificate.cc) and its exact fallback (CORE::Expr, band_exact.cc):
// the unit conversion, c eps, the ranges d_i and the boxes' radii are all computed in that type,
// so that nothing the double-precision test rounded enters the proof.
#pragma once

#include "search/band_kernel.h"
#include "search/band_test.h"

#include <vector>

namespace tdoa::search {

// Length units per time unit in the number type NT: the unit conversions (1e-3, 1/rate) are not
// doubles.
template <class NT>
NT speed_per_unit_in(const BandProblem& problem) {
  const NT speed(problem.speed);
  switch (problem.time_unit) {
    case TimeUnit::kSeconds: return speed;
    case TimeUnit::kMilliseconds: return speed / NT(1000);
    case TimeUnit::kMicroseconds: return speed / NT(1000000);
    case TimeUnit::kSamples: return speed / NT(problem.sample_rate);
  }
  return speed;
}

template <class NT>
struct KernelSignal {
  std::vector<kernel::Band<NT>> bands;
  std::vector<kernel::Member<NT>> members;
  int count = 0;       // bands: heard receivers less the focus
  double rho_max = 0;  // sources lie within this distance of the focus (rounded up)
};

// `radius(box)`: an NT enclosing (or equal to) the radius of a receiver's box around its centre.
template <class Ops, class Radius>
KernelSignal<typename Ops::NT> kernel_signal(const BandProblem& problem, const SignalData& signal,
                                             const std::vector<ReceiverBox>& boxes, Radius radius) {
  using NT = typename Ops::NT;
  const NT c = speed_per_unit_in<NT>(problem);
  const NT eps_len = c * NT(problem.eps);
  auto box_of = [&boxes](int receiver) -> const ReceiverBox& { return boxes[static_cast<std::size_t>(receiver)]; };
  const ReceiverBox& focus = box_of(signal.heard[0]);
  const NT focus_radius = radius(focus);
  const NT focus_range = c * NT(signal.time[0]);

  KernelSignal<NT> result;
  result.count = static_cast<int>(signal.heard.size()) - 1;
  result.members.reserve(signal.heard.size());
  for (std::size_t k = 0; k < signal.heard.size(); ++k) {
    const ReceiverBox& box = box_of(signal.heard[k]);
    result.members.push_back({NT(box.cx), NT(box.cy), NT(box.x_lo), NT(box.x_hi), NT(box.y_lo), NT(box.y_hi),
                              c * NT(signal.time[k]), eps_len, radius(box), problem.diameter});
  }
  result.bands.reserve(static_cast<std::size_t>(result.count));
  for (int k = 0; k < result.count; ++k) {
    const ReceiverBox& other = box_of(signal.heard[static_cast<std::size_t>(k) + 1]);
    kernel::Band<NT> band;
    band.cx = NT(other.cx) - NT(focus.cx);
    band.cy = NT(other.cy) - NT(focus.cy);
    band.squared = band.cx * band.cx + band.cy * band.cy;
    band.norm = Ops::sqrt(band.squared);
    const NT delta = c * NT(signal.time[static_cast<std::size_t>(k) + 1]) - focus_range;
    const NT tolerance = NT(2) * eps_len + radius(other) + focus_radius;
    band.a = delta - tolerance;
    band.b = delta + tolerance;
    result.bands.push_back(band);
  }
  result.rho_max = problem.extent;
  if (signal.heard[0] != 0) {
    const NT focus_distance = Ops::sqrt(NT(focus.cx) * NT(focus.cx) + NT(focus.cy) * NT(focus.cy));
    result.rho_max = Ops::upper(NT(problem.extent) + focus_distance + focus_radius);
  }
  if (problem.diameter < kernel::kInfinity) {  // sources within the diameter of the focus too
    result.rho_max = std::min(result.rho_max, Ops::upper(NT(problem.diameter) + focus_radius));
  }
  return result;
}

}  // namespace tdoa::search
