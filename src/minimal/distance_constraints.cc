#include "minimal/distance_constraints.h"

#include "minimal/rank_constraints.h"

#include <cstdint>
#include <functional>
#include <map>

namespace tdoa::minimal {

std::vector<OffsetPolynomial> distance_constraints(const Eigen::MatrixXd& f, int low, bool receivers_lower,
                                                  int first_axis) {
  const int variables = static_cast<int>(f.cols());
  const auto compacted = compacted_measurements(f);  // (k-1) x (n-1)
  const std::size_t rows = receivers_lower ? compacted.size() : (compacted.empty() ? 0 : compacted[0].size());
  const std::size_t axes = receivers_lower ? (compacted.empty() ? 0 : compacted[0].size()) : compacted.size();
  if (first_axis < 0 || static_cast<std::size_t>(first_axis + low) > axes) return {};
  const auto entry = [&](std::size_t lower_index, int axis) -> const OffsetPolynomial& {
    const auto a = static_cast<std::size_t>(first_axis + axis);
    return receivers_lower ? compacted[lower_index][a] : compacted[a][lower_index];
  };
  // d_ab^2 = g_ab + o_b^2 with g_ab = f_ab^2 - 2 f_ab o_b.
  const auto squared_distance = [&](Eigen::Index i, Eigen::Index j) {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(variables);
    c(j) = -2 * f(i, j);
    Eigen::VectorXd unit = Eigen::VectorXd::Zero(variables);
    unit(j) = 1;
    const OffsetPolynomial o = OffsetPolynomial::affine(0, unit);
    return OffsetPolynomial::affine(f(i, j) * f(i, j), c) + o * o;
  };
  const OffsetPolynomial minus_two = OffsetPolynomial::constant(variables, -2.0);
  const OffsetPolynomial two = OffsetPolynomial::constant(variables, 2.0);
  std::vector<std::vector<OffsetPolynomial>> w;
  for (std::size_t a = 0; a < rows; ++a) {
    const auto lower = static_cast<Eigen::Index>(a + 1);
    std::vector<OffsetPolynomial> row;
    for (int p = 0; p < low; ++p) {
      for (int q = p; q < low; ++q) row.push_back(p == q ? entry(a, p) * entry(a, p) : two * entry(a, p) * entry(a, q));
    }
    for (int p = 0; p < low; ++p) row.push_back(minus_two * entry(a, p));
    const OffsetPolynomial difference = receivers_lower ? squared_distance(lower, 0) - squared_distance(0, 0)
                                                        : squared_distance(0, lower) - squared_distance(0, 0);
    row.push_back(OffsetPolynomial::constant(variables, 0.0) - difference);
    w.push_back(std::move(row));
  }
  if (w.empty() || w.size() < w[0].size()) return {};
  return maximal_minors(w);
}

std::vector<OffsetPolynomial> maximal_minors(const std::vector<std::vector<OffsetPolynomial>>& matrix) {
  const std::size_t rows = matrix.size(), columns = matrix.empty() ? 0 : matrix[0].size();
  if (columns == 0 || rows < columns || rows > 30) return {};
  // minor(S) over the last |S| columns, expanded along the first of them; memoized by row set.
  std::map<std::uint32_t, OffsetPolynomial> memo;
  const int variables = matrix[0][0].variables();
  std::function<const OffsetPolynomial&(std::uint32_t, std::size_t)> minor = [&](std::uint32_t set,
                                                                                 std::size_t size) -> const OffsetPolynomial& {
    const auto found = memo.find(set);
    if (found != memo.end()) return found->second;
    OffsetPolynomial result(variables);
    const std::size_t column = columns - size;
    if (size == 1) {
      for (std::size_t r = 0; r < rows; ++r) {
        if (set >> r & 1U) result = matrix[r][column];
      }
    } else {
      int sign = 1;
      for (std::size_t r = 0; r < rows; ++r) {
        if (!(set >> r & 1U)) continue;
        const OffsetPolynomial term = matrix[r][column] * minor(set & ~(1U << r), size - 1);
        result = sign > 0 ? result + term : result - term;
        sign = -sign;
      }
    }
    return memo.emplace(set, std::move(result)).first->second;
  };
  std::vector<OffsetPolynomial> out;
  // Row subsets of size `columns` in lexicographic order.
  std::vector<std::size_t> pick(columns);
  for (std::size_t c = 0; c < columns; ++c) pick[c] = c;
  while (true) {
    std::uint32_t set = 0;
    for (const std::size_t r : pick) set |= 1U << r;
    out.push_back(minor(set, columns));
    std::size_t c = columns;
    while (c > 0 && pick[c - 1] == rows - columns + c - 1) --c;
    if (c == 0) break;
    ++pick[c - 1];
    for (std::size_t d = c; d < columns; ++d) pick[d] = pick[d - 1] + 1;
  }
  return out;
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
