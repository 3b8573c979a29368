#include <tdoa/configuration.h>

#include <Eigen/Dense>

#include <vector>

namespace tdoa {
namespace {

// An offset defines a new axis only if this share of it is orthogonal to the axes found so far;
// less is rounding noise of coincident or collinear receivers.
constexpr double kRelativeDegenerate = 1e-12;

// Orthonormal axes, one per row, chosen from the receivers' offsets to receiver 1 in order:
// each axis is the part of the next offset orthogonal to the axes before it. Axes no receiver
// defines are completed from the standard basis. `defined_by[a]` is the offset (column) that
// defined axis a, or -1.
Eigen::MatrixXd gauge_axes(const Eigen::MatrixXd& offsets, std::vector<int>* defined_by) {
  const int dim = static_cast<int>(offsets.rows());
  Eigen::MatrixXd axes = Eigen::MatrixXd::Zero(dim, dim);
  defined_by->assign(static_cast<std::size_t>(dim), -1);
  int found = 0;
  auto try_add = [&](Eigen::VectorXd v, int column) {
    const double original = v.norm();
    for (int a = 0; a < found; ++a) v -= axes.row(a).dot(v) * axes.row(a).transpose();
    const double norm = v.norm();
    if (norm == 0.0 || norm <= kRelativeDegenerate * original) return;
    (*defined_by)[static_cast<std::size_t>(found)] = column;
    axes.row(found++) = (v / norm).transpose();
  };
  for (int k = 0; k < offsets.cols() && found < dim; ++k) try_add(offsets.col(k), static_cast<int>(k));
  for (int e = 0; e < dim && found < dim; ++e) try_add(Eigen::VectorXd::Unit(dim, e), -1);
  return axes;
}

}  // namespace

Configuration to_gauge_frame(const Configuration& configuration) {
  if (configuration.num_receivers() == 0) return configuration;
  const Eigen::VectorXd origin = configuration.receivers.col(0);
  const Eigen::MatrixXd offsets =
      configuration.receivers.rightCols(configuration.num_receivers() - 1).colwise() - origin;
  std::vector<int> defined_by;
  const Eigen::MatrixXd axes = gauge_axes(offsets, &defined_by);

  Configuration gauge = configuration;
  gauge.receivers = axes * (configuration.receivers.colwise() - origin);
  gauge.sources = axes * (configuration.sources.colwise() - origin);
  // The receiver that defined axis a lies in the span of axes 0..a by construction: its later
  // coordinates are zero, not the rounding noise of the products above (receiver 2's y printed
  // as 5.6e-17, say).
  for (std::size_t a = 0; a < defined_by.size(); ++a) {
    if (defined_by[a] < 0) continue;
    const Eigen::Index receiver = defined_by[a] + 1, later = static_cast<Eigen::Index>(defined_by.size() - a - 1);
    gauge.receivers.col(receiver).tail(later).setZero();
  }
  return gauge;
}

}  // namespace tdoa
