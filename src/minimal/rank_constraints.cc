#include "minimal/rank_constraints.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numeric>

namespace tdoa::minimal {
namespace {

// Null spaces up to this dimension are solved (2: monomial consistency; more: eigenvalues).
constexpr int kMaxNullDimension = 12;

}  // namespace

std::vector<std::vector<OffsetPolynomial>> compacted_measurements(const Eigen::MatrixXd& f) {
  const Eigen::Index k = f.rows(), n = f.cols();
  const int variables = static_cast<int>(n);
  std::vector<std::vector<OffsetPolynomial>> out;
  for (Eigen::Index i = 1; i < k; ++i) {
    std::vector<OffsetPolynomial> row;
    for (Eigen::Index j = 1; j < n; ++j) {
      Eigen::VectorXd coefficients = Eigen::VectorXd::Zero(variables);
      coefficients(j) = -2 * (f(i, j) - f(0, j));
      coefficients(0) = 2 * (f(i, 0) - f(0, 0));
      const double constant = f(i, j) * f(i, j) - f(0, j) * f(0, j) - f(i, 0) * f(i, 0) + f(0, 0) * f(0, 0);
      row.push_back(OffsetPolynomial::affine(constant, coefficients));
    }
    out.push_back(std::move(row));
  }
  return out;
}

namespace {

// Every subset of `size` indices out of `count`, in lexicographic order.
std::vector<std::vector<int>> subsets(int count, int size) {
  std::vector<std::vector<int>> out;
  std::vector<int> current;
  std::function<void(int)> recurse = [&](int start) {
    if (static_cast<int>(current.size()) == size) {
      out.push_back(current);
      return;
    }
    for (int v = start; v < count; ++v) {
      current.push_back(v);
      recurse(v + 1);
      current.pop_back();
    }
  };
  recurse(0);
  return out;
}

void threshold_exceeded(double misfit, std::string* reason) {
  *reason = "no point of the null space is consistent as monomials (misfit " + std::to_string(misfit) + ")";
}

// The monomial vectors of the null space are v(t) = a + t b (the constant monomial fixed to 1;
// null spaces of dimension 2). The true one is also consistent as monomials: v[o_v m] =
// v[o_v] v[m] for every pair present, which is quadratic in t.
std::vector<Eigen::VectorXd> consistent_null_vectors(const Eigen::MatrixXd& basis,
                                       const std::map<OffsetPolynomial::Exponents, int>& columns, int constant,
                                       std::string* reason) {
  const Eigen::Index q = basis.cols();
  const Eigen::RowVectorXd constant_row = basis.row(constant);
  if (!(constant_row.norm() > 1e-12)) {
    *reason = "the null space has no constant term (offsets at infinity)";
    return {};
  }
  // c0: the smallest c with constant_row c = 1; w: the directions keeping it.
  const Eigen::VectorXd c0 = constant_row.transpose() / constant_row.squaredNorm();
  const Eigen::JacobiSVD<Eigen::MatrixXd> row_svd(constant_row, Eigen::ComputeFullV);
  const Eigen::MatrixXd w = row_svd.matrixV().rightCols(q - 1);
  const Eigen::VectorXd a = basis * c0;
  const Eigen::MatrixXd b = basis * w;  // monomials x (q - 1)
  if (q == 1) return {a};

  // One free parameter t (q = 2): each relation is a quadratic c0 + c1 t + c2 t^2.
  std::vector<Eigen::VectorXd> rows;
  for (const auto& [e, column] : columns) {
    for (std::size_t variable = 0; variable < e.size(); ++variable) {
      if (e[variable] == 0) continue;
      OffsetPolynomial::Exponents rest = e, single(e.size(), 0);
      rest[variable] -= 1;
      single[variable] = 1;
      if (std::accumulate(rest.begin(), rest.end(), 0) == 0) continue;  // e is o_v itself
      const auto r = columns.find(rest), s = columns.find(single);
      if (r == columns.end() || s == columns.end()) continue;
      // v_e - v_single v_rest = 0.
      Eigen::VectorXd row(3);
      const int i_e = column, i_r = r->second, i_s = s->second;
      row(0) = a(i_e) - a(i_s) * a(i_r);
      row(1) = b(i_e, 0) - a(i_s) * b(i_r, 0) - b(i_s, 0) * a(i_r);
      row(2) = -b(i_s, 0) * b(i_r, 0);
      const double norm = row.norm();
      if (norm > 0) rows.push_back(row / norm);
    }
  }
  if (rows.empty()) {
    *reason = "no monomial relations to fix the null space";
    return {};
  }
  // One parameter: every relation is c0 + c1 t + c2 t^2 = 0. The roots of each are candidates;
  // the one that satisfies all relations best is taken (the linearization of the relations is
  // unreliable here: the null space's extra direction is often a solution "at infinity", which
  // makes the t^2 column vanish).
  auto misfit = [&](double t) {
    double sum = 0;
    for (const Eigen::VectorXd& row : rows) {
      const double r = row(0) + row(1) * t + row(2) * t * t;
      sum += r * r;
    }
    return sum;
  };
  std::vector<double> candidates;
  for (const Eigen::VectorXd& row : rows) {
    const double k0 = row(0), c1 = row(1), c2 = row(2);
    if (std::abs(c2) > 1e-9) {
      const double disc = c1 * c1 - 4 * c2 * k0;
      if (disc >= 0) {
        const double root = std::sqrt(disc);
        // The numerically stable pair of roots.
        const double qq = -0.5 * (c1 + (c1 >= 0 ? root : -root));
        candidates.push_back(qq / c2);
        if (qq != 0) candidates.push_back(k0 / qq);
      } else {
        candidates.push_back(-c1 / (2 * c2));
      }
    } else if (std::abs(c1) > 1e-9) {
      candidates.push_back(-k0 / c1);
    }
  }
  if (candidates.empty()) {
    *reason = "the monomial relations do not involve the free parameter";
    return {};
  }
  // Every candidate that satisfies all relations is a solution (near-equal ones are one); with
  // noisy data none does exactly, and the best is taken with those nearly as good.
  std::vector<std::pair<double, double>> accepted;  // misfit, t
  double best_misfit = std::numeric_limits<double>::infinity();
  for (const double t : candidates) best_misfit = std::min(best_misfit, misfit(t));
  const double threshold = std::max(1e-12 * static_cast<double>(rows.size()), 10 * best_misfit);
  if (!(best_misfit <= 1e-2 * static_cast<double>(rows.size()))) threshold_exceeded(best_misfit, reason);
  for (const double t : candidates) {
    const double m = misfit(t);
    if (!(m <= threshold) || !(best_misfit <= 1e-2 * static_cast<double>(rows.size()))) continue;
    bool duplicate = false;
    for (const auto& [other_misfit, other] : accepted) {
      duplicate = duplicate || std::abs(other - t) <= 1e-6 * std::max(1.0, std::abs(t));
    }
    if (!duplicate) accepted.emplace_back(m, t);
  }
  if (accepted.empty()) {
    threshold_exceeded(best_misfit, reason);
    return {};
  }
  std::sort(accepted.begin(), accepted.end());
  std::vector<Eigen::VectorXd> out;
  for (const auto& [m, t] : accepted) out.push_back(a + b.col(0) * t);
  return out;
}

// Null spaces of dimension q > 2: if the q solutions are affine with independent monomial
// vectors, the null space is spanned by them. For a set B of q monomials whose products with a
// variable x are all monomials of the system, N_xB = N_B C^-1 D C with D the values of x at the
// solutions, so the eigenvalues of N_B^-1 N_xB are those values and each eigenvector w gives a
// solution's monomial vector N w (the Stetter / null-space method). B is chosen by column-
// pivoted QR for conditioning; complex eigenvalues are complex solutions, skipped.
std::vector<Eigen::VectorXd> eigen_null_vectors(const Eigen::MatrixXd& basis,
                                                const std::map<OffsetPolynomial::Exponents, int>& columns,
                                                int constant, int* complex_solutions, std::string* reason) {
  const Eigen::Index q = basis.cols();
  const std::size_t variables = columns.begin()->first.size();
  for (std::size_t x = 0; x < variables; ++x) {
    // Monomials m with x m also a monomial of the system.
    std::vector<std::pair<int, int>> shiftable;  // (row of m, row of x m)
    for (const auto& [e, row] : columns) {
      OffsetPolynomial::Exponents shifted = e;
      shifted[x] += 1;
      const auto it = columns.find(shifted);
      if (it != columns.end()) shiftable.emplace_back(row, it->second);
    }
    if (static_cast<Eigen::Index>(shiftable.size()) < q) continue;
    Eigen::MatrixXd candidates(static_cast<Eigen::Index>(shiftable.size()), q);
    for (std::size_t k = 0; k < shiftable.size(); ++k) candidates.row(static_cast<Eigen::Index>(k)) = basis.row(shiftable[k].first);
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(candidates.transpose());
    if (qr.rank() < q) continue;
    Eigen::MatrixXd nb(q, q), nxb(q, q);
    for (Eigen::Index k = 0; k < q; ++k) {
      const auto& [row, shifted_row] = shiftable[static_cast<std::size_t>(qr.colsPermutation().indices()(k))];
      nb.row(k) = basis.row(row);
      nxb.row(k) = basis.row(shifted_row);
    }
    const Eigen::MatrixXd action = nb.partialPivLu().solve(nxb);
    const Eigen::EigenSolver<Eigen::MatrixXd> eigen(action);
    if (eigen.info() != Eigen::Success) continue;
    *complex_solutions = static_cast<int>(q);
    std::vector<Eigen::VectorXd> out;
    for (Eigen::Index k = 0; k < q; ++k) {
      const Eigen::VectorXcd v = basis.cast<std::complex<double>>() * eigen.eigenvectors().col(k);
      const std::complex<double> scale = v(constant);
      if (std::abs(scale) < 1e-12 * v.cwiseAbs().maxCoeff()) continue;  // at infinity
      const Eigen::VectorXcd normalized = v / scale;
      if (normalized.imag().cwiseAbs().maxCoeff() > 1e-8 * std::max(1.0, normalized.real().cwiseAbs().maxCoeff())) continue;
      out.push_back(normalized.real());
    }
    if (out.empty()) *reason = "all " + std::to_string(q) + " solutions of the linearized constraints are complex";
    return out;
  }
  *reason = "no monomial basis of the " + std::to_string(q) + "-dimensional null space can be shifted";
  return {};
}

}  // namespace

std::vector<OffsetPolynomial> rank_constraints(const Eigen::MatrixXd& f, int rank) {
  const auto compacted = compacted_measurements(f);
  const int rows = static_cast<int>(compacted.size());
  const int cols = rows > 0 ? static_cast<int>(compacted[0].size()) : 0;
  std::vector<OffsetPolynomial> constraints;
  for (const auto& row_set : subsets(rows, rank + 1)) {
    for (const auto& col_set : subsets(cols, rank + 1)) {
      std::vector<std::vector<OffsetPolynomial>> minor;
      for (const int r : row_set) {
        std::vector<OffsetPolynomial> entries;
        for (const int c : col_set) entries.push_back(compacted[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]);
        minor.push_back(std::move(entries));
      }
      constraints.push_back(determinant(minor));
    }
  }
  return constraints;
}

LinearizedOffsets solve_offsets_linearized(const std::vector<OffsetPolynomial>& constraints, int variables,
                                           int expected_null, double tolerance) {
  LinearizedOffsets out;
  // Monomials whose coefficients cancel in every constraint (up to rounding) are not unknowns:
  // kept, their empty columns would add a spurious direction to the null space.
  const OffsetPolynomial::Exponents one(static_cast<std::size_t>(variables), 0);
  std::map<OffsetPolynomial::Exponents, double> largest;
  double overall = 0;
  for (const OffsetPolynomial& p : constraints) {
    double norm = 0;
    for (const auto& [e, c] : p.terms()) norm += c * c;
    norm = std::sqrt(norm);
    if (!(norm > 0)) continue;
    for (const auto& [e, c] : p.terms()) {
      double& l = largest[e];
      l = std::max(l, std::abs(c) / norm);
      overall = std::max(overall, l);
    }
  }
  std::map<OffsetPolynomial::Exponents, int> columns;
  for (const auto& [e, l] : largest) {
    if (l > 1e-12 * overall) columns.emplace(e, 0);
  }
  columns.emplace(one, 0);
  int index = 0;
  for (auto& [e, column] : columns) column = index++;
  out.monomials = index;

  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(constraints.size()), index);
  for (std::size_t r = 0; r < constraints.size(); ++r) {
    for (const auto& [e, c] : constraints[r].terms()) {
      const auto it = columns.find(e);
      if (it != columns.end()) matrix(static_cast<Eigen::Index>(r), it->second) = c;
    }
    const double norm = matrix.row(static_cast<Eigen::Index>(r)).norm();
    if (norm > 0) matrix.row(static_cast<Eigen::Index>(r)) /= norm;
  }
  if (constraints.empty()) {
    out.reason = "there are no rank constraints (too few receivers or senders for a minor)";
    return out;
  }
  if (matrix.rows() < index - kMaxNullDimension) {
    out.reason = std::to_string(matrix.rows()) + " constraints for " + std::to_string(index) + " monomials";
    out.null_dimension = static_cast<int>(index - matrix.rows());
    return out;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(matrix, Eigen::ComputeFullV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  for (Eigen::Index k = 0; k < index; ++k) {
    if (k >= sigma.size() || !(sigma(k) > tolerance * sigma(0))) ++out.null_dimension;
  }
  if (expected_null > 0) {
    if (out.null_dimension > expected_null) {
      out.reason = "the linearized constraints leave a " + std::to_string(out.null_dimension) +
                   "-dimensional null space, more than the case's " + std::to_string(expected_null) +
                   ": degenerate input";
      return out;
    }
    out.null_dimension = expected_null;  // noise lifts the smallest singular values off zero
  }
  const int q = out.null_dimension;
  out.gap = index > q ? sigma(index - q - 1) / sigma(0) : 0;
  if (q == 0) {
    out.reason = "the constraints have no common solution (no null space)";
    return out;
  }
  if (q > kMaxNullDimension) {
    out.reason = "the linearized constraints leave a " + std::to_string(q) + "-dimensional null space";
    return out;
  }
  const Eigen::MatrixXd basis = svd.matrixV().rightCols(q);
  const std::vector<Eigen::VectorXd> vectors =
      q <= 2 ? consistent_null_vectors(basis, columns, columns.at(one), &out.reason)
             : eigen_null_vectors(basis, columns, columns.at(one), &out.complex_solutions, &out.reason);
  if (q <= 2) out.complex_solutions = static_cast<int>(vectors.size());
  for (const Eigen::VectorXd& v : vectors) {
    const double scale = v(columns.at(one));
    Eigen::VectorXd offsets(variables);
    bool complete = true;
    for (int variable = 0; variable < variables; ++variable) {
      OffsetPolynomial::Exponents e = one;
      e[static_cast<std::size_t>(variable)] = 1;
      const auto it = columns.find(e);
      if (it == columns.end()) {
        out.reason = "offset " + std::to_string(variable + 1) + " does not appear linearly in the constraints";
        complete = false;
        break;
      }
      offsets(variable) = v(it->second) / scale;
    }
    if (complete) out.solutions.push_back(offsets);
  }
  return out;
}

}  // namespace tdoa::minimal
