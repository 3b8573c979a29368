// Random numbers that are the same on every platform: std::mt19937_64 is specified exactly by the
// standard, its distributions are not, so the distributions are our own.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace tdoa::sim {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

  double normal() {  // Box-Muller; one of each pair is kept for the next call
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0;
    while (u == 0) u = uniform();
    const double radius = std::sqrt(-2 * std::log(u));
    const double angle = 2 * std::numbers::pi * uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

  Eigen::VectorXd in_unit_ball(int dim) {
    while (true) {
      Eigen::VectorXd p(dim);
      for (int d = 0; d < dim; ++d) p(d) = uniform(-1, 1);
      if (p.squaredNorm() <= 1) return p;
    }
  }

  Eigen::VectorXd on_unit_sphere(int dim) {
    while (true) {
      Eigen::VectorXd p(dim);
      for (int d = 0; d < dim; ++d) p(d) = normal();
      const double norm = p.norm();
      if (norm > 1e-6) return p / norm;
    }
  }

  Eigen::VectorXd in_box(const Eigen::VectorXd& size) {
    Eigen::VectorXd p(size.size());
    for (Eigen::Index d = 0; d < size.size(); ++d) p(d) = uniform(0, size(d));
    return p;
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

}  // namespace tdoa::sim
