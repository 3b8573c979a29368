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

NormalEquations normal_equations(const Eigen::MatrixXd& distances, const State& state) {
  const Eigen::Index dim = state.positions.rows(), n = distances.rows(), m = distances.cols();
  const Eigen::Index p = dim * (n - 1);  // position parameters
  const Eigen::VectorXd r = residuals(distances, state);
  NormalEquations eq;
  eq.dim = dim;

  // Positions: block diagonal (receiver i only meets the directions): sum_j n_j n_j^T.
  const Eigen::MatrixXd outer = state.directions * state.directions.transpose();
  eq.positions_block = Eigen::MatrixXd::Zero(p, p);
  eq.positions_gradient = Eigen::VectorXd::Zero(p);
  for (Eigen::Index i = 1; i < n; ++i) {
    eq.positions_block.block((i - 1) * dim, (i - 1) * dim, dim, dim) = outer;
    for (Eigen::Index j = 0; j < m; ++j) {
      eq.positions_gradient.segment((i - 1) * dim, dim) -= state.directions.col(j) * r(i + n * j);
    }
  }

  // Per signal: its block H_j, its coupling W_j and its gradient g_j. The derivative of r_ij by
  // signal j's parameters is a_ij = (-T_j^T z_i, -1), by z_i it is -n_j.
  eq.signal_blocks.assign(static_cast<std::size_t>(m), Eigen::MatrixXd::Zero(dim, dim));
  eq.couplings.assign(static_cast<std::size_t>(m), Eigen::MatrixXd::Zero(p, dim));
  eq.signal_gradients.assign(static_cast<std::size_t>(m), Eigen::VectorXd::Zero(dim));
  Eigen::VectorXd a(dim);
  for (Eigen::Index j = 0; j < m; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const Eigen::MatrixXd tangent = tangent_basis(state.directions.col(j));
    for (Eigen::Index i = 0; i < n; ++i) {
      a.head(dim - 1) = -tangent.transpose() * state.positions.col(i);
      a(dim - 1) = -1.0;
      eq.signal_blocks[k] += a * a.transpose();
      eq.signal_gradients[k] += a * r(i + n * j);
      if (i > 0) eq.couplings[k].block((i - 1) * dim, 0, dim, dim) = -state.directions.col(j) * a.transpose();
    }
  }
  return eq;
}

Eigen::VectorXd damped_step(const NormalEquations& eq, double lambda) {
  const Eigen::Index dim = eq.dim, p = eq.positions_block.rows();
  const auto m = eq.signal_blocks.size();
  // Marquardt's damping of every diagonal entry (floored, so the gauge's flat directions stay
  // invertible), then the Schur complement S = H_zz - sum_j W_j H_j^-1 W_j^T.
  auto damped = [lambda](Eigen::MatrixXd block) {
    const double floor = 1e-12 * std::max(block.diagonal().maxCoeff(), 1e-300);
    block.diagonal() += lambda * block.diagonal().cwiseMax(floor);
    return block;
  };
  Eigen::MatrixXd schur = damped(eq.positions_block);
  Eigen::VectorXd rhs = -eq.positions_gradient;
  std::vector<Eigen::LDLT<Eigen::MatrixXd>> inverses;
  inverses.reserve(m);
  for (std::size_t k = 0; k < m; ++k) {
    inverses.emplace_back(damped(eq.signal_blocks[k]));
    if (p == 0) continue;
    schur.noalias() -= eq.couplings[k] * inverses.back().solve(eq.couplings[k].transpose());
    rhs.noalias() += eq.couplings[k] * inverses.back().solve(eq.signal_gradients[k]);
  }
  Eigen::VectorXd delta(p + dim * static_cast<Eigen::Index>(m));
  if (p > 0) delta.head(p) = schur.ldlt().solve(rhs);
  for (std::size_t k = 0; k < m; ++k) {
    Eigen::VectorXd right = -eq.signal_gradients[k];
    if (p > 0) right.noalias() -= eq.couplings[k].transpose() * delta.head(p);
    delta.segment(p + dim * static_cast<Eigen::Index>(k), dim) = inverses[k].solve(right);
  }
  return delta;
}

Eigen::VectorXd damped_step(const Eigen::MatrixXd& distances, const State& state, double lambda) {
  return damped_step(normal_equations(distances, state), lambda);
}

}  // namespace tdoa::far_field
