#include "far_field/direction_fit.h"

#include <Eigen/Dense>

#include <cmath>

namespace tdoa::far_field {

Eigen::VectorXd fit_unit_direction(const Eigen::MatrixXd& positions, const Eigen::VectorXd& distances) {
  const Eigen::MatrixXd gram = positions.transpose() * positions;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  const Eigen::VectorXd& g = eigen.eigenvalues();  // increasing
  const Eigen::MatrixXd& q = eigen.eigenvectors();
  const Eigen::VectorXd h = q.transpose() * (positions.transpose() * distances);
  const Eigen::Index dim = g.size();
  const double scale = std::max(g.cwiseAbs().maxCoeff(), h.norm());
  if (!(scale > 0)) return q.col(0);  // no data: every unit vector is optimal

  // Hard case: no weight on the smallest eigenvector, and the other components at mu = g_1 fall
  // inside the sphere; the rest of the unit length goes along q_1 (either sign is optimal).
  const double tiny = 1e-13 * scale;
  if (std::abs(h(0)) <= tiny) {
    Eigen::VectorXd n = Eigen::VectorXd::Zero(dim);
    double length = 0;
    bool degenerate = false;
    for (Eigen::Index i = 1; i < dim; ++i) {
      const double gap = g(i) - g(0);
      if (gap <= tiny) {
        degenerate = degenerate || std::abs(h(i)) > tiny;
        continue;
      }
      n(i) = h(i) / gap;
      length += n(i) * n(i);
    }
    if (!degenerate && length <= 1.0) {
      n(0) = std::sqrt(1.0 - length);
      return q * n;
    }
  }

  // |n(mu)| is increasing on (-inf, g_1), at most 1 at mu = g_1 - |h| and unbounded towards g_1.
  // Newton on psi(mu) = 1 / |n(mu)| - 1, nearly linear there, kept inside the bracket.
  double lo = g(0) - h.norm(), hi = g(0);
  double mu = lo;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double norm2 = 0, slope = 0;  // |n|^2 and d|n|^2/dmu / 2
    for (Eigen::Index i = 0; i < dim; ++i) {
      const double gap = g(i) - mu;
      const double c = h(i) / gap;
      norm2 += c * c;
      slope += c * c / gap;
    }
    const double norm = std::sqrt(norm2);
    const double psi = 1.0 / norm - 1.0;
    if (psi > 0) lo = mu; else hi = mu;
    if (std::abs(psi) <= 1e-15 || hi - lo <= 1e-16 * std::max(1.0, std::abs(mu))) break;
    // dpsi/dmu = -slope / norm^3.
    double next = mu + psi * norm2 * norm / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    mu = next;
  }
  Eigen::VectorXd n(dim);
  for (Eigen::Index i = 0; i < dim; ++i) n(i) = h(i) / (g(i) - mu);
  return (q * n).normalized();
}

}  // namespace tdoa::far_field
