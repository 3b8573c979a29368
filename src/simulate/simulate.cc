#include "io/text_file.h"
#include "simulate/random.h"

#include <tdoa/result_io.h>

#include <tdoa/simulate.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace tdoa {
namespace {

// Exact data still carry the rounding of the written times; eps for exact data covers it.
constexpr double kExactEps = 1e-9;
constexpr double kRoundingUlps = 256;
constexpr double kGaussianCover = 5;  // eps = 5 sigma for Gaussian noise: exceeded w.p. 6e-7

struct Layout {
  int dim = 2;
  int receiver_dim = 0, sender_dim = 0;  // low-dimension setup only
  int receivers = 0, signals = 0;
  double speed = 1.0;
  double extent = 0.0;    // a priori bounds, from the setup, not from the drawn points
  double diameter = 0.0;  // 0: none stated
  double aperture = 0.0;  // 0: none stated
};

constexpr double kArrayRadius = 0.25;  // the array setup's receivers lie within it of the centre

Layout layout_of(const SimulationOptions& o) {
  Layout l;
  switch (o.setup) {
    case Setup::kUnitDisc:
      l.dim = o.dim ? o.dim : 2, l.receivers = 4, l.signals = 20, l.extent = 2.0;
      l.diameter = 2.0;  // the unit disc (ball)
      break;
    case Setup::kLowDimension: {
      l.receiver_dim = o.receiver_dim ? o.receiver_dim : (o.sender_dim ? o.sender_dim + 1 : 2);
      l.sender_dim = o.sender_dim ? o.sender_dim : (o.receiver_dim ? o.receiver_dim + 1 : 3);
      if (o.receiver_dim && !o.sender_dim && o.receiver_dim == 3) l.sender_dim = 2;
      l.dim = std::max(l.receiver_dim, l.sender_dim);
      l.receivers = 6, l.signals = 6, l.extent = std::sqrt(static_cast<double>(l.dim));
      l.diameter = l.extent;  // the unit cube's diagonal
      break;
    }
    case Setup::kFarField:
      l.dim = o.dim ? o.dim : 3, l.receivers = l.dim + 1, l.signals = 6;
      l.extent = o.distance + std::sqrt(static_cast<double>(l.dim));
      break;
    case Setup::kArray:
      l.dim = o.dim ? o.dim : 2, l.receivers = 4, l.signals = 20, l.extent = 2.0;
      l.diameter = 2.0;
      l.aperture = 2 * kArrayRadius;
      break;
    case Setup::kRoom:
      l.dim = o.dim ? o.dim : 3, l.receivers = 6, l.signals = 12, l.speed = 343.0;
      l.extent = l.dim == 3 ? std::sqrt(8.0 * 8 + 6 * 6 + 3 * 3) : std::sqrt(8.0 * 8 + 6 * 6);
      l.diameter = l.extent;  // the room's diagonal
      break;
  }
  if (o.receivers) l.receivers = o.receivers;
  if (o.signals) l.signals = o.signals;
  return l;
}

Eigen::VectorXd in_subspace(sim::Random& random, int dim, int span) {
  Eigen::VectorXd p = Eigen::VectorXd::Zero(dim);
  for (int d = 0; d < span; ++d) p(d) = random.uniform();
  return p;
}

// `value` rounded up to three significant digits, so that written tolerances read well.
double round_up_3_digits(double value) {
  if (!(value > 0)) return value;
  // Divide by an exact power of ten (not multiply by an inexact one) to get the nearest double.
  const double inverse_scale = std::pow(10.0, 2 - std::floor(std::log10(value)));
  double rounded = std::ceil(value * inverse_scale) / inverse_scale;
  while (rounded < value) rounded = std::nextafter(rounded, std::numeric_limits<double>::infinity());
  return rounded;
}

}  // namespace

Eigen::MatrixXd regular_simplex(int dim) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("regular_simplex: dim must be 2 or 3");
  Eigen::MatrixXd corners(dim, dim + 1);
  if (dim == 2) {
    corners << 0, 1, 0.5, 0, 0, std::sqrt(3.0) / 2;
  } else {
    corners << 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 1, 1;
    corners /= std::sqrt(2.0);
  }
  return corners;
}

