// The ring sides: the coordinates of one set of points (senders, or receivers for TOA data) are
// searched in their own gauge, with the emission times for TDOA senders; every point of the
// other set is tested on its own against its annuli (ring_test.h).
#include "search/ring_test.h"
#include "search/search_side.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace tdoa::search {
namespace {

class RingSide;

class RingCellTest : public CellTest {
 public:
  explicit RingCellTest(const RingSide& side);
  bool may_hold_solution(Cell& cell, std::int64_t* uncertified) override;

 private:
  const RingSide& side_;
  RingTester tester_;
  std::vector<PointBox> boxes_;
};

// Searched points are "centres", the others "free points". For the senders side the centres are
// the senders and the free points the receivers; for the receivers side (TOA) the reverse.
class RingSide : public Side {
 public:
  RingSide(const Instance& instance, double eps, double extent, bool senders)
      : senders_(senders), offsets_(senders && instance.mode == Mode::kTdoa) {
    const int n = instance.num_receivers(), m = instance.num_signals();
    centres_ = senders ? m : n;
    frees_ = senders ? n : m;
    const double c = instance.speed_per_time_unit();
    problem_.speed = instance.speed;
    problem_.time_unit = instance.time_unit;
    problem_.sample_rate = instance.sample_rate;
    problem_.eps = eps;
    problem_.extent = extent;
    problem_.speed_per_unit = c;
    // Everything lies within R of receiver 1. Senders side: receiver 1 is within R of sender 1
    // (the origin), so every point within 2R of it; receivers side: receiver 1 is the origin.
    problem_.bound = senders ? 2 * extent : extent;
    rings_.resize(static_cast<std::size_t>(frees_));
    for (int f = 0; f < frees_; ++f) {
      for (int p = 0; p < centres_; ++p) {
        const int i = senders ? f : p, j = senders ? p : f;
        if (instance.heard(i, j)) rings_[static_cast<std::size_t>(f)].push_back({p, instance.times(i, j), false});
      }
      // The extent, where it binds a free point: receiver 1 to every sender, every source to
      // receiver 1.
      if (senders && f == 0) {
        for (int p = 0; p < centres_; ++p) rings_[0].push_back({p, 0.0, true});
      } else if (!senders) {
        rings_[static_cast<std::size_t>(f)].push_back({0, 0.0, true});
      }
    }
    // Emission times (range units, w = c u): d_ij - w_j = |M_i - S_j| within tau, and distances
    // are at most 2R (R from receiver 1), so w_j lies in [max_i d_ij - 2R - tau, min_i d_ij + tau],
    // and within R of d_1j when receiver 1 heard j. Widened far beyond the rounding of d_ij.
    if (offsets_) {
      const double tau = c * eps;
      for (int j = 0; j < m; ++j) {
        double lo = -std::numeric_limits<double>::infinity(), hi = -lo, scale = extent;
        for (int i = 0; i < n; ++i) {
          if (!instance.heard(i, j)) continue;
          const double d = c * instance.times(i, j);
          lo = std::max(lo, d - 2 * extent - tau);
          hi = std::min(hi, d + tau);
          if (i == 0) lo = std::max(lo, d - extent - tau);
          scale = std::max(scale, std::abs(d) + extent);
        }
        if (!std::isfinite(lo)) lo = hi = 0;  // not heard: the emission time is free and irrelevant
        lo -= 1e-9 * scale, hi += 1e-9 * scale;
        if (hi < lo) hi = lo;  // inconsistent with the extent: the rings will prove it
        w_lo_.push_back(lo), w_hi_.push_back(hi);
      }
    }
  }

  int gauge_dims() const { return 2 * centres_ - 3; }

