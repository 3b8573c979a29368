// The interval Newton narrowing of receiver cells (band_contractor.h). Interval arithmetic under
// protected rounding throughout; compiled with -frounding-math. The double matrices here only
// precondition, so their rounding cannot affect soundness.
#include "search/band_contractor.h"
#include "search/interval.h"
#include "search/search_side.h"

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

// Reweightings per consistency check of the receiver rows (rows_are_empty): how often the
// weights are tried as a certificate, how many rounds it takes in any case, and after those it
// goes on only while each check brings the two sides nearer to apart by this factor (their
// separation's shortfall below 1 shrinks), up to a cap. Just below the best fit's eps the
// separation creeps up to 1 over a hundred rounds or more; elsewhere it stalls well below.
constexpr int kLawsonCheckEvery = 8;
constexpr int kLawsonBaseRounds = 16;
constexpr double kLawsonProgress = 0.8;
constexpr int kLawsonMaxRounds = 400;

double middle(const Interval& a) { return std::clamp(0.5 * a.inf() + 0.5 * a.sup(), a.inf(), a.sup()); }


// Small dense linear algebra for the preconditioners and weights, on row-major arrays in
// scratch space that stops allocating once it has grown. Any doubles are sound there, so normal
// equations with a tiny ridge stand in for orthogonal decompositions (the dynamic Eigen ones took
// most of the narrowing's time in allocations).

// Cholesky factor L (lower triangle, in place) of the symmetric d x d matrix a, with a ridge of
// 1e-12 of its largest diagonal entry so that a singular matrix still factors (a pseudo-inverse
// then leaves the null directions alone); false if not finite.
bool cholesky(double* a, std::size_t d) {
  double largest = 0;
  for (std::size_t k = 0; k < d; ++k) largest = std::max(largest, a[k * d + k]);
  if (!(largest > 0) || !std::isfinite(largest)) return false;
  const double ridge = 1e-12 * largest;
  for (std::size_t j = 0; j < d; ++j) {
    double diagonal = a[j * d + j] + ridge;
    for (std::size_t k = 0; k < j; ++k) diagonal -= a[j * d + k] * a[j * d + k];
    if (!(diagonal > 0)) return false;
    const double root = std::sqrt(diagonal);
    a[j * d + j] = root;
    for (std::size_t i = j + 1; i < d; ++i) {
      double sum = a[i * d + j];
      for (std::size_t k = 0; k < j; ++k) sum -= a[i * d + k] * a[j * d + k];
      a[i * d + j] = sum / root;
    }
  }
  return true;
}

// Solves L L^T x = b in place for the factor of cholesky().
void cholesky_solve(const double* l, std::size_t d, double* b) {
  for (std::size_t i = 0; i < d; ++i) {
    double sum = b[i];
    for (std::size_t k = 0; k < i; ++k) sum -= l[i * d + k] * b[k];
    b[i] = sum / l[i * d + i];
  }
  for (std::size_t i = d; i-- > 0;) {
    double sum = b[i];
    for (std::size_t k = i + 1; k < d; ++k) sum -= l[k * d + i] * b[k];
    b[i] = sum / l[i * d + i];
  }
}

// The pseudo-inverse p (cols x rows, row-major) of the rows x cols matrix a (row-major), from the
// normal equations; `normal` is cols x cols scratch. False if it is not finite.
bool pseudo_inverse(const double* a, std::size_t rows, std::size_t cols, double* p, double* normal) {
  std::fill(normal, normal + cols * cols, 0.0);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < cols; ++i) {
      for (std::size_t k = 0; k <= i; ++k) normal[i * cols + k] += a[r * cols + i] * a[r * cols + k];
    }
  }
  if (!cholesky(normal, cols)) return false;
  double column[16];  // cols <= 2n - 3; larger systems go through the heap
  std::vector<double> wide(cols > 16 ? cols : 0);
  double* x = cols > 16 ? wide.data() : column;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t i = 0; i < cols; ++i) x[i] = a[r * cols + i];
    cholesky_solve(normal, cols, x);
    for (std::size_t i = 0; i < cols; ++i) {
      if (!std::isfinite(x[i])) return false;
      p[i * rows + r] = x[i];
    }
  }
  return true;
}

