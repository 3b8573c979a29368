#include <tdoa/refine.h>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace tdoa {
namespace {

// Where each unknown lives: receiver or source coordinate, or an emission time.
struct Unknown {
  enum Kind { kReceiver, kSource, kEmission } kind;
  int index;
  int axis;
};

std::vector<Unknown> unknowns_of(const Instance& instance, int dim) {
  std::vector<Unknown> unknowns;
  for (int i = 1; i < instance.num_receivers(); ++i) {
    for (int a = 0; a < dim; ++a) {
      if (i < dim && a >= i) continue;  // gauge: receiver i+1 spans only the first i axes
      unknowns.push_back({Unknown::kReceiver, i, a});
    }
  }
  for (int j = 0; j < instance.num_signals(); ++j) {
    for (int a = 0; a < dim; ++a) unknowns.push_back({Unknown::kSource, j, a});
    if (instance.mode == Mode::kTdoa) unknowns.push_back({Unknown::kEmission, j, 0});
  }
  return unknowns;
}

double& value_of(Configuration& c, const Unknown& u) {
  switch (u.kind) {
    case Unknown::kReceiver: return c.receivers(u.axis, u.index);
    case Unknown::kSource: return c.sources(u.axis, u.index);
    case Unknown::kEmission: return c.emission_times(u.index);
  }
  return c.emission_times(u.index);
}

double cost_of(const Instance& instance, const Configuration& c) {
  const double speed = instance.speed_per_time_unit();
  double cost = 0;
  for (int j = 0; j < instance.num_signals(); ++j) {
    const double u = instance.mode == Mode::kToa ? 0.0 : c.emission_times(j);
    for (int i = 0; i < instance.num_receivers(); ++i) {
      if (!instance.heard(i, j)) continue;
      const double r = instance.times(i, j) - u - (c.receivers.col(i) - c.sources.col(j)).norm() / speed;
      cost += 0.5 * r * r;
    }
  }
  return cost;
}

}  // namespace

RefineSummary refine_configuration(const Instance& instance, Configuration* configuration,
                                   const RefineOptions& options) {
  Configuration& c = *configuration;
  const int dim = c.dim();
  if (dim != instance.dim || c.num_receivers() != instance.num_receivers() ||
      c.num_sources() != instance.num_signals()) {
    throw std::invalid_argument("refine_configuration: configuration does not match the instance");
  }
  const std::vector<Unknown> unknowns = unknowns_of(instance, dim);
  std::vector<int> column(static_cast<std::size_t>(instance.num_receivers() * dim), -1);
  std::vector<int> source_column(static_cast<std::size_t>(instance.num_signals() * dim), -1);
  std::vector<int> emission_column(static_cast<std::size_t>(instance.num_signals()), -1);
  for (std::size_t k = 0; k < unknowns.size(); ++k) {
    const Unknown& u = unknowns[k];
    const int col = static_cast<int>(k);
    if (u.kind == Unknown::kReceiver) column[static_cast<std::size_t>(u.index * dim + u.axis)] = col;
    if (u.kind == Unknown::kSource) source_column[static_cast<std::size_t>(u.index * dim + u.axis)] = col;
    if (u.kind == Unknown::kEmission) emission_column[static_cast<std::size_t>(u.index)] = col;
  }
  int rows = 0;
  for (int j = 0; j < instance.num_signals(); ++j) rows += instance.num_heard(j);
  const int cols = static_cast<int>(unknowns.size());
  const double speed = instance.speed_per_time_unit();

  RefineSummary summary;
  summary.initial_cost = summary.final_cost = cost_of(instance, c);
  double lambda = options.initial_lambda;
  Eigen::MatrixXd jacobian(rows, cols);
  Eigen::VectorXd residual(rows);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    jacobian.setZero();
    int row = 0;
    for (int j = 0; j < instance.num_signals(); ++j) {
      const double u = instance.mode == Mode::kToa ? 0.0 : c.emission_times(j);
      for (int i = 0; i < instance.num_receivers(); ++i) {
        if (!instance.heard(i, j)) continue;
        const Eigen::VectorXd diff = c.receivers.col(i) - c.sources.col(j);
        const double distance = diff.norm();
        residual(row) = instance.times(i, j) - u - distance / speed;
        const Eigen::VectorXd gradient =
            distance > 0 ? Eigen::VectorXd(diff / (speed * distance)) : Eigen::VectorXd::Zero(dim);
        for (int a = 0; a < dim; ++a) {
          const int rc = column[static_cast<std::size_t>(i * dim + a)];
          if (rc >= 0) jacobian(row, rc) = -gradient(a);
          jacobian(row, source_column[static_cast<std::size_t>(j * dim + a)]) = gradient(a);
        }
        if (emission_column[static_cast<std::size_t>(j)] >= 0) jacobian(row, emission_column[static_cast<std::size_t>(j)]) = -1;
        ++row;
      }
    }
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * residual;
    const double cost = 0.5 * residual.squaredNorm();
    bool improved = false;
    for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * (normal.diagonal().array() + 1e-30).matrix();
      const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
      Configuration trial = c;
      for (int k = 0; k < cols; ++k) value_of(trial, unknowns[static_cast<std::size_t>(k)]) += step(k);
      const double trial_cost = cost_of(instance, trial);
      if (std::isfinite(trial_cost) && trial_cost < cost) {
        c = std::move(trial);
        lambda = std::max(lambda / 10, 1e-12);
        improved = true;
        summary.final_cost = trial_cost;
        if (cost - trial_cost <= options.tolerance * cost) summary.converged = true;
      } else {
        lambda *= 10;
      }
    }
    summary.iterations = iteration + 1;
    if (!improved || summary.converged || summary.final_cost == 0) {
      summary.converged = summary.converged || improved || summary.final_cost == 0;
      break;
    }
  }
  return summary;
}

}  // namespace tdoa
