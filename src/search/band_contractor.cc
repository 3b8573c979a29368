// The interval Newton narrowing of receiver cells (band_contractor.h). Interval arithmetic under
// protected rounding throughout; compiled with -frounding-math. The double matrices here only
// precondition, so their rounding cannot affect soundness.
#include "search/band_contractor.h"
#include "search/interval.h"
#include "search/search_side.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace tdoa::search {
namespace {

// Intersects *a with b; false if that is empty.
bool intersect(Interval* a, const Interval& b) {
  const double lo = std::max(a->inf(), b.inf()), hi = std::min(a->sup(), b.sup());
  if (!(lo <= hi)) return false;
  *a = Interval(lo, hi);
  return true;
}

// Reweightings per consistency check of the receiver rows (rows_are_empty), and how often the
// weights are tried as a certificate.
constexpr int kLawsonRounds = 40;
constexpr int kLawsonCheckEvery = 8;

double middle(const Interval& a) { return std::clamp(0.5 * a.inf() + 0.5 * a.sup(), a.inf(), a.sup()); }


// One signal linearized over the cell: e_i = |M_i - S| + w - d_i for its heard receivers.
struct Linearized {
  std::size_t signal = 0;
  std::vector<int> receivers;
  std::vector<Interval> ux, uy;  // (M_i - S) / |M_i - S| over the boxes: d e_i / d M_i
  std::vector<Interval> e0;      // e_i at the centre
  Interval dsx, dsy, dw;         // the source and emission boxes less their centres
  double sx0 = 0, sy0 = 0, w0 = 0;
  Eigen::MatrixXd centre;        // d e / d (Sx, Sy, w) at the centre, k x 3 (preconditioning only)
};

// Gauss-Seidel on G x = beta (intervals, G close to the identity), narrowing x; false if empty.
bool gauss_seidel(const std::vector<Interval>& g, const std::vector<Interval>& beta, std::vector<Interval>* x) {
  const std::size_t d = x->size();
  for (std::size_t l = 0; l < d; ++l) {
    const Interval& diagonal = g[l * d + l];
    if (!(diagonal.inf() > 0 || diagonal.sup() < 0)) continue;
    Interval t = beta[l];
    for (std::size_t c = 0; c < d; ++c) {
      if (c != l) t -= g[l * d + c] * (*x)[c];
    }
    if (!intersect(&(*x)[l], t / diagonal)) return false;
  }
  return true;
}

// G = P [A] and beta = P [b] for a double P (d x K), intervals A (K x d, row-major) and b (K).
void precondition(const Eigen::MatrixXd& p, const std::vector<Interval>& a, const std::vector<Interval>& b,
                  std::size_t d, std::vector<Interval>* g, std::vector<Interval>* beta) {
  const std::size_t rows = b.size();
  g->assign(d * d, Interval(0));
  beta->assign(d, Interval(0));
  for (std::size_t l = 0; l < d; ++l) {
    for (std::size_t r = 0; r < rows; ++r) {
      const double weight = p(static_cast<Eigen::Index>(l), static_cast<Eigen::Index>(r));
      if (weight == 0) continue;
      for (std::size_t c = 0; c < d; ++c) (*g)[l * d + c] += weight * a[r * d + c];
      (*beta)[l] += weight * b[r];
    }
  }
}

// True if the stacked receiver rows [a_r] . dm in [b_r] are proven to leave no dm in its box.
// The certificate: weights y on the rows. Whatever y is, every dm the rows allow has
// (sum_r y_r [a_r]) . dm in sum_r y_r [b_r]; both sides are evaluated in intervals over the box, so
// only that check is certified, not the weights. They come from Lawson's reweighted least squares
// for the Chebyshev problem of the rows' midpoints, each scaled by its half-width, with the box's
// half-widths as rows too: the weights tend to that problem's dual multipliers, and y_r is the
// weight times the residual's sign over the half-width. It gives up as soon as an iterate fits
// every midpoint row and the box (no y exists for the midpoints then).
bool rows_are_empty(const std::vector<Interval>& a, const std::vector<Interval>& b, const std::vector<Interval>& dm) {
  const std::size_t rows = b.size(), d = dm.size();
  if (rows <= 1) return false;
  const auto total = static_cast<Eigen::Index>(rows + d);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(total, static_cast<Eigen::Index>(d));
  Eigen::VectorXd target = Eigen::VectorXd::Zero(total);
  std::vector<double> half(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    half[r] = 0.5 * (b[r].sup() - b[r].inf());
    if (!(half[r] > 0) || !std::isfinite(half[r])) return false;
    double moved = 0;  // the rows over x = dm - its middle
    for (std::size_t k = 0; k < d; ++k) {
      const double coefficient = middle(a[r * d + k]);
      g(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = coefficient / half[r];
      moved += coefficient * middle(dm[k]);
    }
    target(static_cast<Eigen::Index>(r)) = (middle(b[r]) - moved) / half[r];
  }
  for (std::size_t k = 0; k < d; ++k) {
    const double box = 0.5 * (dm[k].sup() - dm[k].inf());
    if (!(box > 0)) return false;
    g(static_cast<Eigen::Index>(rows + k), static_cast<Eigen::Index>(k)) = 1 / box;
  }
  auto certified_empty = [&](const Eigen::VectorXd& weight, const Eigen::VectorXd& residual) {
    std::vector<Interval> coefficient(d, Interval(0));
    Interval rhs(0);
    for (std::size_t r = 0; r < rows; ++r) {
      const auto ri = static_cast<Eigen::Index>(r);
      const double y = weight(ri) * (residual(ri) > 0 ? 1 : -1) / half[r];
      for (std::size_t k = 0; k < d; ++k) coefficient[k] += y * a[r * d + k];
      rhs += y * b[r];
    }
    Interval lhs(0);
    for (std::size_t k = 0; k < d; ++k) lhs += coefficient[k] * dm[k];
    return lhs.sup() < rhs.inf() || rhs.sup() < lhs.inf();
  };
  Eigen::VectorXd weight = Eigen::VectorXd::Constant(total, 1.0 / static_cast<double>(total));
  for (int round = 1; round <= kLawsonRounds; ++round) {
    const Eigen::MatrixXd normal = g.transpose() * weight.asDiagonal() * g;
    const Eigen::VectorXd x = normal.ldlt().solve(g.transpose() * weight.asDiagonal() * target);
    if (!x.allFinite()) return false;
    const Eigen::VectorXd residual = g * x - target;
    if (residual.cwiseAbs().maxCoeff() <= 1) return false;
    const Eigen::VectorXd next = weight.cwiseProduct(residual.cwiseAbs());
    const double sum = next.sum();
    if (!(sum > 0)) return false;
    weight = next / sum;
    if (round % kLawsonCheckEvery == 0 && certified_empty(weight, residual)) return true;
  }
  return false;
}

// Gauss-Seidel rows for a system of d + 1 rows in d unknowns, [J] x in [rhs], preconditioned
// not by the pseudo-inverse p but, per unknown and end, by the row y = p_l + alpha v (v the left
// null vector of the centre matrix) whose bound on that end is least: the pseudo-inverse bounds
// the parallelepiped of all d + 1 slabs, while near a signal's best fit the slabs cut each other
// down to a sliver that only such a row sees (the dual of the linear program for that bound).
// Any y gives a valid row, so only the double choice of alpha is heuristic. False: empty.
bool dual_rows(const Eigen::MatrixXd& p, const Eigen::MatrixXd& centre, const std::vector<Interval>& jacobian,
               const std::vector<Interval>& rhs, std::vector<Interval>* x) {
  const Eigen::Index k = centre.rows(), d = centre.cols();
  if (k != d + 1) return true;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(centre);
  const Eigen::VectorXd v = qr.householderQ() * Eigen::VectorXd::Unit(k, d);
  std::vector<double> c(static_cast<std::size_t>(k)), h(c);
  for (Eigen::Index q = 0; q < k; ++q) {
    const Interval& r = rhs[static_cast<std::size_t>(q)];
    c[static_cast<std::size_t>(q)] = middle(r), h[static_cast<std::size_t>(q)] = 0.5 * (r.sup() - r.inf());
  }
  std::vector<Interval> g(static_cast<std::size_t>(d));
  for (Eigen::Index l = 0; l < d; ++l) {
    for (const double side : {1.0, -1.0}) {
      // The bound side * sum_q y_q c_q + sum_q |y_q| h_q is convex and piecewise linear in alpha:
      // least at a breakpoint.
      auto bound = [&](double alpha) {
        double sum = 0;
        for (Eigen::Index q = 0; q < k; ++q) {
          const double y = p(l, q) + alpha * v(q);
          sum += side * y * c[static_cast<std::size_t>(q)] + std::abs(y) * h[static_cast<std::size_t>(q)];
        }
        return sum;
      };
      double best_alpha = 0, best = bound(0);
      for (Eigen::Index q = 0; q < k; ++q) {
        if (v(q) == 0) continue;
        const double alpha = -p(l, q) / v(q);
        if (const double value = bound(alpha); value < best) best = value, best_alpha = alpha;
      }
      if (best_alpha == 0) continue;  // the pseudo-inverse row, already applied
      std::fill(g.begin(), g.end(), Interval(0));
      Interval t(0);
      for (Eigen::Index q = 0; q < k; ++q) {
        const double y = p(l, q) + best_alpha * v(q);
        for (Eigen::Index col = 0; col < d; ++col) g[static_cast<std::size_t>(col)] += y * jacobian[static_cast<std::size_t>(q * d + col)];
        t += y * rhs[static_cast<std::size_t>(q)];
      }
      const Interval& diagonal = g[static_cast<std::size_t>(l)];
      if (!(diagonal.inf() > 0 || diagonal.sup() < 0)) continue;
      for (Eigen::Index col = 0; col < d; ++col) {
        if (col != l) t -= g[static_cast<std::size_t>(col)] * (*x)[static_cast<std::size_t>(col)];
      }
      if (!intersect(&(*x)[static_cast<std::size_t>(l)], t / diagonal)) return false;
    }
  }
  return true;
}

Eigen::MatrixXd middles(const std::vector<Interval>& a, std::size_t rows, std::size_t cols) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = middle(a[r * cols + c]);
  }
  return m;
}

}  // namespace