// An orthonormal basis of the left null space of the k x 3 matrix j (row-major, k > 3; destroyed):
// the last k - 3 columns of Q of its Householder QR, written as k - 3 rows of k to `null`.
// `reflectors` is 3k scratch.
void left_null_vectors(double* j, std::size_t k, double* null, double* reflectors) {
  double beta[3];
  for (std::size_t c = 0; c < 3; ++c) {
    double* v = reflectors + c * k;
    double norm2 = 0;
    for (std::size_t r = c; r < k; ++r) norm2 += j[r * 3 + c] * j[r * 3 + c];
    const double alpha = -std::copysign(std::sqrt(norm2), j[c * 3 + c]);
    double length2 = 0;
    for (std::size_t r = 0; r < k; ++r) {
      v[r] = r < c ? 0 : (r == c ? j[c * 3 + c] - alpha : j[r * 3 + c]);
      length2 += v[r] * v[r];
    }
    beta[c] = length2 > 0 ? 2 / length2 : 0;
    for (std::size_t col = c; col < 3; ++col) {
      double dot = 0;
      for (std::size_t r = c; r < k; ++r) dot += v[r] * j[r * 3 + col];
      dot *= beta[c];
      for (std::size_t r = c; r < k; ++r) j[r * 3 + col] -= dot * v[r];
    }
  }
  for (std::size_t q = 3; q < k; ++q) {
    double* x = null + (q - 3) * k;
    std::fill(x, x + k, 0.0);
    x[q] = 1;
    for (std::size_t c = 3; c-- > 0;) {  // Q e_q = H0 H1 H2 e_q
      const double* v = reflectors + c * k;
      double dot = 0;
      for (std::size_t r = c; r < k; ++r) dot += v[r] * x[r];
      dot *= beta[c];
      for (std::size_t r = c; r < k; ++r) x[r] -= dot * v[r];
    }
  }
}

// One signal linearized over the cell: e_i = |M_i - S| + w - d_i for its heard receivers, entries
// [first, first + count) of the scratch arrays. The source in its region's frame (band_test.h):
// S = (alpha t + beta n) / |t|^2.
struct Linearized {
  std::size_t signal = 0, first = 0, count = 0;
  Interval dalpha, dbeta, dw;  // the source's coordinates and emission less their centres
  double alpha0 = 0, beta0 = 0, w0 = 0;
  bool inverted = false;  // the pseudo-inverse of the centre matrix exists
};

