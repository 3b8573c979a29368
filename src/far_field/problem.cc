#include "far_field/problem.h"

#include <Eigen/Dense>

#include <cmath>
#include <vector>

namespace tdoa::far_field {

Eigen::MatrixXd tangent_basis(const Eigen::VectorXd& direction) {
  const Eigen::Index dim = direction.size();
  Eigen::MatrixXd basis(dim, dim - 1);
  if (dim == 2) {
    basis << -direction(1), direction(0);
    return basis;
  }
  // Start from the axis least aligned with the direction, for a well-conditioned first vector.
  Eigen::Index axis = 0;
  direction.cwiseAbs().minCoeff(&axis);
  Eigen::Vector3d first = Eigen::Vector3d::Unit(axis) - direction(axis) * Eigen::Vector3d(direction);
  first.normalize();
  basis.col(0) = first;
  basis.col(1) = Eigen::Vector3d(direction).cross(first);
  return basis;
}

Eigen::VectorXd move_on_sphere(const Eigen::VectorXd& direction, const Eigen::VectorXd& tangent) {
  const double angle = tangent.norm();
  if (angle < 1e-300) return direction;
  return (std::cos(angle) * direction + (std::sin(angle) / angle) * tangent).normalized();
}

Eigen::Index parameter_count(const State& state) {
  const Eigen::Index dim = state.positions.rows();
  return dim * (state.positions.cols() - 1) + dim * state.directions.cols();
}

namespace {

Eigen::Index signal_base(const State& state, Eigen::Index j) {
  const Eigen::Index dim = state.positions.rows();
  return dim * (state.positions.cols() - 1) + dim * j;
}

}  // namespace

Eigen::VectorXd residuals(const Eigen::MatrixXd& distances, const State& state) {
  const Eigen::MatrixXd r = distances - state.positions.transpose() * state.directions -
                            Eigen::VectorXd::Ones(distances.rows()) * state.offsets.transpose();
  return r.reshaped();
}

Eigen::MatrixXd jacobian(const Eigen::MatrixXd& distances, const State& state) {
  const Eigen::Index dim = state.positions.rows(), n = distances.rows(), m = distances.cols();
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(n * m, parameter_count(state));
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::MatrixXd tangent = tangent_basis(state.directions.col(j));
    const Eigen::Index base = signal_base(state, j);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index row = i + n * j;
      if (i > 0) jac.block(row, dim * (i - 1), 1, dim) = -state.directions.col(j).transpose();
      jac.block(row, base, 1, dim - 1) = -state.positions.col(i).transpose() * tangent;
      jac(row, base + dim - 1) = -1.0;
    }
  }
  return jac;
}

State retract(const State& state, const Eigen::VectorXd& delta) {
  const Eigen::Index dim = state.positions.rows(), n = state.positions.cols(), m = state.directions.cols();
  State moved = state;
  for (Eigen::Index i = 1; i < n; ++i) moved.positions.col(i) += delta.segment(dim * (i - 1), dim);
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Index base = signal_base(state, j);
    const Eigen::VectorXd tangent = tangent_basis(state.directions.col(j)) * delta.segment(base, dim - 1);
    moved.directions.col(j) = move_on_sphere(state.directions.col(j), tangent);
    moved.offsets(j) += delta(base + dim - 1);
  }
  return moved;
}

Eigen::VectorXd damped_step(const Eigen::MatrixXd& distances, const State& state, double lambda) {
  const Eigen::Index dim = state.positions.rows(), n = distances.rows(), m = distances.cols();
  const Eigen::Index p = dim * (n - 1);  // position parameters
  const Eigen::VectorXd r = residuals(distances, state);

  // Positions: block diagonal (receiver i only meets the directions): sum_j n_j n_j^T.
  Eigen::MatrixXd positions_block = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd positions_gradient = Eigen::VectorXd::Zero(p);
  for (Eigen::Index i = 1; i < n; ++i) {
    Eigen::MatrixXd block = state.directions * state.directions.transpose();
    positions_block.block((i - 1) * dim, (i - 1) * dim, dim, dim) = block;
    for (Eigen::Index j = 0; j < m; ++j) {
      positions_gradient.segment((i - 1) * dim, dim) -= state.directions.col(j) * r(i + n * j);
    }
  }

  // Per signal: its block H_j (dim x dim), its coupling W_j (p x dim) and its gradient g_j. The
  // derivative of r_ij by signal j's parameters is a_ij = (-T_j^T z_i, -1), by z_i it is -n_j.
  std::vector<Eigen::MatrixXd> signal_blocks(static_cast<std::size_t>(m)), couplings(static_cast<std::size_t>(m));
  std::vector<Eigen::VectorXd> signal_gradients(static_cast<std::size_t>(m));
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::MatrixXd tangent = tangent_basis(state.directions.col(j));
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(dim, dim);
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(p, dim);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::VectorXd a(dim);
      a.head(dim - 1) = -tangent.transpose() * state.positions.col(i);
      a(dim - 1) = -1.0;
      h += a * a.transpose();
      g += a * r(i + n * j);
      if (i > 0) w.block((i - 1) * dim, 0, dim, dim) = -state.directions.col(j) * a.transpose();
    }
    signal_blocks[static_cast<std::size_t>(j)] = h;
    couplings[static_cast<std::size_t>(j)] = w;
    signal_gradients[static_cast<std::size_t>(j)] = g;
  }

  // Marquardt's damping of every diagonal entry (floored, so the gauge's flat directions stay
  // invertible), then the Schur complement S = H_zz - sum_j W_j H_j^-1 W_j^T.
  auto damp = [lambda](Eigen::MatrixXd& block) {
    const double floor = 1e-12 * std::max(block.diagonal().maxCoeff(), 1e-300);
    block.diagonal() += lambda * block.diagonal().cwiseMax(floor);
  };
  damp(positions_block);
  Eigen::MatrixXd schur = positions_block;
  Eigen::VectorXd rhs = -positions_gradient;
  std::vector<Eigen::LDLT<Eigen::MatrixXd>> inverses;
  inverses.reserve(static_cast<std::size_t>(m));
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto k = static_cast<std::size_t>(j);
    damp(signal_blocks[k]);
    inverses.emplace_back(signal_blocks[k]);
    if (p == 0) continue;
    const Eigen::MatrixXd hinv_wt = inverses.back().solve(couplings[k].transpose());
    schur -= couplings[k] * hinv_wt;
    rhs += couplings[k] * inverses.back().solve(signal_gradients[k]);
  }
  Eigen::VectorXd delta(parameter_count(state));
  if (p > 0) delta.head(p) = schur.ldlt().solve(rhs);
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto k = static_cast<std::size_t>(j);
    Eigen::VectorXd right = -signal_gradients[k];
    if (p > 0) right -= couplings[k].transpose() * delta.head(p);
    delta.segment(signal_base(state, j), dim) = inverses[k].solve(right);
  }
  return delta;
}

}  // namespace tdoa::far_field
