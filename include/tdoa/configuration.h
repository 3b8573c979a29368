// A configuration: positions of receivers and sources and the emission times of the signals,
// i.e. one complete explanation of an instance. Points are columns (dim x count).
#pragma once

#include <Eigen/Core>

namespace tdoa {

struct Configuration {
  Eigen::MatrixXd receivers;       // dim x n, length units
  Eigen::MatrixXd sources;         // dim x m, length units
  Eigen::VectorXd emission_times;  // m, time units of the instance

  int dim() const { return static_cast<int>(receivers.rows()); }
  int num_receivers() const { return static_cast<int>(receivers.cols()); }
  int num_sources() const { return static_cast<int>(sources.cols()); }
};

// The same configuration in the gauge frame every result uses: receiver 1 at the origin,
// receiver 2 on the positive x-axis, receiver 3 in the upper half plane (y >= 0) and, in 3-D,
// receiver 3 in the xy-plane and receiver 4 in the upper half space (z >= 0). The transform is
// Euclidean and may include a mirror. Where receivers coincide or are collinear, the axes they
// cannot fix are taken from the next receivers that can, or left as they are.
Configuration to_gauge_frame(const Configuration& configuration);

}  // namespace tdoa
