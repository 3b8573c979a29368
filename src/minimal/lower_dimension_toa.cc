#include "minimal/lower_dimension_toa.h"

#include <Eigen/Dense>

#include <cmath>

namespace tdoa::minimal {

LowerDimensionToa solve_lower_dimension_toa(const Eigen::MatrixXd& d, int low) {
  LowerDimensionToa out;
  const Eigen::Index k = d.rows(), n = d.cols();
  const int unknowns = low * (low + 1) / 2 + low;
  if (k - 1 < unknowns || n - 1 < low) {
    out.reason = "too few receivers or senders for the TOA step";
    return out;
  }
  const Eigen::MatrixXd d2 = d.array().square().matrix();
  Eigen::MatrixXd compacted(k - 1, n - 1);
  for (Eigen::Index i = 1; i < k; ++i) {
    for (Eigen::Index j = 1; j < n; ++j) compacted(i - 1, j - 1) = (d2(i, j) - d2(0, j)) - (d2(i, 0) - d2(0, 0));
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(compacted, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  if (!(sigma(low - 1) > 1e-10 * sigma(0))) {
    out.reason = "the receivers or senders span fewer than " + std::to_string(low) + " dimensions";
    return out;
  }
  const Eigen::MatrixXd u = svd.matrixU().leftCols(low).transpose();                           // low x (k-1)
  const Eigen::MatrixXd v = sigma.head(low).asDiagonal() * svd.matrixV().leftCols(low).transpose();  // low x (n-1)

  // d_i0^2 - d_00^2 = u_i^T H u_i - 2 u_i^T b, for i = 1..k-1.
  Eigen::MatrixXd system(k - 1, unknowns);
  Eigen::VectorXd rhs(k - 1);
  for (Eigen::Index i = 0; i < k - 1; ++i) {
    int c = 0;
    for (int a = 0; a < low; ++a) {
      for (int b = a; b < low; ++b) system(i, c++) = (a == b ? 1.0 : 2.0) * u(a, i) * u(b, i);
    }
    for (int a = 0; a < low; ++a) system(i, c++) = -2 * u(a, i);
    rhs(i) = d2(i + 1, 0) - d2(0, 0);
  }
  const Eigen::VectorXd x = system.colPivHouseholderQr().solve(rhs);
  Eigen::MatrixXd h(low, low);
  int c = 0;
  for (int a = 0; a < low; ++a) {
    for (int b = a; b < low; ++b) h(a, b) = h(b, a) = x(c++);
  }
  const Eigen::VectorXd b = x.tail(low);
  const Eigen::LLT<Eigen::MatrixXd> llt(h);
  if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0)) {
    out.reason = "H = A A^T is not positive definite: no real reconstruction";
    return out;
  }
  const Eigen::MatrixXd a = llt.matrixL();
  const Eigen::MatrixXd a_inverse = a.inverse();

  Eigen::MatrixXd receivers = Eigen::MatrixXd::Zero(low, k);
  receivers.rightCols(k - 1) = a.transpose() * u;
  const Eigen::VectorXd p0 = a_inverse * b;
  Eigen::MatrixXd in_span(low, n);
  in_span.col(0) = p0;
  in_span.rightCols(n - 1) = (-0.5 * a_inverse * v).colwise() + p0;

  // Gauge: receiver 2 on the positive x-axis (a rotation of the span, plus a mirror if needed
  // to keep receiver 3 on the positive side in the plane).
  Eigen::MatrixXd rotation = Eigen::MatrixXd::Identity(low, low);
  if (low == 2 && receivers.col(1).norm() > 0) {
    const Eigen::Vector2d e = receivers.col(1).normalized();
    rotation << e(0), e(1), -e(1), e(0);
    if (k > 2 && (rotation * receivers.col(2))(1) < 0) rotation.row(1) *= -1;
  } else if (low == 1 && receivers(0, 1) < 0) {
    rotation(0, 0) = -1;
  }
  out.receivers = rotation * receivers;
  out.senders = Eigen::MatrixXd::Zero(low + 1, n);
  out.senders.topRows(low) = rotation * in_span;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double height2 = d2(0, j) - in_span.col(j).squaredNorm();
    if (height2 < 0) out.max_height_deficit = std::max(out.max_height_deficit, -height2 / std::max(d2(0, j), 1e-300));
    out.senders(low, j) = std::sqrt(std::max(0.0, height2));
  }
  out.ok = true;
  return out;
}

}  // namespace tdoa::minimal
