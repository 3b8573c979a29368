// The ring sides: the coordinates of one set of points (senders, or receivers for TOA data) are
// searched in their own gauge, with the emission times for TDOA senders; every point of the
// other set is tested on its own against its annuli (ring_test.h).
#include "search/pair_bounds.h"
#include "search/ring_test.h"
#include "search/search_side.h"
#include "search/test_order.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tdoa::search {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();  // no diameter or aperture

class RingSide;

class RingCellTest : public CellTest {
 public:
  explicit RingCellTest(const RingSide& side);
  bool may_hold_solution(Cell& cell, std::int64_t* uncertified) override;

 private:
  const RingSide& side_;
  RingTester tester_;
  std::vector<PointBox> boxes_, rigorous_;
  TestOrder order_;  // of the free points (test_order.h)
};

// Searched points are "centres", the others "free points". For the senders side the centres are
// the senders and the free points the receivers; for the receivers side (TOA) the reverse.
//
// TDOA senders also need their emission times. One receiver, the anchor (the one that heard the
// most signals), is searched with the senders: each emission time it heard is then bounded by
// w_j = c t_aj - |A - S_j| (range units) within the box, for 2 dimensions instead of one per
// signal. Emission times of signals the anchor missed are searched themselves. Cells are
//     (s.x2, s.x3, s.y3, ..., s.xm, s.ym, [a.x, a.y, w_j for each j the anchor missed]).
class RingSide : public Side {
 public:
  RingSide(const Instance& instance, double eps, double extent, double diameter, bool pair_bounds, double aperture,
           bool senders)
      : senders_(senders), tdoa_(senders && instance.mode == Mode::kTdoa), aperture_(senders ? kNone : aperture) {
    const int n = instance.num_receivers(), m = instance.num_signals();
    centres_ = senders ? m : n;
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
    // With a diameter D every point is within D of every other: of centre 1 (the origin), of the
    // anchor, and every free point of every centre.
    problem_.diameter = diameter;
    problem_.bound = std::min(problem_.bound, diameter);
    const double reach = std::min(2 * extent, diameter);  // between any two points
    if (tdoa_) {
      int most = -1;
      for (int i = 0; i < n; ++i) {
        int heard = 0;
        for (int j = 0; j < m; ++j) heard += instance.heard(i, j) ? 1 : 0;
        if (heard > most) most = heard, anchor_ = i;
      }
      for (int j = 0; j < m; ++j) {
        anchor_times_.push_back(instance.heard(anchor_, j) ? instance.times(anchor_, j)
                                                           : std::numeric_limits<double>::quiet_NaN());
        if (!instance.heard(anchor_, j)) searched_offsets_.push_back(j);
      }
    }
    for (int f = 0; f < (senders ? n : m); ++f) {
      if (f == anchor_) continue;
      std::vector<Ring> rings;
      for (int p = 0; p < centres_; ++p) {
        const int i = senders ? f : p, j = senders ? p : f;
        if (instance.heard(i, j)) rings.push_back({p, instance.times(i, j), false});
      }
      // The extent, where it binds a free point: receiver 1 to every sender, every source to
      // receiver 1, every receiver to an anchor that is receiver 1 (centre index m).
      if (senders && f == 0) {
        for (int p = 0; p < centres_; ++p) rings.push_back({p, 0.0, true, std::min(extent, diameter)});
      } else if (!senders) {
        rings.push_back({0, 0.0, true, std::min(extent, diameter)});
      } else if (anchor_ == 0) {
        rings.push_back({centres_, 0.0, true, std::min(extent, diameter)});
      }
      if (diameter < std::numeric_limits<double>::infinity()) {
        // A TOA time of flight already bounds the distance to its centre by about D (the instance
        // checks allow 2 eps more): rings [0, D] only where no time was heard, or the emission
        // times are unknown. Each ring costs every test of the free point.
        for (int p = 0; p < centres_ + (tdoa_ ? 1 : 0); ++p) {
          const int i = senders ? f : p, j = senders ? p : f;
          if (!tdoa_ && p < centres_ && instance.heard(i, j)) continue;
          rings.push_back({p, 0.0, true, diameter});
        }
      }
      // An aperture A puts every receiver within A of the anchor, itself a receiver.
      if (tdoa_ && aperture < kNone) rings.push_back({centres_, 0.0, true, aperture});
      frees_.push_back(f);
      rings_.push_back(std::move(rings));
    }
    // Searched emission times: d_ij - w_j = |M_i - S_j| within tau, and distances are at most
    // 2R (R from receiver 1), so w_j lies in [max_i d_ij - 2R - tau, min_i d_ij + tau], and within
    // R of d_1j when receiver 1 heard j. Widened far beyond the rounding of d_ij.
    const double tau = c * eps;
    for (const int j : searched_offsets_) {
      double lo = -std::numeric_limits<double>::infinity(), hi = -lo, scale = extent;
      for (int i = 0; i < n; ++i) {
        if (!instance.heard(i, j)) continue;
        const double d = c * instance.times(i, j);
        lo = std::max(lo, d - reach - tau);
        hi = std::min(hi, d + tau);
        if (i == 0) lo = std::max(lo, d - extent - tau);
        scale = std::max(scale, std::abs(d) + extent);
      }
      if (!std::isfinite(lo)) lo = hi = 0;  // not heard: the emission time is free and irrelevant
      lo -= 1e-9 * scale, hi += 1e-9 * scale;
      if (hi < lo) hi = lo;  // inconsistent with the extent: the rings will prove it
      w_lo_.push_back(lo), w_hi_.push_back(hi);
    }
    if (pair_bounds) pair_bounds_ = make_ring_pair_bounds(rings_, centres_);
  }