const char* to_string(Setup setup) {
  switch (setup) {
    case Setup::kUnitDisc: return "unit-disc";
    case Setup::kLowDimension: return "low-dimension";
    case Setup::kFarField: return "far-field";
    case Setup::kRoom: return "room";
    case Setup::kArray: return "array";
  }
  return "?";
}

std::optional<Setup> parse_setup(const std::string& name) {
  for (const Setup s : {Setup::kUnitDisc, Setup::kLowDimension, Setup::kFarField, Setup::kRoom, Setup::kArray}) {
    if (name == to_string(s)) return s;
  }
  return std::nullopt;
}

std::string SimulationOptions::validate() const {
  if (dim != 0 && dim != 2 && dim != 3) return "dim must be 2 or 3";
  if (receivers != 0 && receivers < 3) return "at least 3 receivers are needed";
  if (signals != 0 && signals < 2) return "at least 2 signals are needed";
  if (receivers > 10000 || signals > 1000000) return "too many receivers or signals";
  if (setup == Setup::kLowDimension) {
    const Layout l = layout_of(*this);
    if (l.receiver_dim < 1 || l.receiver_dim > 3 || l.sender_dim < 1 || l.sender_dim > 3 ||
        std::abs(l.receiver_dim - l.sender_dim) != 1 || l.dim < 2) {
      return "receiver and sender dimensions must differ by one (1/2, 2/1, 2/3 or 3/2)";
    }
    if (dim != 0 && dim != l.dim) return "dim must be the larger of receiver_dim and sender_dim";
  } else if (receiver_dim != 0 || sender_dim != 0) {
    return "receiver_dim and sender_dim apply to the low-dimension setup only";
  }
  if (!(distance > 0) || !std::isfinite(distance)) return "distance must be positive";
  for (const double v : {uniform_noise, gaussian_noise, outlier_size}) {
    if (!(v >= 0) || !std::isfinite(v)) return "noise and outlier sizes must be finite and not negative";
  }
  for (const double f : {outlier_fraction, missing_fraction}) {
    if (!(f >= 0 && f < 1)) return "fractions must be in [0, 1)";
  }
  if (outlier_fraction > 0 && !(outlier_size > 0)) return "outliers need a positive outlier size";
  if (eps && (!(*eps >= 0) || !std::isfinite(*eps))) return "eps must be finite and not negative";
  return "";
}

