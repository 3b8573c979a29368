// Polynomials in the unknown offsets o_1..o_n of a TDOA problem: the rank constraints of Ask,
// Kuang & Astrom (section 4.1) are minors of a matrix whose entries are affine in the offsets.
#pragma once

#include <Eigen/Core>

#include <map>
#include <vector>

namespace tdoa::minimal {

// Sparse multivariate polynomial: exponent vector (one entry per offset) -> coefficient.
class OffsetPolynomial {
 public:
  using Exponents = std::vector<int>;

  explicit OffsetPolynomial(int variables = 0) : variables_(variables) {}
  static OffsetPolynomial constant(int variables, double value);
  // c + sum_v coefficients(v) o_v
  static OffsetPolynomial affine(double c, const Eigen::VectorXd& coefficients);

  int variables() const { return variables_; }
  const std::map<Exponents, double>& terms() const { return terms_; }
  int degree() const;

  OffsetPolynomial operator+(const OffsetPolynomial& other) const;
  OffsetPolynomial operator-(const OffsetPolynomial& other) const;
  OffsetPolynomial operator*(const OffsetPolynomial& other) const;

  double evaluate(const Eigen::VectorXd& offsets) const;

 private:
  void add(const Exponents& e, double c);
  int variables_;
  std::map<Exponents, double> terms_;
};

// Determinant by Laplace expansion along the first row (the minors here are at most 4 x 4).
OffsetPolynomial determinant(const std::vector<std::vector<OffsetPolynomial>>& matrix);

}  // namespace tdoa::minimal