  int gauge_dims() const { return 2 * centres_ - 3; }

  Cell root() const override {
    const double b = problem_.bound;
    // Receivers side: the centres are receivers, all within the aperture of receiver 1 (the origin).
    const double g = std::min(b, aperture_);
    Cell cell;
    cell.lo.assign(static_cast<std::size_t>(gauge_dims()), -g);
    cell.hi.assign(static_cast<std::size_t>(gauge_dims()), g);
    cell.lo[0] = 0;                     // centre 2 on the positive x-axis
    if (centres_ >= 3) cell.lo[2] = 0;  // centre 3 in the upper half plane
    if (tdoa_) {
      // The anchor: within R of sender 1 if it is receiver 1, else within 2R (and D).
      const double a = anchor_ == 0 ? std::min(problem_.extent, b) : b;
      for (int k = 0; k < 2; ++k) cell.lo.push_back(-a), cell.hi.push_back(a);
    }
    for (std::size_t k = 0; k < w_lo_.size(); ++k) cell.lo.push_back(w_lo_[k]), cell.hi.push_back(w_hi_[k]);
    cell.witness.assign(2 * frees_.size(), std::numeric_limits<double>::quiet_NaN());
    return cell;
  }

  std::unique_ptr<CellTest> make_test() const override { return std::make_unique<RingCellTest>(*this); }


  // The centres' boxes (the anchor last, as centre m) with their offsets, in double precision or
  // enclosed rigorously.
  void centre_boxes(const std::vector<double>& lo, const std::vector<double>& hi, bool rigorous,
                    std::vector<PointBox>* boxes) const {
    boxes->assign(static_cast<std::size_t>(centres_ + (tdoa_ ? 1 : 0)), PointBox{});
    for (int p = 1; p < centres_; ++p) {
      PointBox& b = (*boxes)[static_cast<std::size_t>(p)];
      const std::size_t x = p == 1 ? 0 : static_cast<std::size_t>(2 * p - 3);
      b.x_lo = lo[x], b.x_hi = hi[x];
      if (p >= 2) b.y_lo = lo[x + 1], b.y_hi = hi[x + 1];
    }
    if (!tdoa_) return;
    const std::size_t base = static_cast<std::size_t>(gauge_dims());
    PointBox& anchor = boxes->back();
    anchor.x_lo = lo[base], anchor.x_hi = hi[base], anchor.y_lo = lo[base + 1], anchor.y_hi = hi[base + 1];
    if (rigorous) certified_offsets(problem_, anchor, anchor_times_, boxes);
    else bound_offsets(problem_, anchor, anchor_times_, boxes);
    for (std::size_t k = 0; k < searched_offsets_.size(); ++k) {
      PointBox& b = (*boxes)[static_cast<std::size_t>(searched_offsets_[k])];
      b.w_lo = lo[base + 2 + k], b.w_hi = hi[base + 2 + k];
    }
  }