  Cell root() const override {
    const double b = problem_.bound;
    Cell cell;
    cell.lo.assign(static_cast<std::size_t>(gauge_dims()), -b);
    cell.hi.assign(static_cast<std::size_t>(gauge_dims()), b);
    cell.lo[0] = 0;                   // centre 2 on the positive x-axis
    if (centres_ >= 3) cell.lo[2] = 0;  // centre 3 in the upper half plane
    for (std::size_t j = 0; j < w_lo_.size(); ++j) cell.lo.push_back(w_lo_[j]), cell.hi.push_back(w_hi_[j]);
    cell.witness.assign(static_cast<std::size_t>(2 * frees_), std::numeric_limits<double>::quiet_NaN());
    return cell;
  }

  std::unique_ptr<CellTest> make_test() const override { return std::make_unique<RingCellTest>(*this); }

  void centre_boxes(const std::vector<double>& lo, const std::vector<double>& hi, std::vector<PointBox>* boxes) const {
    boxes->assign(static_cast<std::size_t>(centres_), PointBox{});
    for (int p = 1; p < centres_; ++p) {
      PointBox& b = (*boxes)[static_cast<std::size_t>(p)];
      const std::size_t x = p == 1 ? 0 : static_cast<std::size_t>(2 * p - 3);
      b.x_lo = lo[x], b.x_hi = hi[x];
      if (p >= 2) b.y_lo = lo[x + 1], b.y_hi = hi[x + 1];
    }
    if (offsets_) {
      const std::size_t base = static_cast<std::size_t>(gauge_dims());
      for (int p = 0; p < centres_; ++p) {
        (*boxes)[static_cast<std::size_t>(p)].w_lo = lo[base + static_cast<std::size_t>(p)];
        (*boxes)[static_cast<std::size_t>(p)].w_hi = hi[base + static_cast<std::size_t>(p)];
      }
    }
  }

  Configuration start(const Box& box) const override;

  Eigen::VectorXd coordinates(const Configuration& configuration) const override {
    const Eigen::VectorXd x = gauge_coordinates(senders_ ? configuration.sources : configuration.receivers);
    if (!offsets_) return x;
    Eigen::VectorXd all(x.size() + centres_);
    all << x, problem_.speed_per_unit * configuration.emission_times;
    return all;
  }

  std::vector<std::string> variables() const override {
    std::vector<std::string> names = gauge_variable_names(centres_, senders_ ? "s" : "");
    if (offsets_) {
      for (int j = 1; j <= centres_; ++j) names.push_back("w" + std::to_string(j));
    }
    return names;
  }

  const RingProblem& problem() const { return problem_; }
  const std::vector<std::vector<Ring>>& rings() const { return rings_; }
  int frees() const { return frees_; }

 private:
  bool senders_, offsets_;
  int centres_ = 0, frees_ = 0;
  RingProblem problem_;
  std::vector<std::vector<Ring>> rings_;  // per free point
  std::vector<double> w_lo_, w_hi_;       // root intervals of the emission times (range units)
};

RingCellTest::RingCellTest(const RingSide& side) : side_(side), tester_(side.problem()) {}

bool RingCellTest::may_hold_solution(Cell& cell, std::int64_t* uncertified) {
  side_.centre_boxes(cell.lo, cell.hi, &boxes_);
  for (int f = 0; f < side_.frees(); ++f) {
    const std::vector<Ring>& rings = side_.rings()[static_cast<std::size_t>(f)];
    double* witness = &cell.witness[2 * static_cast<std::size_t>(f)];
    if (tester_.test(rings, boxes_, witness, witness + 1) != Verdict::kEmpty) continue;
    if (tester_.certify_last_empty(rings, boxes_)) return false;
    ++*uncertified;
  }
  return true;
}

// Least squares for one free point with the centres fixed: Gauss-Newton on
// sum (|Q - P_k| - r_k)^2 from `point`; returns the final cost.
double fit_point(const std::vector<Eigen::Vector2d>& centres, const std::vector<double>& ranges, Eigen::Vector2d* point) {
  auto cost_at = [&](const Eigen::Vector2d& q) {
    double cost = 0;
    for (std::size_t k = 0; k < centres.size(); ++k) cost += std::pow((q - centres[k]).norm() - ranges[k], 2);
    return cost;
  };
  double cost = cost_at(*point);
  for (int iteration = 0; iteration < 30 && centres.size() >= 2; ++iteration) {
    Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(centres.size()), 2);
    Eigen::VectorXd residual(static_cast<Eigen::Index>(centres.size()));
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const Eigen::Vector2d diff = *point - centres[k];
      const double distance = std::max(diff.norm(), 1e-300);
      residual(static_cast<Eigen::Index>(k)) = distance - ranges[k];
      jacobian.row(static_cast<Eigen::Index>(k)) = diff.transpose() / distance;
    }
    const Eigen::Vector2d step = jacobian.colPivHouseholderQr().solve(-residual);
    bool improved = false;
    for (double scale = 1; scale > 1e-4 && !improved; scale /= 4) {
      const Eigen::Vector2d trial = *point + scale * step;
      const double trial_cost = cost_at(trial);
      if (trial_cost < cost) *point = trial, cost = trial_cost, improved = true;
    }
    if (!improved) break;
  }
  return cost;
}