// The narrowing's working arrays, per thread.
struct Scratch {
  std::vector<Interval> mx, my;
  std::vector<double> m0x, m0y, centre;
  std::vector<Linearized> terms;
  // Per entry of every term (its signal's heard receivers in order): u = (M_i - S) / |M_i - S|
  // over the boxes (d e_i / d M_i), d e_i / d alpha and d e_i / d beta (-u . t / |t|^2 and
  // -u . n / |t|^2), e_i at the centre; per term, 3 rows per entry of the centre's
  // d e / d (alpha, beta, w) (row-major, count x 3), its pseudo-inverse (3 x count) and left null
  // vectors ((count - 3) x count).
  std::vector<Interval> ux, uy, ualpha, ubeta, e0;
  std::vector<double> jc, pinv, null;
  std::vector<double> work, normal;
  std::vector<Interval> a, b, dm, g, beta, jacobian, rhs, offsets, row, coefficient;
  std::vector<double> weighted, p;
  std::vector<double> lg, target, half, weight, residual, x;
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

// G = P [A] and beta = P [b] for a double P (d x K, row-major), intervals A (K x d, row-major)
// and b (K).
void precondition(const double* p, const std::vector<Interval>& a, const std::vector<Interval>& b, std::size_t d,
                  std::vector<Interval>* g, std::vector<Interval>* beta) {
  const std::size_t rows = b.size();
  g->assign(d * d, Interval(0));
  beta->assign(d, Interval(0));
  for (std::size_t l = 0; l < d; ++l) {
    for (std::size_t r = 0; r < rows; ++r) {
      const double weight = p[l * rows + r];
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
// every midpoint row and the box (no y exists for the midpoints then), and once the checks stop
// approaching a separation (kLawsonProgress).
bool rows_are_empty(const std::vector<Interval>& a, const std::vector<Interval>& b, const std::vector<Interval>& dm,
                    Scratch& s) {
  const std::size_t rows = b.size(), d = dm.size();
  if (rows <= 1) return false;
  const std::size_t total = rows + d;
  std::vector<double>& g = s.lg;  // total x d, row-major
  g.assign(total * d, 0.0);
  s.target.assign(total, 0.0);
  s.half.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    s.half[r] = 0.5 * (b[r].sup() - b[r].inf());
    if (!(s.half[r] > 0) || !std::isfinite(s.half[r])) return false;
    double moved = 0;  // the rows over x = dm - its middle
    for (std::size_t k = 0; k < d; ++k) {
      const double coefficient = middle(a[r * d + k]);
      g[r * d + k] = coefficient / s.half[r];
      moved += coefficient * middle(dm[k]);
    }
    s.target[r] = (middle(b[r]) - moved) / s.half[r];
  }
  for (std::size_t k = 0; k < d; ++k) {
    const double box = 0.5 * (dm[k].sup() - dm[k].inf());
    if (!(box > 0)) return false;
    g[(rows + k) * d + k] = 1 / box;
  }
  // The check, and how close it came: the distance between the two sides' middles over the sum
  // of their half-widths (above 1: they are apart).
  auto certified_empty = [&](double* separation) {
    s.coefficient.assign(d, Interval(0));
    Interval rhs(0);
    for (std::size_t r = 0; r < rows; ++r) {
      const double y = s.weight[r] * (s.residual[r] > 0 ? 1 : -1) / s.half[r];
      for (std::size_t k = 0; k < d; ++k) s.coefficient[k] += y * a[r * d + k];
      rhs += y * b[r];
    }
    Interval lhs(0);
    for (std::size_t k = 0; k < d; ++k) lhs += s.coefficient[k] * dm[k];
    const double widths = 0.5 * (lhs.sup() - lhs.inf() + rhs.sup() - rhs.inf());
    *separation = widths > 0 ? std::abs(middle(lhs) - middle(rhs)) / widths : 0;
    return lhs.sup() < rhs.inf() || rhs.sup() < lhs.inf();
  };
  s.weight.assign(total, 1.0 / static_cast<double>(total));
  s.residual.resize(total);
  s.x.resize(d);
  s.normal.resize(d * d);
  double last_separation = 0;
  for (int round = 1; round <= kLawsonMaxRounds; ++round) {
    // The weighted normal equations (g^T W g) x = g^T W target.
    std::fill(s.normal.begin(), s.normal.end(), 0.0);
    std::fill(s.x.begin(), s.x.end(), 0.0);
    for (std::size_t r = 0; r < total; ++r) {
      const double w = s.weight[r];
      const double* row = g.data() + r * d;
      for (std::size_t i = 0; i < d; ++i) {
        if (row[i] == 0) continue;
        const double wi = w * row[i];
        for (std::size_t k = 0; k <= i; ++k) s.normal[i * d + k] += wi * row[k];
        s.x[i] += wi * s.target[r];
      }
    }
    if (!cholesky(s.normal.data(), d)) return false;
    cholesky_solve(s.normal.data(), d, s.x.data());
    double worst = 0, sum = 0;
    for (std::size_t r = 0; r < total; ++r) {
      double value = -s.target[r];
      for (std::size_t k = 0; k < d; ++k) value += g[r * d + k] * s.x[k];
      if (!std::isfinite(value)) return false;
      s.residual[r] = value;
      worst = std::max(worst, std::abs(value));
    }
    if (worst <= 1) return false;
    for (std::size_t r = 0; r < total; ++r) {
      s.weight[r] *= std::abs(s.residual[r]);
      sum += s.weight[r];
    }
    if (!(sum > 0)) return false;
    for (double& w : s.weight) w /= sum;
    if (round % kLawsonCheckEvery == 0) {
      double separation;
      if (certified_empty(&separation)) return true;
      if (round >= kLawsonBaseRounds && !(1 - separation < kLawsonProgress * (1 - last_separation))) return false;
      last_separation = separation;
    }
  }
  return false;
}

// Gauss-Seidel rows for a system of 4 rows in 3 unknowns, [J] x in [rhs], preconditioned not by
// the pseudo-inverse p (3 x 4, row-major) but, per unknown and end, by the row y = p_l + alpha v
// (v the left null vector of the centre matrix) whose bound on that end is least: the
// pseudo-inverse bounds the parallelepiped of all four slabs, while near a signal's best fit the
// slabs cut each other down to a sliver that only such a row sees (the dual of the linear program
// for that bound). Any y gives a valid row, so only the double choice of alpha is heuristic.
// False: empty.
bool dual_rows(const double* p, const double* v, const std::vector<Interval>& jacobian,
               const std::vector<Interval>& rhs, std::vector<Interval>* x) {
  constexpr int k = 4, d = 3;
  double c[k], h[k];
  for (int q = 0; q < k; ++q) {
    const Interval& r = rhs[static_cast<std::size_t>(q)];
    c[q] = middle(r), h[q] = 0.5 * (r.sup() - r.inf());
  }
  for (int l = 0; l < d; ++l) {
    for (const double side : {1.0, -1.0}) {
      // The bound side * sum_q y_q c_q + sum_q |y_q| h_q is convex and piecewise linear in alpha:
      // least at a breakpoint.
      auto bound = [&](double alpha) {
        double sum = 0;
        for (int q = 0; q < k; ++q) {
          const double y = p[l * k + q] + alpha * v[q];
          sum += side * y * c[q] + std::abs(y) * h[q];
        }
        return sum;
      };
      double best_alpha = 0, best = bound(0);
      for (int q = 0; q < k; ++q) {
        if (v[q] == 0) continue;
        const double alpha = -p[l * k + q] / v[q];
        if (const double value = bound(alpha); value < best) best = value, best_alpha = alpha;
      }
      if (best_alpha == 0) continue;  // the pseudo-inverse row, already applied
      Interval g[d] = {Interval(0), Interval(0), Interval(0)};
      Interval t(0);
      for (int q = 0; q < k; ++q) {
        const double y = p[l * k + q] + best_alpha * v[q];
        for (int col = 0; col < d; ++col) g[col] += y * jacobian[static_cast<std::size_t>(q * d + col)];
        t += y * rhs[static_cast<std::size_t>(q)];
      }
      const Interval& diagonal = g[l];
      if (!(diagonal.inf() > 0 || diagonal.sup() < 0)) continue;
      for (int col = 0; col < d; ++col) {
        if (col != l) t -= g[col] * (*x)[static_cast<std::size_t>(col)];
      }
      if (!intersect(&(*x)[static_cast<std::size_t>(l)], t / diagonal)) return false;
    }
  }
  return true;
}

}  // namespace

Narrowing narrow_cell(const BandProblem& problem, const std::vector<SignalData>& signals, int n,
                      std::vector<double>* lo, std::vector<double>* hi, std::vector<SourceRegion>* regions) {
  thread_local Scratch s;
  CGAL::Protect_FPU_rounding<true> protect;
  const Interval c = speed_per_unit(problem);
  const double tolerance = (c * Interval(problem.eps)).sup();
  const Interval allowed(-tolerance, tolerance);  // e_i must lie here
  const std::size_t d = lo->size();

  // The receivers' boxes and centres.
  s.mx.assign(static_cast<std::size_t>(n), Interval(0)), s.my.assign(static_cast<std::size_t>(n), Interval(0));
  s.m0x.assign(static_cast<std::size_t>(n), 0.0), s.m0y.assign(static_cast<std::size_t>(n), 0.0);
  s.centre.resize(d);
  for (std::size_t k = 0; k < d; ++k) s.centre[k] = middle(Interval((*lo)[k], (*hi)[k]));
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (gauge_x_index(i) >= 0) {
      const auto k = static_cast<std::size_t>(gauge_x_index(i));
      s.mx[ui] = Interval((*lo)[k], (*hi)[k]), s.m0x[ui] = s.centre[k];
    }
    if (gauge_y_index(i) >= 0) {
      const auto k = static_cast<std::size_t>(gauge_y_index(i));
      s.my[ui] = Interval((*lo)[k], (*hi)[k]), s.m0y[ui] = s.centre[k];
    }
  }

  // Linearize every signal that has a source region.
  s.terms.clear();
  s.ux.clear(), s.uy.clear(), s.ualpha.clear(), s.ubeta.clear(), s.e0.clear();
  s.jc.clear(), s.pinv.clear(), s.null.clear();
  for (std::size_t j = 0; j < signals.size(); ++j) {
    SourceRegion& region = (*regions)[j];
    if (std::isnan(region.box.x_lo)) continue;
    const SignalData& signal = signals[j];
    const double a = region.a, b = region.b;
    const Interval length2 = Interval(a) * a + Interval(b) * b, length = upward_sqrt(length2);
    const Interval alpha(region.box.x_lo, region.box.x_hi), beta(region.box.y_lo, region.box.y_hi);
    Linearized t;
    t.signal = j;
    t.first = s.ux.size();
    t.count = signal.heard.size();
    const std::size_t k = t.count;
    // The emissions that fit every receiver for some source in the region.
    Interval w(-kernel::kInfinity, kernel::kInfinity);
    bool usable = true;
    for (std::size_t q = 0; q < k; ++q) {
      const auto i = static_cast<std::size_t>(signal.heard[q]);
      const Interval range = c * Interval(signal.time[q]);
      // M_i - S along t and n, and its length.
      const Interval along = s.mx[i] * a + s.my[i] * b - alpha, across = s.my[i] * a - s.mx[i] * b - beta;
      const Interval distance = upward_sqrt((CGAL::square(along) + CGAL::square(across)) / length2);
      if (!intersect(&w, range + allowed - distance)) return Narrowing::kEmpty;
      if (distance.inf() <= 0) usable = false;
      if (!usable) continue;
      // u . n and u . t, the latter from (u . t)^2 + (u . n)^2 = |t|^2 where its sign is known:
      // along a sliver the distance and `along` change together, and their quotient would lose that.
      Interval un = across / distance, ut = along / distance;
      intersect(&un, Interval(-length.sup(), length.sup()));
      if (along.inf() > 0 || along.sup() < 0) {
        const Interval rest = length2 - CGAL::square(un);
        const Interval root = upward_sqrt(Interval(std::max(rest.inf(), 0.0), std::max(rest.sup(), 0.0)));
        intersect(&ut, along.inf() > 0 ? root : -root);
      }
      intersect(&ut, Interval(-length.sup(), length.sup()));
      Interval ux = (ut * a - un * b) / length2, uy = (ut * b + un * a) / length2;
      intersect(&ux, Interval(-1, 1)), intersect(&uy, Interval(-1, 1));
      s.ux.push_back(ux), s.uy.push_back(uy);
      s.ualpha.push_back(-ut / length2), s.ubeta.push_back(-un / length2);
    }
    if (!usable) {
      region.box.x_lo = std::nan("");  // a receiver box may touch the source: let the cones retry later
      s.ux.resize(t.first), s.uy.resize(t.first), s.ualpha.resize(t.first), s.ubeta.resize(t.first);
      continue;
    }
    t.alpha0 = middle(alpha), t.beta0 = middle(beta), t.w0 = middle(w);
    t.dalpha = alpha - t.alpha0, t.dbeta = beta - t.beta0, t.dw = w - t.w0;
    const Interval sx0 = (Interval(t.alpha0) * a - Interval(t.beta0) * b) / length2;
    const Interval sy0 = (Interval(t.alpha0) * b + Interval(t.beta0) * a) / length2;
    const std::size_t jc_first = s.jc.size();
    for (std::size_t q = 0; q < k; ++q) {
      const auto i = static_cast<std::size_t>(signal.heard[q]);
      s.e0.push_back(upward_sqrt(CGAL::square(s.m0x[i] - sx0) + CGAL::square(s.m0y[i] - sy0)) + t.w0 -
                     c * Interval(signal.time[q]));
      s.jc.insert(s.jc.end(), {middle(s.ualpha[t.first + q]), middle(s.ubeta[t.first + q]), 1.0});
    }
    // Its pseudo-inverse (the sources' preconditioner) and left null vectors (the receiver rows).
    s.pinv.resize(s.pinv.size() + 3 * k);
    s.normal.resize(9);
    t.inverted = pseudo_inverse(s.jc.data() + jc_first, k, 3, s.pinv.data() + s.pinv.size() - 3 * k, s.normal.data());
    if (k > 3) {
      s.work.assign(s.jc.begin() + static_cast<std::ptrdiff_t>(jc_first), s.jc.end());
      s.work.resize(3 * k + 3 * k);
      s.null.resize(s.null.size() + (k - 3) * k);
      left_null_vectors(s.work.data(), k, s.null.data() + s.null.size() - (k - 3) * k, s.work.data() + 3 * k);
    }
    s.terms.push_back(t);
  }
  if (s.terms.empty()) return Narrowing::kSame;

  // The receivers: one condition per left null vector of each signal's source Jacobian.
  s.a.clear(), s.b.clear();  // K x d (row-major) and K
  std::size_t null_at = 0;
  for (const Linearized& t : s.terms) {
    const std::size_t k = t.count;
    if (k <= 3) continue;
    for (std::size_t v = 0; v + 3 < k; ++v, null_at += k) {
      const double* q = s.null.data() + null_at;
      s.row.assign(d, Interval(0));
      Interval rhs(0), source_alpha(0), source_beta(0), emission(0);
      for (std::size_t r = 0; r < k; ++r) {
        const double weight = q[r];
        const std::size_t e = t.first + r;
        const int i = signals[t.signal].heard[r];
        if (gauge_x_index(i) >= 0) s.row[static_cast<std::size_t>(gauge_x_index(i))] += weight * s.ux[e];
        if (gauge_y_index(i) >= 0) s.row[static_cast<std::size_t>(gauge_y_index(i))] += weight * s.uy[e];
        rhs += weight * (allowed - s.e0[e]);
        source_alpha += weight * s.ualpha[e];
        source_beta += weight * s.ubeta[e];
        emission += Interval(weight);
      }
      rhs -= source_alpha * t.dalpha + source_beta * t.dbeta + emission * t.dw;
      s.a.insert(s.a.end(), s.row.begin(), s.row.end());
      s.b.push_back(rhs);
    }
  }
  s.dm.resize(d);
  for (std::size_t k = 0; k < d; ++k) s.dm[k] = Interval((*lo)[k], (*hi)[k]) - s.centre[k];
  const std::size_t rows = s.b.size();
  if (rows >= d) {
    // Weighted least squares: rows with wide right-hand sides (poorly localized sources) count
    // less in the preconditioner, so that the sharp ones set the narrowing.
    s.weighted.resize(rows * d);
    for (std::size_t r = 0; r < rows; ++r) {
      const double spread = std::max(s.b[r].sup() - s.b[r].inf(), 1e-300);
      for (std::size_t k = 0; k < d; ++k) s.weighted[r * d + k] = middle(s.a[r * d + k]) / spread;
    }
    s.p.resize(d * rows);
    s.normal.resize(d * d);
    bool finite = pseudo_inverse(s.weighted.data(), rows, d, s.p.data(), s.normal.data());
    for (std::size_t r = 0; finite && r < rows; ++r) {
      const double spread = std::max(s.b[r].sup() - s.b[r].inf(), 1e-300);
      for (std::size_t l = 0; l < d; ++l) {
        s.p[l * rows + r] /= spread;
        finite = finite && std::isfinite(s.p[l * rows + r]);
      }
    }
    if (finite) {
      precondition(s.p.data(), s.a, s.b, d, &s.g, &s.beta);
      if (!gauss_seidel(s.g, s.beta, &s.dm)) return Narrowing::kEmpty;
    }
  }
  if (rows_are_empty(s.a, s.b, s.dm, s)) return Narrowing::kEmpty;
  Narrowing outcome = Narrowing::kSame;
  for (std::size_t k = 0; k < d; ++k) {
    const Interval now = s.dm[k] + s.centre[k];
    const double new_lo = std::max((*lo)[k], now.inf()), new_hi = std::min((*hi)[k], now.sup());
    if (!(new_lo <= new_hi)) return Narrowing::kEmpty;
    if (new_lo > (*lo)[k] || new_hi < (*hi)[k]) outcome = Narrowing::kNarrowed;
    (*lo)[k] = new_lo, (*hi)[k] = new_hi;
  }

  // Each source and emission, with the receivers narrowed.
  std::size_t pinv_at = 0;
  null_at = 0;
  for (const Linearized& t : s.terms) {
    const std::size_t k = t.count;
    const double* p = s.pinv.data() + pinv_at;
    const double* v = k > 3 ? s.null.data() + null_at : nullptr;
    pinv_at += 3 * k;
    if (k > 3) null_at += (k - 3) * k;
    if (!t.inverted) continue;
    s.jacobian.resize(k * 3), s.rhs.resize(k);
    for (std::size_t q = 0; q < k; ++q) {
      const std::size_t e = t.first + q;
      const int i = signals[t.signal].heard[q];
      s.jacobian[q * 3] = s.ualpha[e], s.jacobian[q * 3 + 1] = s.ubeta[e], s.jacobian[q * 3 + 2] = Interval(1);
      Interval moved(0);
      if (gauge_x_index(i) >= 0) moved += s.ux[e] * s.dm[static_cast<std::size_t>(gauge_x_index(i))];
      if (gauge_y_index(i) >= 0) moved += s.uy[e] * s.dm[static_cast<std::size_t>(gauge_y_index(i))];
      s.rhs[q] = allowed - s.e0[e] - moved;
    }
    s.offsets.assign({t.dalpha, t.dbeta, t.dw});
    precondition(p, s.jacobian, s.rhs, 3, &s.g, &s.beta);
    if (!gauss_seidel(s.g, s.beta, &s.offsets)) return Narrowing::kEmpty;
    if (k == 4 && !dual_rows(p, v, s.jacobian, s.rhs, &s.offsets)) return Narrowing::kEmpty;
    PlaneBox& region = (*regions)[t.signal].box;
    const Interval alpha = s.offsets[0] + t.alpha0, beta = s.offsets[1] + t.beta0;
    const PlaneBox narrowed{std::max(region.x_lo, alpha.inf()), std::min(region.x_hi, alpha.sup()),
                            std::max(region.y_lo, beta.inf()), std::min(region.y_hi, beta.sup())};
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
