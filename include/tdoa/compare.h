// Comparing an estimate with the truth up to the gauge: a rotation, translation and mirror.
#pragma once

#include <tdoa/configuration.h>

#include <Eigen/Core>

namespace tdoa {

// x -> rotation * x + translation, rotation orthogonal (determinant -1 when mirrored).
struct RigidTransform {
  Eigen::MatrixXd rotation;
  Eigen::VectorXd translation;
  bool mirrored = false;
};

// The Euclidean transform (mirror allowed) minimizing sum_k |T(from_k) - to_k|^2 over the
// columns of two dim x k matrices of the same size (orthogonal Procrustes).
RigidTransform best_rigid_transform(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to);

struct ComparisonReport {
  RigidTransform alignment;  // maps the estimate onto the truth
  double receiver_rms = 0, receiver_max = 0;
  double source_rms = 0, source_max = 0;
  double emission_rms = 0, emission_max = 0;  // time units; emission times need no alignment
};

// Aligns `estimate` onto `truth` using all receivers and sources together, then measures the
// distances. Counts and dimensions must agree (std::invalid_argument otherwise).
ComparisonReport compare_configurations(const Configuration& estimate, const Configuration& truth);

}  // namespace tdoa
