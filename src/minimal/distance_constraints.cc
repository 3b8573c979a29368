#include "minimal/distance_constraints.h"

#include "minimal/rank_constraints.h"

#include <functional>

namespace tdoa::minimal {

std::vector<OffsetPolynomial> line_distance_constraints(const Eigen::MatrixXd& f) {
  const Eigen::Index k = f.rows(), n = f.cols();
  const int variables = static_cast<int>(n);
  const auto compacted = compacted_measurements(f);
  std::vector<std::vector<OffsetPolynomial>> w;
  for (Eigen::Index i = 1; i < k; ++i) {
    const OffsetPolynomial& r = compacted[static_cast<std::size_t>(i - 1)][0];
    Eigen::VectorXd c = Eigen::VectorXd::Zero(variables);
    c(0) = 2 * (f(i, 0) - f(0, 0));  // -(d_i0^2 - d_00^2) with d = f - o_0
    const OffsetPolynomial rhs = OffsetPolynomial::affine(-(f(i, 0) * f(i, 0) - f(0, 0) * f(0, 0)), c);
    w.push_back({r * r, r * OffsetPolynomial::constant(variables, -2.0), rhs});
  }
  std::vector<OffsetPolynomial> minors;
  const std::size_t rows = w.size();
  for (std::size_t a = 0; a < rows; ++a) {
    for (std::size_t b = a + 1; b < rows; ++b) {
      for (std::size_t c = b + 1; c < rows; ++c) minors.push_back(determinant({w[a], w[b], w[c]}));
    }
  }
  return minors;
}

std::vector<OffsetPolynomial> macaulay_expand(const std::vector<OffsetPolynomial>& constraints, int degree) {
  std::vector<OffsetPolynomial> out;
  if (constraints.empty()) return out;
  const int variables = constraints.front().variables();
  for (const OffsetPolynomial& p : constraints) {
    const int room = degree - p.degree();
    // Every monomial of degree <= room, built by recursion over the variables.
    std::function<void(int, int, const OffsetPolynomial&)> recurse = [&](int variable, int left,
                                                                         const OffsetPolynomial& product) {
      if (variable == variables) {
        out.push_back(product);
        return;
      }
      Eigen::VectorXd unit = Eigen::VectorXd::Zero(variables);
      unit(variable) = 1;
      const OffsetPolynomial x = OffsetPolynomial::affine(0, unit);
      OffsetPolynomial current = product;
      for (int power = 0; power <= left; ++power) {
        recurse(variable + 1, left - power, current);
        current = current * x;
      }
    };
    if (room >= 0) recurse(0, room, p);
  }
  return out;
}

}  // namespace tdoa::minimal
