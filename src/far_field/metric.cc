#include "far_field/metric.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tdoa::far_field {

namespace {

// Fitted metric factors must keep their smallest singular value above this share of the largest.
constexpr double kMinInverseCondition = 1e-3;

}  // namespace

Eigen::MatrixXd metric_constraints(const Eigen::MatrixXd& directions) {
  const int dim = static_cast<int>(directions.rows());
  Eigen::MatrixXd rows(directions.cols(), symmetric_size(dim));
  for (Eigen::Index j = 0; j < directions.cols(); ++j) {
    int k = 0;
    for (int a = 0; a < dim; ++a) {
      for (int b = a; b < dim; ++b) {
        rows(j, k++) = (a == b ? 1.0 : 2.0) * directions(a, j) * directions(b, j);
      }
    }
  }
  return rows;
}

Eigen::MatrixXd symmetric_from_upper(const Eigen::VectorXd& upper, int dim) {
  Eigen::MatrixXd m(dim, dim);
  int k = 0;
  for (int a = 0; a < dim; ++a) {
    for (int b = a; b < dim; ++b) m(a, b) = m(b, a) = upper(k++);
  }
  return m;
}

MetricEstimate estimate_metric(const Eigen::MatrixXd& directions, double cone_tolerance) {
  const int dim = static_cast<int>(directions.rows());
  const Eigen::MatrixXd constraints = metric_constraints(directions);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(constraints, Eigen::ComputeThinU | Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  MetricEstimate estimate;
  const int unknowns = symmetric_size(dim);
  estimate.relative_singular = sigma(0) > 0 ? sigma(unknowns - 1) / sigma(0) : 0.0;
  if (!(estimate.relative_singular > cone_tolerance)) {
    Eigen::MatrixXd cone = symmetric_from_upper(svd.matrixV().col(unknowns - 1), dim);
    estimate.cone = cone / cone.norm();
    return estimate;
  }
  estimate.unique = true;
  const Eigen::VectorXd upper = svd.solve(Eigen::VectorXd::Ones(directions.cols()));
  estimate.metric = symmetric_from_upper(upper, dim);
  estimate.max_constraint_error = ((constraints * upper).array() - 1.0).abs().maxCoeff();
  return estimate;
}

std::optional<Eigen::MatrixXd> factor_metric(const Eigen::MatrixXd& metric) {
  const Eigen::LLT<Eigen::MatrixXd> llt(metric);
  if (llt.info() != Eigen::Success) return std::nullopt;
  // Eigen's LLT only checks pivots against zero; insist on positive, finite ones.
  const Eigen::MatrixXd upper = llt.matrixU();
  for (Eigen::Index k = 0; k < upper.rows(); ++k) {
    if (!(upper(k, k) > 0) || !std::isfinite(upper(k, k))) return std::nullopt;
  }
  return upper;
}

namespace {

double metric_fit_cost(const Eigen::MatrixXd& directions, const Eigen::MatrixXd& factor) {
  const Eigen::ArrayXd norms = (factor * directions).colwise().squaredNorm().transpose().array();
  return 0.5 * (norms - 1.0).square().sum();
}

// Levenberg-Marquardt on the dim^2 entries of A; residual_j = |A n_j|^2 - 1.
Eigen::MatrixXd refine_metric_factor(const Eigen::MatrixXd& directions, Eigen::MatrixXd factor) {
  const int dim = static_cast<int>(directions.rows());
  const Eigen::Index m = directions.cols();
  double lambda = 1e-3;
  double cost = metric_fit_cost(directions, factor);
  for (int iteration = 0; iteration < 200 && cost > 0; ++iteration) {
    const Eigen::MatrixXd mapped = factor * directions;
    Eigen::MatrixXd jacobian(m, dim * dim);
    Eigen::VectorXd residual(m);
    for (Eigen::Index j = 0; j < m; ++j) {
      residual(j) = mapped.col(j).squaredNorm() - 1.0;
      for (int a = 0; a < dim; ++a) {
        for (int b = 0; b < dim; ++b) jacobian(j, a * dim + b) = 2.0 * mapped(a, j) * directions(b, j);
      }
    }
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * residual;
    bool improved = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * normal.diagonal().cwiseMax(1e-12 * normal.diagonal().maxCoeff());
      const Eigen::VectorXd step = damped.ldlt().solve(-gradient);
      Eigen::MatrixXd candidate = factor;
      for (int a = 0; a < dim; ++a) {
        for (int b = 0; b < dim; ++b) candidate(a, b) += step(a * dim + b);
      }
      const double candidate_cost = metric_fit_cost(directions, candidate);
      if (candidate_cost < cost) {
        const double decrease = cost - candidate_cost;
        factor = candidate;
        cost = candidate_cost;
        lambda = std::max(lambda / 10, 1e-12);
        improved = decrease > 1e-15 * cost;
        break;
      }
      lambda *= 10;
    }
    if (!improved) break;
  }
  return factor;
}

}  // namespace

double inverse_condition(const Eigen::MatrixXd& matrix) {
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(matrix).singularValues();
  return sigma(0) > 0 ? sigma(sigma.size() - 1) / sigma(0) : 0.0;
}

Eigen::MatrixXd fit_metric_factor(const Eigen::MatrixXd& directions, const Eigen::MatrixXd& metric) {
  const int dim = static_cast<int>(directions.rows());
  std::vector<Eigen::MatrixXd> candidates = {Eigen::MatrixXd::Identity(dim, dim)};
  candidates.push_back(refine_metric_factor(directions, candidates.front()));

  // The nearest positive definite matrix: negative eigenvalues raised to a small positive one.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(metric);
  const double largest = eigen.eigenvalues().cwiseAbs().maxCoeff();
  const Eigen::VectorXd clipped = eigen.eigenvalues().cwiseMax(kMinInverseCondition * std::max(largest, 1e-300));
  const Eigen::MatrixXd nearest = eigen.eigenvectors() * clipped.asDiagonal() * eigen.eigenvectors().transpose();
  if (const std::optional<Eigen::MatrixXd> start = factor_metric(nearest)) {
    candidates.push_back(*start);
    candidates.push_back(refine_metric_factor(directions, *start));
  }
  // The best fit often flattens the directions into a plane (B singular: the data would be
  // better explained by a cylinder than an ellipsoid), which leaves the receivers' coordinates
  // along the normal undetermined. Prefer the best fit that keeps A well conditioned.
  const Eigen::MatrixXd* best = nullptr;
  for (const bool require_conditioned : {true, false}) {
    for (const Eigen::MatrixXd& a : candidates) {
      if (require_conditioned && inverse_condition(a) < kMinInverseCondition) continue;
      if (!best || metric_fit_cost(directions, a) < metric_fit_cost(directions, *best)) best = &a;
    }
    if (best) break;
  }
  return *best;
}

}  // namespace tdoa::far_field
