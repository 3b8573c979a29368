#include <tdoa/refine.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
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

// The residuals t_ij - u_j - |M_i - S_j| / c over the heard entries and their Jacobian in the
// free unknowns (unknowns_of), for any configuration matching the instance.
class Residuals {
 public:
  Residuals(const Instance& instance, const Configuration& c) : instance_(instance), dim_(c.dim()) {
    if (c.dim() != instance.dim || c.num_receivers() != instance.num_receivers() ||
        c.num_sources() != instance.num_signals()) {
      throw std::invalid_argument("refine: configuration does not match the instance");
    }
    unknowns_ = unknowns_of(instance, dim_);
    receiver_column_.assign(static_cast<std::size_t>(instance.num_receivers() * dim_), -1);
    source_column_.assign(static_cast<std::size_t>(instance.num_signals() * dim_), -1);
    emission_column_.assign(static_cast<std::size_t>(instance.num_signals()), -1);
    for (std::size_t k = 0; k < unknowns_.size(); ++k) {
      const Unknown& u = unknowns_[k];
      const int col = static_cast<int>(k);
      if (u.kind == Unknown::kReceiver) receiver_column_[static_cast<std::size_t>(u.index * dim_ + u.axis)] = col;
      if (u.kind == Unknown::kSource) source_column_[static_cast<std::size_t>(u.index * dim_ + u.axis)] = col;
      if (u.kind == Unknown::kEmission) emission_column_[static_cast<std::size_t>(u.index)] = col;
    }
    for (int j = 0; j < instance.num_signals(); ++j) {
      rows_ += instance.num_heard(j);
      row_signal_.insert(row_signal_.end(), static_cast<std::size_t>(instance.num_heard(j)), j);
    }
    for (const Unknown& u : unknowns_) receiver_unknowns_ += u.kind == Unknown::kReceiver ? 1 : 0;
    block_ = dim_ + (instance.mode == Mode::kTdoa ? 1 : 0);
  }

  // The unknowns are the receivers' coordinates, then per signal a block of `block()` (its
  // source, and its emission time for TDOA); each row involves the receivers and one block.
  int receiver_unknowns() const { return receiver_unknowns_; }
  int block() const { return block_; }
  int signal_of_row(int row) const { return row_signal_[static_cast<std::size_t>(row)]; }
  int signals() const { return instance_.num_signals(); }

  int rows() const { return rows_; }
  int cols() const { return static_cast<int>(unknowns_.size()); }

  void evaluate(const Configuration& c, Eigen::VectorXd* residual, Eigen::MatrixXd* jacobian) const {
    const double speed = instance_.speed_per_time_unit();
    residual->resize(rows_);
    if (jacobian) jacobian->setZero(rows_, cols());
    int row = 0;
    for (int j = 0; j < instance_.num_signals(); ++j) {
      const double u = instance_.mode == Mode::kToa ? 0.0 : c.emission_times(j);
      for (int i = 0; i < instance_.num_receivers(); ++i) {
        if (!instance_.heard(i, j)) continue;
        const Eigen::VectorXd diff = c.receivers.col(i) - c.sources.col(j);
        const double distance = diff.norm();
        (*residual)(row) = instance_.times(i, j) - u - distance / speed;
        if (jacobian) {
          const Eigen::VectorXd gradient =
              distance > 0 ? Eigen::VectorXd(diff / (speed * distance)) : Eigen::VectorXd::Zero(dim_);
          for (int a = 0; a < dim_; ++a) {
            const int rc = receiver_column_[static_cast<std::size_t>(i * dim_ + a)];
            if (rc >= 0) (*jacobian)(row, rc) = -gradient(a);
            (*jacobian)(row, source_column_[static_cast<std::size_t>(j * dim_ + a)]) = gradient(a);
          }
          if (const int ec = emission_column_[static_cast<std::size_t>(j)]; ec >= 0) (*jacobian)(row, ec) = -1;
        }
        ++row;
      }
    }
  }

  Configuration moved(const Configuration& c, const Eigen::VectorXd& step) const {
    Configuration trial = c;
    for (int k = 0; k < cols(); ++k) value_of(trial, unknowns_[static_cast<std::size_t>(k)]) += step(k);
    return trial;
  }

 private:
  const Instance& instance_;
  int dim_;
  std::vector<Unknown> unknowns_;
  std::vector<int> receiver_column_, source_column_, emission_column_;
  std::vector<int> row_signal_;
  int rows_ = 0, receiver_unknowns_ = 0, block_ = 0;
};