  // Whether a centre box is certainly farther than R from an anchor that is receiver 1, or two
  // of the centres' boxes (the anchor's among them) farther apart than the diameter, or (centres
  // that are receivers) than the aperture.
  bool centre_outside_extent(const std::vector<PointBox>& boxes) const {
    if (tdoa_ && anchor_ == 0) {
      for (int p = 0; p < centres_; ++p) {
        if (certainly_apart(boxes[static_cast<std::size_t>(p)], boxes.back(), problem_.extent)) return true;
      }
    }
    const double apart = std::min(problem_.diameter, aperture_);  // the aperture: receivers side only
    if (apart < kNone) {
      for (std::size_t p = 0; p < boxes.size(); ++p) {  // centre 1 too: the root is a square
        for (std::size_t q = p + 1; q < boxes.size(); ++q) {
          if (certainly_apart(boxes[p], boxes[q], apart)) return true;
        }
      }
    }
    return false;
  }

  Configuration start(const Box& box) const override;

  // The configuration moved into the centres' gauge: their coordinates, then the anchor's and
  // the searched emission times.
  Eigen::VectorXd coordinates(const Configuration& configuration) const override {
    Configuration swapped;
    swapped.receivers = senders_ ? configuration.sources : configuration.receivers;
    swapped.sources = senders_ ? configuration.receivers : configuration.sources;
    const Configuration gauge = to_gauge_frame(swapped);
    const Eigen::VectorXd x = gauge_coordinates(gauge.receivers);
    if (!tdoa_) return x;
    Eigen::VectorXd all(x.size() + 2 + static_cast<Eigen::Index>(searched_offsets_.size()));
    all.head(x.size()) = x;
    all(x.size()) = gauge.sources(0, anchor_);
    all(x.size() + 1) = gauge.sources(1, anchor_);
    for (std::size_t k = 0; k < searched_offsets_.size(); ++k) {
      all(x.size() + 2 + static_cast<Eigen::Index>(k)) =
          problem_.speed_per_unit * configuration.emission_times(searched_offsets_[k]);
    }
    return all;
  }

  std::vector<std::string> variables() const override {
    std::vector<std::string> names = gauge_variable_names(centres_, senders_ ? "s" : "");
    if (tdoa_) {
      names.push_back("ax" + std::to_string(anchor_ + 1));
      names.push_back("ay" + std::to_string(anchor_ + 1));
      for (const int j : searched_offsets_) names.push_back("w" + std::to_string(j + 1));
    }
    return names;
  }

  std::vector<std::pair<int, int>> emission_coordinates() const override {
    std::vector<std::pair<int, int>> pairs;
    for (std::size_t k = 0; k < searched_offsets_.size(); ++k) {
      pairs.emplace_back(gauge_dims() + 2 + static_cast<int>(k), searched_offsets_[k]);
    }
    return pairs;
  }

  const RingProblem& problem() const { return problem_; }
  const std::vector<std::vector<Ring>>& rings() const { return rings_; }
  const std::vector<PairBound>& pair_bounds() const { return pair_bounds_; }

 private:
  bool senders_, tdoa_;
  double aperture_;  // receivers side: every two centres within it (kNone: no bound)
  int centres_ = 0;
  int anchor_ = -1;                       // TDOA senders: the searched receiver
  std::vector<double> anchor_times_;      // its arrival times (NaN: not heard)
  std::vector<int> searched_offsets_;     // signals whose emission time is a search variable
  RingProblem problem_;
  std::vector<int> frees_;                // the free points (receivers or signals), in order
  std::vector<std::vector<Ring>> rings_;  // per free point
  std::vector<double> w_lo_, w_hi_;       // root intervals of the searched emission times
  std::vector<PairBound> pair_bounds_;    // of the centres
};

RingCellTest::RingCellTest(const RingSide& side) : side_(side), tester_(side.problem()) {}