Narrowing narrow_cell(const BandProblem& problem, const std::vector<SignalData>& signals, int n,
                      std::vector<double>* lo, std::vector<double>* hi, std::vector<PlaneBox>* regions) {
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem);
  const double tolerance = (c * Interval(problem.eps)).sup();
  const Interval allowed(-tolerance, tolerance);  // e_i must lie here
  const std::size_t d = lo->size();

  // The receivers' boxes and centres.
  std::vector<Interval> mx(static_cast<std::size_t>(n), Interval(0)), my(mx);
  std::vector<double> m0x(static_cast<std::size_t>(n), 0.0), m0y(m0x);
  std::vector<double> centre(d);
  for (std::size_t k = 0; k < d; ++k) centre[k] = middle(Interval((*lo)[k], (*hi)[k]));
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (gauge_x_index(i) >= 0) {
      const auto k = static_cast<std::size_t>(gauge_x_index(i));
      mx[ui] = Interval((*lo)[k], (*hi)[k]), m0x[ui] = centre[k];
    }
    if (gauge_y_index(i) >= 0) {
      const auto k = static_cast<std::size_t>(gauge_y_index(i));
      my[ui] = Interval((*lo)[k], (*hi)[k]), m0y[ui] = centre[k];
    }
  }

  // Linearize every signal that has a source region.
  std::vector<Linearized> terms;
  for (std::size_t j = 0; j < signals.size(); ++j) {
    PlaneBox& region = (*regions)[j];
    if (std::isnan(region.x_lo)) continue;
    const SignalData& signal = signals[j];
    const Interval sx(region.x_lo, region.x_hi), sy(region.y_lo, region.y_hi);
    Linearized t;
    t.signal = j;
    t.receivers = signal.heard;
    const std::size_t k = signal.heard.size();
    // The emissions that fit every receiver for some source in the region.
    Interval w(-kernel::kInfinity, kernel::kInfinity);
    std::vector<Interval> range(k);
    bool usable = true;
    t.ux.resize(k), t.uy.resize(k);
    for (std::size_t q = 0; q < k; ++q) {
      const auto i = static_cast<std::size_t>(signal.heard[q]);
      range[q] = c * Interval(signal.time[q]);
      const Interval dx = mx[i] - sx, dy = my[i] - sy;
      const Interval distance = upward_sqrt(CGAL::square(dx) + CGAL::square(dy));
      if (!intersect(&w, range[q] + allowed - distance)) return Narrowing::kEmpty;
      if (distance.inf() <= 0) {
        usable = false;
        continue;
      }
      t.ux[q] = dx / distance, t.uy[q] = dy / distance;
      intersect(&t.ux[q], Interval(-1, 1)), intersect(&t.uy[q], Interval(-1, 1));
    }
    if (!usable) {
      region.x_lo = std::nan("");  // a receiver box may touch the source: let the cones retry later
      continue;
    }
    t.sx0 = middle(sx), t.sy0 = middle(sy), t.w0 = middle(w);
    t.dsx = sx - t.sx0, t.dsy = sy - t.sy0, t.dw = w - t.w0;
    t.e0.resize(k);
    t.centre.resize(static_cast<Eigen::Index>(k), 3);
    for (std::size_t q = 0; q < k; ++q) {
      const auto i = static_cast<std::size_t>(signal.heard[q]);
      t.e0[q] = upward_sqrt(CGAL::square(Interval(m0x[i]) - t.sx0) + CGAL::square(Interval(m0y[i]) - t.sy0)) + t.w0 -
                range[q];
      t.centre.row(static_cast<Eigen::Index>(q)) << -middle(t.ux[q]), -middle(t.uy[q]), 1;
    }
    terms.push_back(std::move(t));
  }
  if (terms.empty()) return Narrowing::kSame;

  // The receivers: one condition per left null vector of each signal's source Jacobian.
  std::vector<Interval> a, b;  // K x d (row-major) and K
  for (const Linearized& t : terms) {
    const auto k = static_cast<Eigen::Index>(t.receivers.size());
    if (k <= 3) continue;
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(t.centre);
    const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(k, k);
    for (Eigen::Index v = 3; v < k; ++v) {
      std::vector<Interval> row(d, Interval(0));
      Interval rhs(0), source_x(0), source_y(0), emission(0);
      for (Eigen::Index r = 0; r < k; ++r) {
        const double weight = q(r, v);
        const auto ur = static_cast<std::size_t>(r);
        const int i = t.receivers[ur];
        if (gauge_x_index(i) >= 0) row[static_cast<std::size_t>(gauge_x_index(i))] += weight * t.ux[ur];
        if (gauge_y_index(i) >= 0) row[static_cast<std::size_t>(gauge_y_index(i))] += weight * t.uy[ur];
        rhs += weight * (allowed - t.e0[ur]);
        source_x -= weight * t.ux[ur];
        source_y -= weight * t.uy[ur];
        emission += Interval(weight);
      }
      rhs -= source_x * t.dsx + source_y * t.dsy + emission * t.dw;
      a.insert(a.end(), row.begin(), row.end());
      b.push_back(rhs);
    }
  }
  std::vector<Interval> dm(d);
  for (std::size_t k = 0; k < d; ++k) dm[k] = Interval((*lo)[k], (*hi)[k]) - centre[k];
  if (b.size() >= d) {
    // Weighted least squares: rows with wide right-hand sides (poorly localized sources) count
    // less in the preconditioner, so that the sharp ones set the narrowing.
    Eigen::MatrixXd weighted = middles(a, b.size(), d);
    for (std::size_t r = 0; r < b.size(); ++r) {
      const double spread = std::max(b[r].sup() - b[r].inf(), 1e-300);
      weighted.row(static_cast<Eigen::Index>(r)) /= spread;
    }
    Eigen::MatrixXd p = weighted.completeOrthogonalDecomposition().pseudoInverse();
    for (std::size_t r = 0; r < b.size(); ++r) {
      p.col(static_cast<Eigen::Index>(r)) /= std::max(b[r].sup() - b[r].inf(), 1e-300);
    }
    if (p.allFinite()) {
      std::vector<Interval> g, beta;
      precondition(p, a, b, d, &g, &beta);
      if (!gauss_seidel(g, beta, &dm)) return Narrowing::kEmpty;
    }
  }
  if (rows_are_empty(a, b, dm)) return Narrowing::kEmpty;
  Narrowing outcome = Narrowing::kSame;
  for (std::size_t k = 0; k < d; ++k) {
    const Interval now = dm[k] + centre[k];
    const double new_lo = std::max((*lo)[k], now.inf()), new_hi = std::min((*hi)[k], now.sup());
    if (!(new_lo <= new_hi)) return Narrowing::kEmpty;
    if (new_lo > (*lo)[k] || new_hi < (*hi)[k]) outcome = Narrowing::kNarrowed;
    (*lo)[k] = new_lo, (*hi)[k] = new_hi;
  }

  // Each source and emission, with the receivers narrowed.
  for (Linearized& t : terms) {
    const std::size_t k = t.receivers.size();
    const Eigen::MatrixXd p = t.centre.completeOrthogonalDecomposition().pseudoInverse();
    if (!p.allFinite()) continue;
    std::vector<Interval> jacobian(k * 3), rhs(k);
    for (std::size_t q = 0; q < k; ++q) {
      const int i = t.receivers[q];
      jacobian[q * 3] = -t.ux[q], jacobian[q * 3 + 1] = -t.uy[q], jacobian[q * 3 + 2] = Interval(1);
      Interval moved(0);
      if (gauge_x_index(i) >= 0) moved += t.ux[q] * dm[static_cast<std::size_t>(gauge_x_index(i))];
      if (gauge_y_index(i) >= 0) moved += t.uy[q] * dm[static_cast<std::size_t>(gauge_y_index(i))];
      rhs[q] = allowed - t.e0[q] - moved;
    }
    std::vector<Interval> g, beta, offsets{t.dsx, t.dsy, t.dw};
    precondition(p, jacobian, rhs, 3, &g, &beta);
    if (!gauss_seidel(g, beta, &offsets)) return Narrowing::kEmpty;
    if (!dual_rows(p, t.centre, jacobian, rhs, &offsets)) return Narrowing::kEmpty;
    PlaneBox& region = (*regions)[t.signal];
    const Interval sx = offsets[0] + t.sx0, sy = offsets[1] + t.sy0;
    const PlaneBox narrowed{std::max(region.x_lo, sx.inf()), std::min(region.x_hi, sx.sup()),
                            std::max(region.y_lo, sy.inf()), std::min(region.y_hi, sy.sup())};
    if (!(narrowed.x_lo <= narrowed.x_hi && narrowed.y_lo <= narrowed.y_hi)) return Narrowing::kEmpty;
    if (narrowed.x_lo > region.x_lo || narrowed.x_hi < region.x_hi || narrowed.y_lo > region.y_lo ||
        narrowed.y_hi < region.y_hi) {
      outcome = Narrowing::kNarrowed;
    }
    region = narrowed;
  }
  return outcome;
}

}  // namespace tdoa::search
