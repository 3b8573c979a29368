#include "minimal/offset_polynomial.h"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace tdoa::minimal {

OffsetPolynomial OffsetPolynomial::constant(int variables, double value) {
  OffsetPolynomial p(variables);
  p.add(Exponents(static_cast<std::size_t>(variables), 0), value);
  return p;
}

OffsetPolynomial OffsetPolynomial::affine(double c, const Eigen::VectorXd& coefficients) {
  const int variables = static_cast<int>(coefficients.size());
  OffsetPolynomial p = constant(variables, c);
  for (int v = 0; v < variables; ++v) {
    if (coefficients(v) == 0) continue;
    Exponents e(static_cast<std::size_t>(variables), 0);
    e[static_cast<std::size_t>(v)] = 1;
    p.add(e, coefficients(v));
  }
  return p;
}

int OffsetPolynomial::degree() const {
  int d = 0;
  for (const auto& [e, c] : terms_) d = std::max(d, std::accumulate(e.begin(), e.end(), 0));
  return d;
}

void OffsetPolynomial::add(const Exponents& e, double c) {
  if (c == 0) return;
  const auto [it, inserted] = terms_.emplace(e, c);
  if (!inserted) {
    it->second += c;
    if (it->second == 0) terms_.erase(it);
  }
}

OffsetPolynomial OffsetPolynomial::operator+(const OffsetPolynomial& other) const {
  OffsetPolynomial sum = *this;
  for (const auto& [e, c] : other.terms_) sum.add(e, c);
  return sum;
}

OffsetPolynomial OffsetPolynomial::operator-(const OffsetPolynomial& other) const {
  OffsetPolynomial difference = *this;
  for (const auto& [e, c] : other.terms_) difference.add(e, -c);
  return difference;
}

OffsetPolynomial OffsetPolynomial::operator*(const OffsetPolynomial& other) const {
  if (variables_ != other.variables_) throw std::invalid_argument("OffsetPolynomial: variable counts differ");
  OffsetPolynomial product(variables_);
  for (const auto& [ea, ca] : terms_) {
    for (const auto& [eb, cb] : other.terms_) {
      Exponents e = ea;
      for (std::size_t v = 0; v < e.size(); ++v) e[v] += eb[v];
      product.add(e, ca * cb);
    }
  }
  return product;
}

double OffsetPolynomial::evaluate(const Eigen::VectorXd& offsets) const {
  double sum = 0;
  for (const auto& [e, c] : terms_) {
    double term = c;
    for (std::size_t v = 0; v < e.size(); ++v) term *= std::pow(offsets(static_cast<Eigen::Index>(v)), e[v]);
    sum += term;
  }
  return sum;
}

OffsetPolynomial determinant(const std::vector<std::vector<OffsetPolynomial>>& matrix) {
  const std::size_t size = matrix.size();
  if (size == 0) throw std::invalid_argument("determinant of an empty matrix");
  if (size == 1) return matrix[0][0];
  OffsetPolynomial result(matrix[0][0].variables());
  for (std::size_t column = 0; column < size; ++column) {
    std::vector<std::vector<OffsetPolynomial>> minor;
    for (std::size_t row = 1; row < size; ++row) {
      std::vector<OffsetPolynomial> entries;
      for (std::size_t c = 0; c < size; ++c) {
        if (c != column) entries.push_back(matrix[row][c]);
      }
      minor.push_back(std::move(entries));
    }
    const OffsetPolynomial term = matrix[0][column] * determinant(minor);
    result = column % 2 == 0 ? result + term : result - term;
  }
  return result;
}

}  // namespace tdoa::minimal
