#include <tdoa/far_field_refine.h>

#include <cmath>

namespace tdoa {

std::string FarFieldRefineOptions::validate() const {
  if (max_iterations < 0) return "max_iterations must not be negative";
  if (!(tolerance >= 0)) return "tolerance must not be negative";
  if (!(lambda > 0) || !std::isfinite(lambda)) return "lambda must be positive and finite";
  return "";
}

double far_field_cost(const Eigen::MatrixXd& distances, const Eigen::MatrixXd& positions,
                      const Eigen::MatrixXd& directions) {
  const Eigen::MatrixXd r = distances - positions.transpose() * directions;
  return 0.5 * (r.rowwise() - r.colwise().mean()).squaredNorm();
}

}  // namespace tdoa
