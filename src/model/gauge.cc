#include <tdoa/configuration.h>

#include <Eigen/Dense>

namespace tdoa {
namespace {

// An offset defines a new axis only if this share of it is orthogonal to the axes found so far;
// less is rounding noise of coincident or collinear receivers.
constexpr double kRelativeDegenerate = 1e-12;

// Orthonormal axes, one per row, chosen from the receivers' offsets to receiver 1 in order:
// each axis is the part of the next offset orthogonal to the axes before it. Axes no receiver
// defines are completed from the standard basis.
Eigen::MatrixXd gauge_axes(const Eigen::MatrixXd& offsets) {
  const int dim = static_cast<int>(offsets.rows());
  Eigen::MatrixXd axes = Eigen::MatrixXd::Zero(dim, dim);
  int found = 0;
  auto try_add = [&](Eigen::VectorXd v) {
    const double original = v.norm();
    for (int a = 0; a < found; ++a) v -= axes.row(a).dot(v) * axes.row(a).transpose();
    const double norm = v.norm();
    if (norm == 0.0 || norm <= kRelativeDegenerate * original) return;
    axes.row(found++) = (v / norm).transpose();
  };
  for (int k = 0; k < offsets.cols() && found < dim; ++k) try_add(offsets.col(k));
  for (int e = 0; e < dim && found < dim; ++e) try_add(Eigen::VectorXd::Unit(dim, e));
  return axes;
}

}  // namespace

Configuration to_gauge_frame(const Configuration& configuration) {
  if (configuration.num_receivers() == 0) return configuration;
  const Eigen::VectorXd origin = configuration.receivers.col(0);
  const Eigen::MatrixXd offsets =
      configuration.receivers.rightCols(configuration.num_receivers() - 1).colwise() - origin;
  const Eigen::MatrixXd axes = gauge_axes(offsets);

  Configuration gauge = configuration;
  gauge.receivers = axes * (configuration.receivers.colwise() - origin);
  gauge.sources = axes * (configuration.sources.colwise() - origin);
  return gauge;
}

}  // namespace tdoa
