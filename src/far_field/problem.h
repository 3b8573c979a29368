// The least-squares problem behind the far-field refinements: residuals
// r_ij = D_ij - z_i . n_j - C_j over positions (z_1 = 0 fixed), unit directions and offsets.
// The directions are moved on the sphere by the exponential map, so the parameters are
// unconstrained: dim - 1 tangent coordinates per direction.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace tdoa::far_field {

struct State {
  Eigen::MatrixXd positions;   // dim x n, column 0 stays at the origin
  Eigen::MatrixXd directions;  // dim x m, unit
  Eigen::VectorXd offsets;     // m
};

// Orthonormal basis (dim x dim-1) of the plane orthogonal to a unit vector.
Eigen::MatrixXd tangent_basis(const Eigen::VectorXd& direction);

// The exponential map of the sphere at `direction`: the point reached by walking |v| along the
// great circle that leaves `direction` in the direction of the tangent vector v.
Eigen::VectorXd move_on_sphere(const Eigen::VectorXd& direction, const Eigen::VectorXd& tangent);

// Parameter order: receivers 2..n (dim coordinates each), then for each signal its dim - 1
// tangent coordinates (in the basis tangent_basis(n_j)) and its offset.
Eigen::Index parameter_count(const State& state);

// r_ij at index i + n j.
Eigen::VectorXd residuals(const Eigen::MatrixXd& distances, const State& state);

// d r / d parameters at the state (tangent coordinates 0), dense: for tests and small problems.
Eigen::MatrixXd jacobian(const Eigen::MatrixXd& distances, const State& state);

// The state moved by a parameter step.
State retract(const State& state, const Eigen::VectorXd& delta);

// J^T J and J^T r by blocks: each residual couples one receiver with one signal, so the positions
// block is block diagonal, each signal has its own dim x dim block, and they meet in couplings.
struct NormalEquations {
  Eigen::Index dim = 0;
  Eigen::MatrixXd positions_block;            // p x p, p = dim (n - 1)
  Eigen::VectorXd positions_gradient;         // p
  std::vector<Eigen::MatrixXd> signal_blocks; // m of dim x dim
  std::vector<Eigen::MatrixXd> couplings;     // m of p x dim
  std::vector<Eigen::VectorXd> signal_gradients;
};
NormalEquations normal_equations(const Eigen::MatrixXd& distances, const State& state);

// The Levenberg-Marquardt step: the solution of (J^T J + lambda diag(J^T J)) delta = -J^T r,
// reduced to the positions by the Schur complement of the per-signal blocks, so the cost grows
// with the number of signals only linearly.
Eigen::VectorXd damped_step(const NormalEquations& equations, double lambda);
Eigen::VectorXd damped_step(const Eigen::MatrixXd& distances, const State& state, double lambda);

}  // namespace tdoa::far_field
