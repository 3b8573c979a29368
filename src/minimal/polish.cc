#include "minimal/polish.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace tdoa::minimal {
namespace {

double residuals(const Eigen::MatrixXd& f, const MinimalSolution& s, Eigen::VectorXd* r) {
  const Eigen::Index k = f.rows(), n = f.cols();
  r->resize(k * n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < k; ++i) {
      (*r)(i + k * j) = f(i, j) - (s.receivers.col(i) - s.senders.col(j)).norm() - s.offsets(j);
    }
  }
  return r->squaredNorm();
}

}  // namespace

void polish_minimal_solution(const Eigen::MatrixXd& f, int receiver_span, int sender_span, MinimalSolution* solution,
                             int iterations) {
  const Eigen::Index k = f.rows(), n = f.cols();
  const Eigen::Index unknowns = receiver_span * k + sender_span * n + n;
  auto apply = [&](const MinimalSolution& from, const Eigen::VectorXd& delta) {
    MinimalSolution to = from;
    Eigen::Index p = 0;
    for (Eigen::Index i = 0; i < k; ++i) {
      for (int a = 0; a < receiver_span; ++a) to.receivers(a, i) += delta(p++);
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      for (int a = 0; a < sender_span; ++a) to.senders(a, j) += delta(p++);
    }
    for (Eigen::Index j = 0; j < n; ++j) to.offsets(j) += delta(p++);
    return to;
  };
  Eigen::VectorXd r;
  double cost = residuals(f, *solution, &r);
  double lambda = 1e-3;
  for (int iteration = 0; iteration < iterations && cost > 0; ++iteration) {
    Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(k * n, unknowns);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < k; ++i) {
        const Eigen::Index row = i + k * j;
        const Eigen::VectorXd d = solution->receivers.col(i) - solution->senders.col(j);
        const double length = d.norm();
        const Eigen::VectorXd u = length > 0 ? Eigen::VectorXd(d / length) : Eigen::VectorXd::Zero(d.size());
        for (int a = 0; a < receiver_span; ++a) jacobian(row, receiver_span * i + a) = -u(a);
        for (int a = 0; a < sender_span; ++a) jacobian(row, receiver_span * k + sender_span * j + a) = u(a);
        jacobian(row, receiver_span * k + sender_span * n + j) = -1;
      }
    }
    const Eigen::MatrixXd normal = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * r;
    bool improved = false;
    while (lambda < 1e10) {
      Eigen::MatrixXd damped = normal;
      damped.diagonal() += lambda * normal.diagonal().cwiseMax(1e-12 * std::max(normal.diagonal().maxCoeff(), 1e-300));
      const MinimalSolution candidate = apply(*solution, damped.ldlt().solve(-gradient));
      Eigen::VectorXd candidate_r;
      const double candidate_cost = residuals(f, candidate, &candidate_r);
      if (candidate_cost < cost) {
        improved = cost - candidate_cost > 1e-15 * cost;
        *solution = candidate;
        r = candidate_r;
        cost = candidate_cost;
        lambda = std::max(lambda / 10, 1e-12);
        break;
      }
      lambda *= 10;
    }
    if (!improved) break;
  }
  solution->max_residual = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
}

}  // namespace tdoa::minimal