// The weighted normal equations N = J^T W J and g = -J^T W r by blocks: a row involves only the
// receivers and one signal's block (its source and emission time), so N is the receivers' block
// `a`, each signal's own block and its coupling to the receivers. Independent of the damping, so
// built once per linearization however many dampings are tried.
struct BlockNormal {
  Eigen::MatrixXd a;         // r x r
  Eigen::VectorXd ga;        // r
  Eigen::MatrixXd coupling;  // r x (m b): signal j in columns j b to j b + b - 1
  Eigen::MatrixXd own;       // b x (m b)
  Eigen::VectorXd gown;      // m b
};

BlockNormal block_normal(const Residuals& layout, const Eigen::MatrixXd& jacobian, const Eigen::VectorXd& residual,
                         const Eigen::VectorXd& weights) {
  const int r = layout.receiver_unknowns(), b = layout.block(), m = layout.signals();
  BlockNormal n{Eigen::MatrixXd::Zero(r, r), Eigen::VectorXd::Zero(r), Eigen::MatrixXd::Zero(r, m * b),
                Eigen::MatrixXd::Zero(b, m * b), Eigen::VectorXd::Zero(m * b)};
  for (int row = 0; row < layout.rows(); ++row) {
    const int at = layout.signal_of_row(row) * b;
    const auto jr = jacobian.row(row).head(r);
    const auto js = jacobian.row(row).segment(r + at, b);
    const double w = weights(row);
    n.a.noalias() += w * jr.transpose() * jr;
    n.coupling.middleCols(at, b).noalias() += w * jr.transpose() * js;
    n.own.middleCols(at, b).noalias() += w * js.transpose() * js;
    n.ga.noalias() -= w * residual(row) * jr.transpose();
    n.gown.segment(at, b).noalias() -= w * residual(row) * js.transpose();
  }
  return n;
}

// The step of damped, weighted Gauss-Newton: (N + lambda diag N) step = g, solved by eliminating
// each signal's block (a Schur complement on the receivers): tens of times fewer operations than
// the dense normal equations at m = 20.
Eigen::VectorXd damped_step(const Residuals& layout, const BlockNormal& n, double lambda) {
  const int r = layout.receiver_unknowns(), b = layout.block(), m = layout.signals();
  Eigen::MatrixXd schur = n.a;
  schur.diagonal() += lambda * (n.a.diagonal().array() + 1e-30).matrix();
  Eigen::VectorXd rhs = n.ga;
  Eigen::MatrixXd eliminated(m * b, r);  // own_j^-1 coupling_j^T, signal by signal
  Eigen::VectorXd own_rhs(m * b);        // own_j^-1 gown_j
  for (int j = 0; j < m; ++j) {
    Eigen::MatrixXd own = n.own.middleCols(j * b, b);
    own.diagonal() += lambda * (own.diagonal().array() + 1e-30).matrix();
    const Eigen::LDLT<Eigen::MatrixXd> block(own);
    const auto coupling = n.coupling.middleCols(j * b, b);
    eliminated.middleRows(j * b, b) = block.solve(coupling.transpose());
    own_rhs.segment(j * b, b) = block.solve(n.gown.segment(j * b, b));
    schur.noalias() -= coupling * eliminated.middleRows(j * b, b);
    rhs.noalias() -= coupling * own_rhs.segment(j * b, b);
  }
  Eigen::VectorXd step(layout.cols());
  step.head(r) = schur.ldlt().solve(rhs);
  step.tail(m * b).noalias() = own_rhs - eliminated * step.head(r);
  return step;
}

// The farthest receiver's distance from `point`.
double farthest_receiver(const Configuration& c, const Eigen::VectorXd& point) {
  return (c.receivers.colwise() - point).colwise().norm().maxCoeff();
}

// Keeps every source within `diameter` of every receiver and within `radius` of receiver 1. The
// points within the diameter of every receiver form a convex set holding the receivers' centroid
// (where the receivers are within the diameter of each other), so a source beyond it is moved
// along the segment to the centroid, by bisection, until it is inside; then one farther than
// `radius` from receiver 1 is pulled back onto that circle (sphere), which stays inside the
// first set (receiver 1 is in it too).
void bound_sources(double radius, double diameter, Configuration* c) {
  if (c->sources.size() == 0) return;
  if (diameter < std::numeric_limits<double>::infinity()) {
    const Eigen::VectorXd centroid = c->receivers.rowwise().mean();
    for (Eigen::Index j = 0; j < c->sources.cols(); ++j) {
      const Eigen::VectorXd source = c->sources.col(j);
      if (!(farthest_receiver(*c, source) > diameter)) continue;
      double inside = 0, outside = 1;  // shares of the way from the centroid to the source
      for (int step = 0; step < 50; ++step) {
        const double share = 0.5 * (inside + outside);
        (farthest_receiver(*c, centroid + share * (source - centroid)) <= diameter ? inside : outside) = share;
      }
      c->sources.col(j) = centroid + inside * (source - centroid);
    }
  }
  if (!(radius < std::numeric_limits<double>::infinity())) return;
  for (Eigen::Index j = 0; j < c->sources.cols(); ++j) {
    const Eigen::VectorXd offset = c->sources.col(j) - c->receivers.col(0);
    const double distance = offset.norm();
    if (distance > radius) c->sources.col(j) = c->receivers.col(0) + offset * (radius / distance);
  }
}

}  // namespace

