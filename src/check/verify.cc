#include <tdoa/verify.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tdoa {

double entry_residual(const Instance& instance, const Configuration& configuration, int receiver,
                      int signal) {
  const double emission = instance.mode == Mode::kToa ? 0.0 : configuration.emission_times(signal);
  const double distance = (configuration.receivers.col(receiver) - configuration.sources.col(signal)).norm();
  return instance.times(receiver, signal) - emission - distance / instance.speed_per_time_unit();
}

namespace {

// What a computed residual may be off by: a few units in the last place of every magnitude that
// entered it (coordinates, distance, times). Negligible at ordinary scales (1e-15 on the unit
// disc), it keeps a configuration with a source 1e14 away, where every distance is rounded to
// 1/16, from passing on residuals that cancel by luck.
double rounding_bound(double magnitude) { return 8 * std::numeric_limits<double>::epsilon() * magnitude; }

// The worst |residual(i, j)| plus its rounding bound over heard entries, and how many exceed eps.
// residual_of returns the signed residual and writes the magnitude behind it.
template <typename Residual>
VerifyReport check_entries(const Instance& instance, double eps, Residual residual_of) {
  VerifyReport report;
  for (int j = 0; j < instance.num_signals(); ++j) {
    for (int i = 0; i < instance.num_receivers(); ++i) {
      if (!instance.heard(i, j)) continue;
      double magnitude = 0;
      const double residual = std::abs(residual_of(i, j, &magnitude)) + rounding_bound(magnitude);
      ++report.entries_checked;
      // A NaN residual (non-finite coordinates) is a violation, never a pass.
      if (!(residual <= eps)) ++report.violations;
      if (report.worst_receiver < 0 || !(residual <= report.max_residual)) {
        report.max_residual = residual;
        report.worst_receiver = i;
        report.worst_signal = j;
      }
    }
  }
  report.pass = report.violations == 0;
  return report;
}

}  // namespace

VerifyReport verify_configuration(const Instance& instance, const Configuration& configuration,
                                  double eps) {
  if (configuration.dim() != instance.dim || configuration.num_receivers() != instance.num_receivers() ||
      configuration.num_sources() != instance.num_signals() ||
      configuration.emission_times.size() != instance.num_signals()) {
    throw std::invalid_argument("verify_configuration: the configuration does not match the instance's "
                                "dimension, receivers and signals");
  }
  const double c = instance.speed_per_time_unit();
  return check_entries(instance, eps, [&](int i, int j, double* magnitude) {
    const double emission = instance.mode == Mode::kToa ? 0.0 : configuration.emission_times(j);
    const double distance = (configuration.receivers.col(i) - configuration.sources.col(j)).norm();
    // t - emission is computed exactly when the two are within a factor 2 of each other
    // (Sterbenz), as for absolute clock readings: then only its result enters the rounding.
    const double t = instance.times(i, j);
    const bool exact_difference = emission == 0 || (emission > 0 && t >= 0.5 * emission && t <= 2 * emission) ||
                                  (emission < 0 && t <= 0.5 * emission && t >= 2 * emission);
    *magnitude = (exact_difference ? std::abs(t - emission) : std::abs(t) + std::abs(emission)) +
                 (configuration.receivers.col(i).norm() + configuration.sources.col(j).norm() + distance) / c;
    return entry_residual(instance, configuration, i, j);
  });
}

VerifyReport verify_far_field(const Instance& instance, const Eigen::MatrixXd& receivers,
                              const FarFieldModel& model, double eps) {
  if (receivers.rows() != instance.dim || receivers.cols() != instance.num_receivers() ||
      model.directions.rows() != instance.dim || model.directions.cols() != instance.num_signals() ||
      model.offsets.size() != instance.num_signals()) {
    throw std::invalid_argument("verify_far_field: the solution does not match the instance's dimension, "
                                "receivers and signals");
  }
  const double c = instance.speed_per_time_unit();
  return check_entries(instance, eps, [&](int i, int j, double* magnitude) {
    *magnitude = std::abs(instance.times(i, j)) +
                 (receivers.col(i).norm() * model.directions.col(j).norm() + std::abs(model.offsets(j))) / c;
    return instance.times(i, j) - (receivers.col(i).dot(model.directions.col(j)) + model.offsets(j)) / c;
  });
}

VerifyReport verify_solution(const Instance& instance, const Solution& solution, double eps) {
  if (solution.far_field) return verify_far_field(instance, solution.configuration.receivers, *solution.far_field, eps);
  return verify_configuration(instance, solution.configuration, eps);
}

}  // namespace tdoa
