// Comparing an estimate with the truth up to the gauge: a rotation, translation and mirror.
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/result.h>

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
  double direction_rms = 0, direction_max = 0;  // far field: angles in radians
};

// Aligns `estimate` onto `truth` using all receivers and sources together, then measures the
// distances. Counts and dimensions must agree (std::invalid_argument otherwise).
ComparisonReport compare_configurations(const Configuration& estimate, const Configuration& truth);

// A far-field solution against the truth: aligns the receivers alone, then measures the angle
// between each rotated direction and the true one, from the source towards the centroid of the
// receivers. Source and emission errors stay 0. Counts must agree (std::invalid_argument).
ComparisonReport compare_far_field(const Eigen::MatrixXd& receivers, const FarFieldModel& model,
                                   const Configuration& truth);

// Whichever of the two a solution calls for.
ComparisonReport compare_solution(const Solution& solution, const Configuration& truth);

}  // namespace tdoa