bool RingCellTest::may_hold_solution(Cell& cell, std::int64_t* uncertified) {
  side_.centre_boxes(cell.lo, cell.hi, /*rigorous=*/false, &boxes_);
  if (side_.centre_outside_extent(boxes_)) return false;
  bool enclosed = false;  // boxes_ recomputed rigorously for certificates
  const auto rigorous = [&]() -> const std::vector<PointBox>& {
    if (!enclosed) side_.centre_boxes(cell.lo, cell.hi, /*rigorous=*/true, &rigorous_), enclosed = true;
    return rigorous_;
  };
  if (pair_bounds_exclude(side_.problem(), side_.pair_bounds(), boxes_, rigorous)) return false;
  order_.reset(side_.rings().size());
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const std::size_t f = order_[k];
    const std::vector<Ring>& rings = side_.rings()[f];
    double* witness = &cell.witness[2 * f];
    if (tester_.test(rings, boxes_, witness, witness + 1) != Verdict::kEmpty) continue;
    if (tester_.certify_last_empty(rings, rigorous())) {
      order_.pruned_by(k);
      return false;
    }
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
  const Eigen::VectorXd mid = 0.5 * (box.lower + box.upper);
  const std::vector<double> point(mid.data(), mid.data() + mid.size());
  std::vector<PointBox> boxes;
  centre_boxes(point, point, /*rigorous=*/false, &boxes);  // the box's centre, offsets included
  const std::vector<double> lo(box.lower.data(), box.lower.data() + box.lower.size());
  const std::vector<double> hi(box.upper.data(), box.upper.data() + box.upper.size());
  std::vector<PointBox> whole;
  centre_boxes(lo, hi, /*rigorous=*/false, &whole);
  const Eigen::MatrixXd centres = points_at(mid.head(gauge_dims()), centres_);
  const double c = problem_.speed_per_unit;
  RingTester tester(problem_);

  const int others = static_cast<int>(frees_.size()) + (tdoa_ ? 1 : 0);
  Eigen::MatrixXd frees = Eigen::MatrixXd::Zero(2, others);
  if (tdoa_) frees(0, anchor_) = mid(gauge_dims()), frees(1, anchor_) = mid(gauge_dims() + 1);
  for (std::size_t f = 0; f < frees_.size(); ++f) {
    std::vector<Eigen::Vector2d> points;
    std::vector<double> ranges;
    for (const Ring& ring : rings_[f]) {
      if (ring.extent) continue;
      points.push_back(centres.col(ring.point));
      ranges.push_back(c * ring.time - 0.5 * (boxes[static_cast<std::size_t>(ring.point)].w_lo +
                                              boxes[static_cast<std::size_t>(ring.point)].w_hi));
    }
    // Starts: the ring test's feasible point for the whole box, and a grid over the square.
    std::vector<Eigen::Vector2d> starts;
    double wx = std::numeric_limits<double>::quiet_NaN(), wy = wx;
    if (tester.test(rings_[f], whole, &wx, &wy) == Verdict::kFeasible) starts.emplace_back(wx, wy);
    for (int a = 0; a < 8; ++a) {
      for (int b = 0; b < 8; ++b) {
        starts.emplace_back(problem_.bound * (2 * a - 7) / 8.0, problem_.bound * (2 * b - 7) / 8.0);
      }
    }
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Vector2d q : starts) {
      const double cost = fit_point(points, ranges, &q);
      if (cost < best) best = cost, frees(0, frees_[f]) = q.x(), frees(1, frees_[f]) = q.y();
    }
  }
  Configuration start;
  start.receivers = senders_ ? frees : centres;
  start.sources = senders_ ? centres : frees;
  start.emission_times = Eigen::VectorXd::Zero(senders_ ? centres_ : others);
  if (tdoa_) {
    for (int j = 0; j < centres_; ++j) {
      const PointBox& b = boxes[static_cast<std::size_t>(j)];
      start.emission_times(j) = 0.5 * (b.w_lo + b.w_hi) / c;
    }
  }
  return start;
}

}  // namespace

std::unique_ptr<Side> make_ring_sender_side(const Instance& instance, double eps, double extent, double diameter,
                                            bool pair_bounds, double aperture) {
  return std::make_unique<RingSide>(instance, eps, extent, diameter, pair_bounds, aperture, /*senders=*/true);
}

std::unique_ptr<Side> make_ring_receiver_side(const Instance& instance, double eps, double extent, double diameter,
                                              bool pair_bounds, double aperture) {
  return std::make_unique<RingSide>(instance, eps, extent, diameter, pair_bounds, aperture, /*senders=*/false);
}

}  // namespace tdoa::search