Simulation simulate(const SimulationOptions& options) {
  if (const std::string error = options.validate(); !error.empty()) {
    throw std::invalid_argument("simulate: " + error);
  }
  const Layout layout = layout_of(options);
  const int dim = layout.dim, n = layout.receivers, m = layout.signals;
  sim::Random random(options.seed);

  Configuration truth;
  truth.receivers.resize(dim, n);
  truth.sources.resize(dim, m);
  truth.emission_times.resize(m);
  switch (options.setup) {
    case Setup::kUnitDisc:
      for (int i = 0; i < n; ++i) truth.receivers.col(i) = random.in_unit_ball(dim);
      for (int j = 0; j < m; ++j) truth.sources.col(j) = random.in_unit_ball(dim);
      for (int j = 0; j < m; ++j) truth.emission_times(j) = random.uniform();
      break;
    case Setup::kLowDimension:
      for (int i = 0; i < n; ++i) truth.receivers.col(i) = in_subspace(random, dim, layout.receiver_dim);
      for (int j = 0; j < m; ++j) truth.sources.col(j) = in_subspace(random, dim, layout.sender_dim);
      for (int j = 0; j < m; ++j) truth.emission_times(j) = random.uniform();
      break;
    case Setup::kFarField: {
      const Eigen::MatrixXd simplex = regular_simplex(dim);
      for (int i = 0; i < n; ++i) {
        truth.receivers.col(i) = i <= dim ? Eigen::VectorXd(simplex.col(i)) : in_subspace(random, dim, dim);
      }
      const Eigen::VectorXd centre = simplex.rowwise().mean();
      for (int j = 0; j < m; ++j) truth.sources.col(j) = centre + options.distance * random.on_unit_sphere(dim);
      // Emission so early that the arrivals fall near [0, 1]: the times keep their precision.
      for (int j = 0; j < m; ++j) truth.emission_times(j) = random.uniform() - options.distance / layout.speed;
      break;
    }
    case Setup::kRoom: {
      Eigen::VectorXd room(dim);
      if (dim == 3) room << 8, 6, 3;
      else room << 8, 6;
      for (int i = 0; i < n; ++i) truth.receivers.col(i) = random.in_box(room);
      for (int j = 0; j < m; ++j) truth.sources.col(j) = random.in_box(room);
      for (int j = 0; j < m; ++j) truth.emission_times(j) = 0.5 * j + random.uniform(0, 0.1);
      break;
    }
    case Setup::kArray:
      for (int i = 0; i < n; ++i) truth.receivers.col(i) = kArrayRadius * random.in_unit_ball(dim);
      for (int j = 0; j < m; ++j) truth.sources.col(j) = random.in_unit_ball(dim);
      for (int j = 0; j < m; ++j) truth.emission_times(j) = random.uniform();
      break;
  }
  if (options.toa) truth.emission_times.setZero();

  Simulation simulation;
  simulation.truth = truth;
  Instance& instance = simulation.instance;
  instance.name = std::string(to_string(options.setup)) + " n=" + std::to_string(n) + " m=" +
                  std::to_string(m) + " seed=" + std::to_string(options.seed);
  instance.speed = layout.speed;
  instance.dim = dim;
  instance.extent = layout.extent;
  if (layout.diameter > 0) instance.diameter = layout.diameter;
  if (layout.aperture > 0) instance.aperture = layout.aperture;
  instance.mode = options.toa ? Mode::kToa : Mode::kTdoa;
  if (options.setup == Setup::kLowDimension) {
    instance.receiver_dim = layout.receiver_dim;
    instance.sender_dim = layout.sender_dim;
  }
  for (int i = 0; i < n; ++i) instance.receivers.push_back("r" + std::to_string(i + 1));
  for (int j = 0; j < m; ++j) instance.signals.push_back("s" + std::to_string(j + 1));

  instance.times.resize(n, m);
  double magnitude = 0;  // largest time or time of flight: the scale of the rounding
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) {
      const double flight = (truth.receivers.col(i) - truth.sources.col(j)).norm() / layout.speed;
      instance.times(i, j) = truth.emission_times(j) + flight;
      magnitude = std::max({magnitude, flight, std::abs(truth.emission_times(j)), std::abs(instance.times(i, j))});
    }
  }

  // Timing errors: noise on every entry, outliers on some, then entries dropped.
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) {
      double error = 0;
      if (options.uniform_noise > 0) error += random.uniform(-options.uniform_noise, options.uniform_noise);
      if (options.gaussian_noise > 0) error += options.gaussian_noise * random.normal();
      if (options.outlier_fraction > 0 && random.uniform() < options.outlier_fraction) {
        const double size = random.uniform(options.outlier_size / 2, options.outlier_size);
        error += random.uniform() < 0.5 ? -size : size;
      }
      instance.times(i, j) += error;
    }
  }
  if (options.missing_fraction > 0) {
    const int keep = std::min(3, n);
    std::vector<int> order(static_cast<std::size_t>(n));
    for (int j = 0; j < m; ++j) {
      std::iota(order.begin(), order.end(), 0);
      for (int k = n - 1; k > 0; --k) {  // Fisher-Yates with our own uniform
        const int pick = static_cast<int>(random.uniform() * (k + 1));
        std::swap(order[static_cast<std::size_t>(k)], order[static_cast<std::size_t>(std::min(pick, k))]);
      }
      int heard = n;
      for (const int i : order) {
        if (heard > keep && random.uniform() < options.missing_fraction) {
          instance.times(i, j) = std::numeric_limits<double>::quiet_NaN();
          --heard;
        }
      }
    }
  }

  const double rounding = std::max(kExactEps, kRoundingUlps * DBL_EPSILON * magnitude);
  instance.eps = options.eps ? *options.eps
                             : round_up_3_digits(rounding + options.uniform_noise +
                                                 kGaussianCover * options.gaussian_noise);
  return simulation;
}

void write_simulation(const Simulation& simulation, const std::string& instance_path,
                      const std::string& truth_path) {
  const bool json = instance_format_of(instance_path) == InstanceFormat::kJson;
  io::write_files_atomically(
      {{instance_path, json ? format_instance_json(simulation.instance) : format_instance_csv(simulation.instance)},
       {truth_path, format_truth_json(simulation.truth, simulation.instance)}});
}

}  // namespace tdoa
