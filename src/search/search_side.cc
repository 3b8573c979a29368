#include "search/search_side.h"

#include <tdoa/search.h>

namespace tdoa::search {

Eigen::VectorXd gauge_coordinates(const Eigen::MatrixXd& points) {
  Configuration alone;
  alone.receivers = points;
  alone.sources = Eigen::MatrixXd::Zero(points.rows(), 0);
  return search_coordinates(to_gauge_frame(alone).receivers);
}

Eigen::MatrixXd points_at(const Eigen::VectorXd& x, int k) {
  Eigen::MatrixXd points = Eigen::MatrixXd::Zero(2, k);
  if (k > 1) points(0, 1) = x(0);
  for (int i = 2; i < k; ++i) {
    points(0, i) = x(2 * i - 3);
    points(1, i) = x(2 * i - 2);
  }
  return points;
}

std::vector<std::string> gauge_variable_names(int k, const std::string& prefix) {
  std::vector<std::string> names;
  if (k >= 2) names.push_back(prefix + "x2");
  for (int i = 3; i <= k; ++i) {
    names.push_back(prefix + "x" + std::to_string(i));
    names.push_back(prefix + "y" + std::to_string(i));
  }
  return names;
}

}  // namespace tdoa::search
