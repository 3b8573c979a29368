#include "search/band_test.h"

#include "search/band_kernel.h"

#include <cmath>

namespace tdoa::search {
namespace {

constexpr int kMaxConeDepth = 26;      // below 2^-26 of a side, give up and keep the box
constexpr int kInitialCones = 8;       // half-sides of the square: 45 degrees each

using kernel::Band;
using kernel::DoubleOps;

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

double rho_max_of(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double extent) {
  // Sources lie within `extent` of receiver 1 (the origin), so |S - F| <= extent + |F|.
  const ReceiverBox& focus = boxes[static_cast<std::size_t>(signal.heard[0])];
  if (signal.heard[0] == 0) return extent;
  return extent + std::hypot(focus.cx, focus.cy) + focus.radius;
}

// The stretch [lower, upper] of rho that every band allows along direction t.
void feasible_stretch(const Band<double>* bands, int count, double t, double rho_max, double* lower_out,
                      double* upper_out, double* ex_out, double* ey_out) {
  double px, py;
  kernel::square_point(t, &px, &py);
  const double norm = std::hypot(px, py);
  const double ex = px / norm, ey = py / norm;
  double lower = 0, upper = rho_max;
  for (int k = 0; k < count; ++k) {
    const double q = bands[k].cx * ex + bands[k].cy * ey;
    lower = std::max(lower, kernel::rho_lower<DoubleOps>(bands[k], q));
    upper = std::min(upper, kernel::rho_upper<DoubleOps>(bands[k], q));
  }
  *lower_out = lower, *upper_out = upper, *ex_out = ex, *ey_out = ey;
}

// Whether some rho works along the single direction t.
bool direction_is_feasible(const Band<double>* bands, int count, double t, double rho_max) {
  double px, py;
  kernel::square_point(t, &px, &py);
  const double norm = std::hypot(px, py);
  const double ex = px / norm, ey = py / norm;
  double lower = 0, upper = rho_max;
  for (int k = 0; k < count; ++k) {
    const double q = bands[k].cx * ex + bands[k].cy * ey;
    lower = std::max(lower, kernel::rho_lower<DoubleOps>(bands[k], q));
    upper = std::min(upper, kernel::rho_upper<DoubleOps>(bands[k], q));
    if (lower > upper) return false;
  }
  return true;
}

}  // namespace

Verdict BandTester::test(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double* witness) {
  Band<double> bands[64];
  std::vector<Band<double>> heap_bands;
  Band<double>* b = bands;
  if (signal.heard.size() > 65) {
    heap_bands.resize(signal.heard.size());
    b = heap_bands.data();
  }
  const int count = make_bands(signal, boxes, problem_.speed_per_unit * problem_.eps, b);
  const double rho_max = rho_max_of(signal, boxes, problem_.extent);

  if (direction_is_feasible(b, count, *witness, rho_max)) return Verdict::kFeasible;

  stack_.clear();
  empty_leaves_.clear();
  for (int c = kInitialCones - 1; c >= 0; --c) stack_.push_back({c * 1.0, c + 1.0, 0});
  while (!stack_.empty()) {
    const Cone cone = stack_.back();
    stack_.pop_back();
    ++cones_;
    if (kernel::cone_is_empty<DoubleOps, double>(b, count, cone.t0, cone.t1, rho_max)) {
      empty_leaves_.push_back(cone);
      continue;
    }
    const double middle = 0.5 * (cone.t0 + cone.t1);
    if (direction_is_feasible(b, count, middle, rho_max)) {
      *witness = middle;
      return Verdict::kFeasible;
    }
    if (cone.depth >= kMaxConeDepth) return Verdict::kUnknown;
    stack_.push_back({middle, cone.t1, cone.depth + 1});
    stack_.push_back({cone.t0, middle, cone.depth + 1});
  }
  return Verdict::kEmpty;
}

bool BandTester::source_along(const SignalData& signal, const std::vector<ReceiverBox>& boxes, double t,
                              double* x, double* y) const {
  std::vector<Band<double>> bands(signal.heard.size());
  const int count = make_bands(signal, boxes, problem_.speed_per_unit * problem_.eps, bands.data());
  double lower, upper, ex, ey;
  feasible_stretch(bands.data(), count, t, rho_max_of(signal, boxes, problem_.extent), &lower, &upper, &ex, &ey);
  if (lower > upper) return false;
  const ReceiverBox& focus = boxes[static_cast<std::size_t>(signal.heard[0])];
  const double rho = 0.5 * (lower + upper);
  *x = focus.cx + rho * ex;
  *y = focus.cy + rho * ey;
  return true;
}

}  // namespace tdoa::search