Configuration RingSide::start(const Box& box) const {
  const std::vector<double> lo(box.lower.data(), box.lower.data() + box.lower.size());
  const std::vector<double> hi(box.upper.data(), box.upper.data() + box.upper.size());
  std::vector<PointBox> boxes;
  centre_boxes(lo, hi, &boxes);
  const Eigen::VectorXd mid = 0.5 * (box.lower + box.upper);
  const Eigen::MatrixXd centres = points_at(mid.head(gauge_dims()), centres_);
  const double c = problem_.speed_per_unit;
  RingTester tester(problem_);

  Eigen::MatrixXd frees = Eigen::MatrixXd::Zero(2, frees_);
  for (int f = 0; f < frees_; ++f) {
    std::vector<Eigen::Vector2d> points;
    std::vector<double> ranges;
    for (const Ring& ring : rings_[static_cast<std::size_t>(f)]) {
      if (ring.extent) continue;
      points.push_back(centres.col(ring.point));
      ranges.push_back(c * ring.time - (offsets_ ? mid(gauge_dims() + ring.point) : 0.0));
    }
    // Starts: the ring test's feasible point, and a grid over the free point's square.
    std::vector<Eigen::Vector2d> starts;
    double wx = std::numeric_limits<double>::quiet_NaN(), wy = wx;
    if (tester.test(rings_[static_cast<std::size_t>(f)], boxes, &wx, &wy) == Verdict::kFeasible) starts.emplace_back(wx, wy);
    for (int a = 0; a < 8; ++a) {
      for (int b = 0; b < 8; ++b) {
        starts.emplace_back(problem_.bound * (2 * a - 7) / 8.0, problem_.bound * (2 * b - 7) / 8.0);
      }
    }
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Vector2d q : starts) {
      const double cost = fit_point(points, ranges, &q);
      if (cost < best) best = cost, frees.col(f) = q;
    }
  }
  Configuration start;
  start.receivers = senders_ ? frees : centres;
  start.sources = senders_ ? centres : frees;
  start.emission_times = Eigen::VectorXd::Zero(senders_ ? centres_ : frees_);
  if (offsets_) start.emission_times = mid.tail(centres_) / c;
  return start;
}

}  // namespace

std::unique_ptr<Side> make_ring_sender_side(const Instance& instance, double eps, double extent) {
  return std::make_unique<RingSide>(instance, eps, extent, /*senders=*/true);
}

std::unique_ptr<Side> make_ring_receiver_side(const Instance& instance, double eps, double extent) {
  return std::make_unique<RingSide>(instance, eps, extent, /*senders=*/false);
}

}  // namespace tdoa::search
