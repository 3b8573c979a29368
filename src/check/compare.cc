#include <tdoa/compare.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tdoa {

RigidTransform best_rigid_transform(const Eigen::MatrixXd& from, const Eigen::MatrixXd& to) {
  if (from.rows() != to.rows() || from.cols() != to.cols() || from.cols() == 0) {
    throw std::invalid_argument("best_rigid_transform: point sets differ in size or are empty");
  }
  const Eigen::VectorXd from_centre = from.rowwise().mean();
  const Eigen::VectorXd to_centre = to.rowwise().mean();
  // Orthogonal Procrustes: with from' * to'^T = U S V^T, the best orthogonal map is V U^T. No
  // determinant correction, because a mirror is part of the gauge.
  const Eigen::MatrixXd cross = (from.colwise() - from_centre) * (to.colwise() - to_centre).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  RigidTransform transform;
  transform.rotation = svd.matrixV() * svd.matrixU().transpose();
  transform.translation = to_centre - transform.rotation * from_centre;
  transform.mirrored = transform.rotation.determinant() < 0;
  return transform;
}

namespace {

void distances(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double* rms, double* max) {
  if (a.cols() == 0) {
    *rms = *max = 0;
    return;
  }
  const Eigen::VectorXd d = (a - b).colwise().norm();
  *rms = std::sqrt(d.squaredNorm() / static_cast<double>(d.size()));
  *max = d.maxCoeff();
}

}  // namespace

ComparisonReport compare_configurations(const Configuration& estimate, const Configuration& truth) {
  if (estimate.dim() != truth.dim() || estimate.num_receivers() != truth.num_receivers() ||
      estimate.num_sources() != truth.num_sources() ||
      estimate.emission_times.size() != truth.emission_times.size()) {
    throw std::invalid_argument("compare_configurations: estimate and truth differ in dimension or counts");
  }
  const int n = estimate.num_receivers();
  const int m = estimate.num_sources();
  Eigen::MatrixXd from(estimate.dim(), n + m), to(truth.dim(), n + m);
  from << estimate.receivers, estimate.sources;
  to << truth.receivers, truth.sources;

  ComparisonReport report;
  report.alignment = best_rigid_transform(from, to);
  const Eigen::MatrixXd aligned =
      (report.alignment.rotation * from).colwise() + report.alignment.translation;
  distances(aligned.leftCols(n), truth.receivers, &report.receiver_rms, &report.receiver_max);
  distances(aligned.rightCols(m), truth.sources, &report.source_rms, &report.source_max);
  if (m > 0) {
    const Eigen::ArrayXd dt = (estimate.emission_times - truth.emission_times).array().abs();
    report.emission_rms = std::sqrt(dt.square().mean());
    report.emission_max = dt.maxCoeff();
  }
  return report;
}

ComparisonReport compare_far_field(const Eigen::MatrixXd& receivers, const FarFieldModel& model,
                                   const Configuration& truth) {
  if (receivers.rows() != truth.dim() || receivers.cols() != truth.num_receivers() ||
      model.directions.rows() != truth.dim() || model.directions.cols() != truth.num_sources()) {
    throw std::invalid_argument("compare_far_field: solution and truth differ in dimension or counts");
  }
  ComparisonReport report;
  report.alignment = best_rigid_transform(receivers, truth.receivers);
  const Eigen::MatrixXd aligned = (report.alignment.rotation * receivers).colwise() + report.alignment.translation;
  distances(aligned, truth.receivers, &report.receiver_rms, &report.receiver_max);
  const Eigen::VectorXd centre = truth.receivers.rowwise().mean();
  const Eigen::Index m = model.directions.cols();
  double sum = 0;
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::VectorXd true_direction = (centre - truth.sources.col(j)).normalized();
    // 2 asin(chord / 2): exact for small angles, where acos loses half the digits.
    const double chord = ((report.alignment.rotation * model.directions.col(j)).normalized() - true_direction).norm();
    const double angle = 2 * std::asin(std::min(1.0, chord / 2));
    sum += angle * angle;
    report.direction_max = std::max(report.direction_max, angle);
  }
  if (m > 0) report.direction_rms = std::sqrt(sum / static_cast<double>(m));
  return report;
}

ComparisonReport compare_solution(const Solution& solution, const Configuration& truth) {
  if (solution.far_field) return compare_far_field(solution.configuration.receivers, *solution.far_field, truth);
  return compare_configurations(solution.configuration, truth);
}

}  // namespace tdoa