RefineSummary refine_configuration(const Instance& instance, Configuration* configuration,
                                   const RefineOptions& options) {
  Configuration& c = *configuration;
  bound_sources(options.max_source_distance, options.diameter, &c);
  const Residuals residuals(instance, c);
  RefineSummary summary;
  summary.initial_cost = summary.final_cost = cost_of(instance, c);
  double lambda = options.initial_lambda;
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd residual;
  const Eigen::VectorXd unit = Eigen::VectorXd::Ones(residuals.rows());
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    residuals.evaluate(c, &residual, &jacobian);
    const double cost = 0.5 * residual.squaredNorm();
    const BlockNormal normal = block_normal(residuals, jacobian, residual, unit);
    bool improved = false;
    for (int attempt = 0; attempt < 12 && !improved; ++attempt) {
      const Eigen::VectorXd step = damped_step(residuals, normal, lambda);
      Configuration trial = residuals.moved(c, step);
      bound_sources(options.max_source_distance, options.diameter, &trial);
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

MinimaxSummary refine_max_residual(const Instance& instance, Configuration* configuration,
                                   const MinimaxOptions& options) {
  Configuration& c = *configuration;
  bound_sources(options.max_source_distance, options.diameter, &c);
  const Residuals residuals(instance, c);
  const int rows = residuals.rows(), cols = residuals.cols();
  Eigen::MatrixXd jacobian;  // dense, but solved by blocks (damped_step)
  Eigen::VectorXd residual;
  residuals.evaluate(c, &residual, nullptr);
  MinimaxSummary summary;
  summary.initial_max = summary.final_max = rows > 0 ? residual.cwiseAbs().maxCoeff() : 0.0;
  if (rows == 0 || !std::isfinite(summary.final_max)) return summary;
  double lambda = options.initial_lambda;
  Eigen::VectorXd weights = Eigen::VectorXd::Constant(rows, 1.0 / rows);
  for (int round = 0; round < options.max_rounds; ++round) {
    residuals.evaluate(c, &residual, &jacobian);
    // The linearized problem min max |r + J step| by Lawson's reweighting: weighted least squares
    // whose weights grow where the linearized residuals are largest. The damping keeps the step
    // within the region where the linearization holds.
    Eigen::VectorXd best_step = Eigen::VectorXd::Zero(cols);
    double best_linear = summary.final_max;
    for (int inner = 0; inner < options.lawson_iterations; ++inner) {
      const Eigen::VectorXd step = damped_step(residuals, block_normal(residuals, jacobian, residual, weights), lambda);
      const Eigen::VectorXd linear = (residual + jacobian * step).cwiseAbs();
      const double worst = linear.maxCoeff();
      if (!std::isfinite(worst)) break;
      if (worst < best_linear) best_linear = worst, best_step = step;
      weights = weights.cwiseProduct(linear);
      const double sum = weights.sum();
      if (!(sum > 0)) break;
      weights /= sum;
      weights = weights.cwiseMax(1e-12 / rows);  // a residual at zero can come back
      weights /= weights.sum();
    }
    Eigen::VectorXd trial_residual;
    Configuration trial = residuals.moved(c, best_step);
    bound_sources(options.max_source_distance, options.diameter, &trial);
    residuals.evaluate(trial, &trial_residual, nullptr);
    const double trial_max = trial_residual.cwiseAbs().maxCoeff();
    summary.rounds = round + 1;
    if (std::isfinite(trial_max) && trial_max < summary.final_max) {
      const double gain = summary.final_max - trial_max;
      c = trial;
      summary.final_max = trial_max;
      lambda = std::max(lambda / 4, 1e-12);
      if (gain <= options.tolerance * trial_max) break;
    } else {
      lambda *= 16;
      if (lambda > 1e12) break;
    }
  }
  return summary;
}

}  // namespace tdoa
