#include "minimal/action_matrix.h"

#include "minimal/distance_constraints.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <complex>
#include <map>
#include <numeric>

namespace tdoa::minimal {
namespace {

using Exponents = OffsetPolynomial::Exponents;

int total_degree(const Exponents& e) { return std::accumulate(e.begin(), e.end(), 0); }

// Every exponent vector of `variables` entries with total degree <= degree.
void all_monomials(int variables, int degree, std::vector<Exponents>* out) {
  Exponents e(static_cast<std::size_t>(variables), 0);
  const auto recurse = [&](const auto& self, int variable, int left) -> void {
    if (variable == variables) {
      out->push_back(e);
      return;
    }
    for (int power = 0; power <= left; ++power) {
      e[static_cast<std::size_t>(variable)] = power;
      self(self, variable + 1, left - power);
    }
    e[static_cast<std::size_t>(variable)] = 0;
  };
  recurse(recurse, 0, degree);
}

// The rows of Q^T b below the rank of a (the part of b orthogonal to a's columns).
Eigen::MatrixXd project_out(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::Index* rank) {
  if (a.cols() == 0) {
    *rank = 0;
    return b;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  *rank = qr.rank();
  const Eigen::MatrixXd qtb = qr.householderQ().transpose() * b;
  return qtb.bottomRows(qtb.rows() - *rank);
}

}  // namespace

ActionMatrixRoots solve_by_action_matrix(const std::vector<OffsetPolynomial>& constraints, int variables,
                                         const ActionMatrixOptions& options) {
  ActionMatrixRoots out;
  const int m = options.solutions;
  const auto x = static_cast<std::size_t>(options.action_variable);
  if (options.action_variable < 0 || options.action_variable >= variables) {
    out.reason = "the action variable is not one of the unknowns";
    return out;
  }
  const std::vector<OffsetPolynomial> rows = macaulay_expand(constraints, options.degree);
  if (rows.empty() || m <= 0 || options.basis_degree >= options.degree) {
    out.reason = "no template (no constraints, or a basis degree not below the expansion degree)";
    return out;
  }

  // Columns: E (the rest) | R (x times a permissible monomial, itself not permissible) | P.
  std::vector<Exponents> permissible;
  all_monomials(variables, options.basis_degree, &permissible);
  std::map<Exponents, int> kind;  // 0 E, 1 R, 2 P
  for (const OffsetPolynomial& p : rows) {
    for (const auto& [e, c] : p.terms()) kind.emplace(e, 0);
  }
  for (const Exponents& e : permissible) kind[e] = 2;
  for (const Exponents& e : permissible) {
    Exponents shifted = e;
    shifted[x] += 1;
    if (total_degree(shifted) > options.basis_degree) kind[shifted] = 1;
  }
  std::vector<Exponents> order[3];
  for (const auto& [e, k] : kind) order[k].push_back(e);
  std::map<Exponents, Eigen::Index> column;
  Eigen::Index next = 0;
  for (const auto& group : order) {
    for (const Exponents& e : group) column[e] = next++;
  }
  const auto ne = static_cast<Eigen::Index>(order[0].size()), nr = static_cast<Eigen::Index>(order[1].size()),
             np = static_cast<Eigen::Index>(order[2].size());
  if (np < m) {
    out.reason = "fewer permissible monomials than solutions";
    return out;
  }
  Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), next);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto row = static_cast<Eigen::Index>(r);
    for (const auto& [e, c] : rows[r].terms()) matrix(row, column.at(e)) = c;
    const double norm = matrix.row(row).norm();
    if (norm > 0) matrix.row(row) /= norm;
  }

  // Eliminate E, then R; what is left constrains P alone.
  Eigen::Index rank_e = 0, rank_r = 0;
  const Eigen::MatrixXd rp = project_out(matrix.leftCols(ne), matrix.rightCols(nr + np), &rank_e);
  const Eigen::MatrixXd p_only = project_out(rp.leftCols(nr), rp.rightCols(np), &rank_r);
  if (rank_r < nr) {
    out.reason = "the template does not reduce every shifted monomial (rank " + std::to_string(rank_r) + " of " +
                 std::to_string(nr) + ")";
    return out;
  }
  // Basis selection: the best-conditioned np - m columns of P are eliminated, the other m form
  // the basis B.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> pivot(p_only);
  if (pivot.rank() < np - m) {
    out.reason = "the constraints leave more than " + std::to_string(m) + " solutions (degenerate input)";
    return out;
  }
  std::vector<Eigen::Index> reducible, basis;  // indices within P
  for (Eigen::Index k = 0; k < np; ++k) (k < np - m ? reducible : basis).push_back(pivot.colsPermutation().indices()(k));

  // Every R and reducible P monomial as a combination of the basis, valid at every root:
  // [N_R N_P\B] v = -N_B v_B, solved on the rows left after eliminating E.
  Eigen::MatrixXd lhs(rp.rows(), nr + np - m), rhs(rp.rows(), m);
  lhs.leftCols(nr) = rp.leftCols(nr);
  for (std::size_t k = 0; k < reducible.size(); ++k) lhs.col(nr + static_cast<Eigen::Index>(k)) = rp.col(nr + reducible[k]);
  for (std::size_t k = 0; k < basis.size(); ++k) rhs.col(static_cast<Eigen::Index>(k)) = -rp.col(nr + basis[k]);
  const Eigen::MatrixXd reduction = lhs.colPivHouseholderQr().solve(rhs);  // (nr + np - m) x m

  // Value of any R or P monomial (index in `column`) as a row over the basis.
  std::map<Eigen::Index, Eigen::Index> reduced_row, basis_position;
  for (Eigen::Index k = 0; k < nr; ++k) reduced_row[ne + k] = k;
  for (std::size_t k = 0; k < reducible.size(); ++k) reduced_row[ne + nr + reducible[k]] = nr + static_cast<Eigen::Index>(k);
  for (std::size_t k = 0; k < basis.size(); ++k) basis_position[ne + nr + basis[k]] = static_cast<Eigen::Index>(k);
  const auto as_basis = [&](Eigen::Index col) -> Eigen::RowVectorXd {
    const auto b = basis_position.find(col);
    if (b != basis_position.end()) return Eigen::RowVectorXd::Unit(m, b->second);
    return reduction.row(reduced_row.at(col));
  };

  Eigen::MatrixXd action(m, m);
  for (std::size_t k = 0; k < basis.size(); ++k) {
    Exponents shifted = order[2][static_cast<std::size_t>(basis[k])];
    shifted[x] += 1;
    action.row(static_cast<Eigen::Index>(k)) = as_basis(column.at(shifted));
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(action);
  if (eigen.info() != Eigen::Success) {
    out.reason = "the eigenvalue problem did not converge";
    return out;
  }
  out.complex = m;
  // Read the variables off each eigenvector (the basis monomials' values at a root).
  const Exponents one(static_cast<std::size_t>(variables), 0);
  Eigen::MatrixXd readout(variables + 1, m);
  readout.row(0) = as_basis(column.at(one));
  for (int v = 0; v < variables; ++v) {
    Exponents e = one;
    e[static_cast<std::size_t>(v)] = 1;
    readout.row(v + 1) = as_basis(column.at(e));
  }
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::VectorXcd values = readout.cast<std::complex<double>>() * eigen.eigenvectors().col(k);
    if (std::abs(values(0)) < 1e-12 * values.cwiseAbs().maxCoeff()) continue;  // not an affine root
    const Eigen::VectorXcd root = values.tail(variables) / values(0);
    out.all.push_back(root);
    if (root.imag().cwiseAbs().maxCoeff() > 1e-8 * std::max(1.0, root.real().cwiseAbs().maxCoeff())) continue;
    out.real.push_back(root.real());
  }
  if (out.real.empty()) out.reason = "all " + std::to_string(m) + " solutions are complex";
  return out;
}

}  // namespace tdoa::minimal
