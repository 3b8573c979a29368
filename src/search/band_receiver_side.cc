// The receiver side for TDOA data: receiver coordinates in the gauge frame, each cell checked
// against the receivers' pair bounds (pair_bounds.h), tested signal by signal with the certified
// band test (band_test.h), narrowed (band_contractor.h) and split where the signals' conditions
// vary most (band_smear.h).
#include "search/band_contractor.h"
#include "search/band_smear.h"
#include "search/band_test.h"
#include "search/pair_bounds.h"
#include "search/search_side.h"
#include "search/smear.h"
#include "search/test_order.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <numbers>

namespace tdoa::search {
namespace {

// Cells narrower than this share of the extent are narrowed by interval Newton steps before they
// are split (band_contractor.h); wider ones rarely gain from it, and their source regions are
// costly to enclose (1/16 and 1/64 were slower on the paper's protocol at m = 20).
constexpr double kNarrowBelow = 1.0 / 256;
// ... and only while they are at least this many times the target width: closer to it, the few
// bisections left cost less than enclosing the source regions (on the precision sweep of
// docs/SEARCH.md, 8, 16 and 32 took 0.95, 0.89 and 0.92 s in all against 1.12 s without this
// bound; at the protocol's width 1e-3 narrowing then no longer runs, and m = 20 takes 7 to 12 %
// less time for the same nodes).
constexpr double kNarrowAboveWidths = 16;
constexpr int kMaxNarrowings = 8;         // rounds per cell while each shrinks it enough
constexpr double kEnoughShrink = 0.75;    // another round only if the widths' sum fell below this share
// A source region inherited from an ancestor at least this many times wider is enclosed afresh:
// the Newton step's second-order terms grow with the regions, so stale wide ones stall it.
constexpr double kRefreshRegions = 4;
// A refresh that finds the sources too wide to enclose (more than 32 cones as fine as the receiver
// boxes) is tried again only once the cell is this many times smaller still: the cones' scale
// shrinks with the cell, so a poorly localized signal's sources stay too wide, while the Newton
// steps go on narrowing its inherited region (on a probe 1 % below the best fit of an m = 20
// instance, four signals were found too wide 44,000 times each; with this, the same nodes in
// 1.1 to 1.25 times less time).
constexpr double kTooWideBackOff = 4;
constexpr double kBackOff = 16;           // after a round that gains nothing, wait until the radius is this much smaller
// Per signal: its source region's frame (a, b), its box (alpha_lo, alpha_hi, beta_lo, beta_hi;
// band_test.h) and the radius of the cell it was enclosed at.
constexpr std::size_t kRegionSlots = 7;

class BandReceiverSide;

class BandCellTest : public CellTest {
 public:
  explicit BandCellTest(const BandReceiverSide& side);
  bool may_hold_solution(Cell& cell, std::int64_t* uncertified) override;
  int split_axis(const Cell& cell) override;
  void set_target_width(double width) override { width_ = width; }

 private:
  const BandReceiverSide& side_;
  // Narrows the cell by Newton steps; false if that proves it empty.
  bool narrow(Cell& cell);

  BandTester tester_;
  double width_ = 0;
  std::vector<ReceiverBox> boxes_;
  std::vector<SourceRegion> regions_;
  std::vector<double> sources_;  // per signal, the source its test found in the last cell (NaN: none)
  std::vector<double> smear_;
  TestOrder order_;  // of the signals (test_order.h)
};

class BandReceiverSide : public Side {
 public:
  BandReceiverSide(const Instance& instance, double eps, double extent, const BandSideOptions& options)
      : n_(instance.num_receivers()), options_(options) {
    problem_.speed = instance.speed;
    problem_.time_unit = instance.time_unit;
    problem_.sample_rate = instance.sample_rate;
    problem_.eps = eps;
    problem_.extent = extent;
    problem_.diameter = options.diameter;
    problem_.speed_per_unit = instance.speed_per_time_unit();
    for (int j = 0; j < instance.num_signals(); ++j) {
      SignalData signal;
      for (int i = 0; i < n_; ++i) {
        if (!instance.heard(i, j)) continue;
        signal.heard.push_back(i);
        signal.time.push_back(instance.times(i, j));
        signal.range.push_back(problem_.speed_per_unit * instance.times(i, j));
      }
      signals_.push_back(std::move(signal));
    }
    if (options.pair_bounds) pair_bounds_ = make_pair_bounds(instance);
  }

  Cell root() const override {
    const double r = std::min(problem_.extent, options_.aperture);  // receivers within both of the origin
    Cell cell;
    cell.lo.assign(static_cast<std::size_t>(2 * n_ - 3), -r);
    cell.hi.assign(static_cast<std::size_t>(2 * n_ - 3), r);
    cell.lo[0] = 0;  // receiver 2 on the positive x-axis
    if (n_ >= 3) cell.lo[2] = 0;  // receiver 3 in the upper half plane
    // Per signal: the direction last found feasible; then, where cells are narrowed, its source
    // region (alpha_lo NaN: none yet) and the cell radius at which the cones enclosed it (a search
    // that does not narrow leaves them out: every cell and child carries them, and a
    // breadth-first level holds millions of cells).
    cell.witness.assign(signals_.size(), 0.5);
    cell.witness.resize((1 + region_slots()) * signals_.size(), std::nan(""));
    // Then per signal the source its test found last (x, y; NaN: none).
    cell.witness.resize((3 + region_slots()) * signals_.size(), std::nan(""));
    // Last, the radius below which narrowing is tried next (it backs off where it gains nothing).
    cell.witness.push_back(kNarrowBelow * problem_.extent);
    return cell;
  }

  std::unique_ptr<CellTest> make_test() const override { return std::make_unique<BandCellTest>(*this); }

  const std::vector<PairBound>& pair_bounds() const { return pair_bounds_; }
  // Every two receivers lie within this distance: the diameter or the aperture, or any.
  double receiver_reach() const { return std::min(problem_.diameter, options_.aperture); }

  // Receiver k (0-based) of a cell: 0 is the origin, 1 has x only, then (x, y) pairs.
  void receiver_boxes(const std::vector<double>& lo, const std::vector<double>& hi,
                      std::vector<ReceiverBox>* boxes) const {
    boxes->resize(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      ReceiverBox& b = (*boxes)[static_cast<std::size_t>(i)];
      b = ReceiverBox{};
      if (const int x = gauge_x_index(i); x >= 0) b.x_lo = lo[static_cast<std::size_t>(x)], b.x_hi = hi[static_cast<std::size_t>(x)];
      if (const int y = gauge_y_index(i); y >= 0) b.y_lo = lo[static_cast<std::size_t>(y)], b.y_hi = hi[static_cast<std::size_t>(y)];
      b.cx = 0.5 * (b.x_lo + b.x_hi);
      b.cy = 0.5 * (b.y_lo + b.y_hi);
      const double hx = b.x_hi - b.cx, hy = b.y_hi - b.cy;
      b.radius = std::sqrt(hx * hx + hy * hy) * (1 + 1e-15);  // the certificate recomputes it rigorously
    }
  }

  Configuration start(const Box& box) const override { return start_at(box, true); }
  Configuration quick_start(const Box& box) const override { return start_at(box, false); }
  bool reseed(Configuration* configuration) const override;

  Eigen::VectorXd coordinates(const Configuration& configuration) const override {
    return gauge_coordinates(configuration.receivers);
  }

  std::vector<std::string> variables() const override { return gauge_variable_names(n_, ""); }

  const BandProblem& problem() const { return problem_; }
  const std::vector<SignalData>& signals() const { return signals_; }
  int n() const { return n_; }
  bool narrows() const { return options_.narrow; }
  bool narrows_persistently() const { return options_.narrow_persistently; }
  // Doubles per signal in a cell's witness for its source region: only where cells are narrowed.
  std::size_t region_slots() const { return narrows() ? kRegionSlots : 0; }
  bool smears() const { return options_.smear; }

 private:
  // `grid`: a source that the band test's point fits poorly is fitted from the best points of a
  // polar grid too (start), or left at that point's fit (quick_start; the grid only where the
  // test found no point).
  Configuration start_at(const Box& box, bool grid) const;

  int n_;
  BandSideOptions options_;
  std::vector<PairBound> pair_bounds_;
  BandProblem problem_;
  std::vector<SignalData> signals_;
};

BandCellTest::BandCellTest(const BandReceiverSide& side) : side_(side), tester_(side.problem()) {}

bool BandCellTest::may_hold_solution(Cell& cell, std::int64_t* uncertified) {
  side_.receiver_boxes(cell.lo, cell.hi, &boxes_);
  const BandProblem& problem = side_.problem();
  for (int i = 1; i < side_.n(); ++i) {
    if (certainly_outside_extent(boxes_[static_cast<std::size_t>(i)], problem.extent)) return false;
  }
  // No two receivers farther apart than the diameter or the aperture (receiver 1 is the origin).
  const double reach = side_.receiver_reach();
  if (reach < problem.extent) {
    for (int i = 1; i < side_.n(); ++i) {
      if (certainly_outside_extent(boxes_[static_cast<std::size_t>(i)], reach)) return false;
    }
  }
  if (reach < kernel::kInfinity) {
    for (std::size_t i = 1; i < boxes_.size(); ++i) {
      for (std::size_t k = i + 1; k < boxes_.size(); ++k) {
        if (certainly_apart(boxes_[i], boxes_[k], reach)) return false;
      }
    }
  }
  if (pair_bounds_exclude(problem, side_.pair_bounds(), boxes_)) return false;
  const std::vector<SignalData>& signals = side_.signals();
  const bool smears = side_.smears();
  if (smears) sources_.assign(2 * signals.size(), std::nan(""));
  const std::size_t m = signals.size();
  order_.reset(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t j = order_[k];
    const Verdict verdict =
        tester_.test(signals[j], boxes_, &cell.witness[j], &cell.witness[(1 + side_.region_slots()) * m + 2 * j]);
    if (smears && verdict == Verdict::kFeasible) {
      sources_[2 * j] = tester_.last_source_x(), sources_[2 * j + 1] = tester_.last_source_y();
    }
    if (verdict != Verdict::kEmpty) continue;
    if (tester_.certify_last_empty(signals[j], boxes_)) {
      order_.pruned_by(k);
      return false;
    }
    ++*uncertified;
  }
  if (side_.narrows() && half_width(cell) <= cell.witness.back() &&
      (side_.narrows_persistently() || half_width(cell) >= kNarrowAboveWidths * width_)) {
    return narrow(cell);
  }
  return true;
}

// Where the signals' conditions vary most over the cell (smear.h), from the sources found in
// may_hold_solution.
int BandCellTest::split_axis(const Cell& cell) {
  if (!side_.smears()) return -1;
  const std::vector<SignalData>& signals = side_.signals();
  smear_.assign(cell.lo.size(), 0.0);
  for (std::size_t j = 0; j < signals.size(); ++j) {
    if (!std::isnan(sources_[2 * j])) add_smear(signals[j], boxes_, sources_[2 * j], sources_[2 * j + 1], &smear_);
  }
  return smear_axis(cell, smear_);
}

bool BandCellTest::narrow(Cell& cell) {
  const std::vector<SignalData>& signals = side_.signals();
  const std::size_t m = signals.size();
  regions_.resize(m);
  auto width_sum = [&cell] {
    double sum = 0;
    for (std::size_t k = 0; k < cell.lo.size(); ++k) sum += cell.hi[k] - cell.lo[k];
    return sum;
  };
  for (int round = 0; round < kMaxNarrowings; ++round) {
    const double radius = half_width(cell);
    for (std::size_t j = 0; j < m; ++j) {
      double* stored = &cell.witness[m + kRegionSlots * j];
      SourceRegion& region = regions_[j];
      region = {stored[0], stored[1], {stored[2], stored[3], stored[4], stored[5]}};
      const bool known = !std::isnan(region.box.x_lo);
      if (known && !(radius * kRefreshRegions <= stored[6])) continue;
      SourceRegion fresh;
      const RegionVerdict verdict = tester_.source_region(signals[j], boxes_, &fresh, known ? &region : nullptr);
      if (verdict == RegionVerdict::kEmpty) return false;
      stored[6] = verdict == RegionVerdict::kTooWide ? radius / kTooWideBackOff : radius;
      if (verdict == RegionVerdict::kFound) {
        // Both enclose the sources, in the same frame: keep their intersection.
        if (!known) region = fresh;
        PlaneBox& box = region.box;
        box = {std::max(box.x_lo, fresh.box.x_lo), std::min(box.x_hi, fresh.box.x_hi),
               std::max(box.y_lo, fresh.box.y_lo), std::min(box.y_hi, fresh.box.y_hi)};
        if (!(box.x_lo <= box.x_hi && box.y_lo <= box.y_hi)) return false;
      }
    }
    const double before = width_sum();
    const Narrowing outcome = narrow_cell(side_.problem(), signals, side_.n(), &cell.lo, &cell.hi, &regions_);
    if (outcome == Narrowing::kEmpty) return false;
    for (std::size_t j = 0; j < m; ++j) {
      double* stored = &cell.witness[m + kRegionSlots * j];
      const SourceRegion& region = regions_[j];
      stored[0] = region.a, stored[1] = region.b;
      stored[2] = region.box.x_lo, stored[3] = region.box.x_hi, stored[4] = region.box.y_lo, stored[5] = region.box.y_hi;
    }
    side_.receiver_boxes(cell.lo, cell.hi, &boxes_);
    if (outcome == Narrowing::kSame || width_sum() > kEnoughShrink * before) {
      // Little gained: try again only once the cell is several times smaller (unless asked to
      // persist, SearchOptions::narrowing).
      if (round == 0 && !side_.narrows_persistently()) cell.witness.back() = radius / kBackOff;
      break;
    }
  }
  return true;
}

// The emission time (time units) that best fits a source at `source` with the receivers fixed.
double emission_at(const SignalData& signal, const Eigen::MatrixXd& receivers, const Eigen::Vector2d& source, double c) {
  double sum = 0;
  for (std::size_t k = 0; k < signal.heard.size(); ++k) {
    sum += signal.time[k] - (receivers.col(signal.heard[k]) - source).norm() / c;
  }
  return signal.heard.empty() ? 0.0 : sum / static_cast<double>(signal.heard.size());
}

// How far the emission times implied by a source at (x, y) spread (range units).
double spread_at(const SignalData& signal, const Eigen::MatrixXd& receivers, double x, double y) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < signal.heard.size(); ++k) {
    const double u = signal.range[k] - std::hypot(receivers(0, signal.heard[k]) - x, receivers(1, signal.heard[k]) - y);
    lo = std::min(lo, u), hi = std::max(hi, u);
  }
  return hi - lo;
}

// Starting sources for a representative: in each of 8 sectors around receiver 1, the point of a
// polar grid whose implied emission times spread least.
std::vector<Eigen::Vector2d> sector_starts(const SignalData& signal, const Eigen::MatrixXd& receivers, double extent) {
  std::vector<Eigen::Vector2d> starts;
  for (int sector = 0; sector < 8; ++sector) {
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d point(0, 0);
    for (int a = 0; a < 16; ++a) {
      const double angle = 2 * std::numbers::pi * (sector * 16 + a) / 128;
      for (int r = 1; r <= 64; ++r) {
        const double sx = extent * r / 64 * std::cos(angle), sy = extent * r / 64 * std::sin(angle);
        const double spread = spread_at(signal, receivers, sx, sy);
        if (spread < best) best = spread, point = {sx, sy};
      }
    }
    starts.push_back(point);
  }
  return starts;
}

// Least squares for one source and its emission (range units) with the receivers fixed:
// Gauss-Newton on sum (d_i - w - |M_i - S|)^2 from `source`; returns the final cost.
double fit_source(const SignalData& signal, const Eigen::MatrixXd& receivers, Eigen::Vector2d* source) {
  const std::size_t k = signal.heard.size();
  auto cost_at = [&](const Eigen::Vector2d& s, double* w_out) {
    double w = 0;
    for (std::size_t i = 0; i < k; ++i) w += signal.range[i] - (receivers.col(signal.heard[i]) - s).norm();
    w /= static_cast<double>(k);  // the best emission for this source
    double cost = 0;
    for (std::size_t i = 0; i < k; ++i) {
      const double r = signal.range[i] - w - (receivers.col(signal.heard[i]) - s).norm();
      cost += r * r;
    }
    if (w_out) *w_out = w;
    return cost;
  };
  double cost = cost_at(*source, nullptr);
  for (int iteration = 0; iteration < 30; ++iteration) {
    double w = 0;
    cost_at(*source, &w);
    Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(k), 3);
    Eigen::VectorXd residual(static_cast<Eigen::Index>(k));
    for (std::size_t i = 0; i < k; ++i) {
      const Eigen::Vector2d diff = *source - receivers.col(signal.heard[i]);
      const double distance = std::max(diff.norm(), 1e-300);
      residual(static_cast<Eigen::Index>(i)) = signal.range[i] - w - distance;
      jacobian.row(static_cast<Eigen::Index>(i)) << -diff.x() / distance, -diff.y() / distance, -1;
    }
    const Eigen::Vector3d step = jacobian.colPivHouseholderQr().solve(-residual);
    bool improved = false;
    for (double scale = 1; scale > 1e-4 && !improved; scale /= 4) {
      const Eigen::Vector2d trial = *source + scale * step.head<2>();
      const double trial_cost = cost_at(trial, nullptr);
      if (trial_cost < cost) *source = trial, cost = trial_cost, improved = true;
    }
    if (!improved) break;
  }
  return cost;
}

// Fits from each of `starts` (receivers fixed); one that stays within the extent (a fit that
// leaves it, towards a far-field fit say, is not a source the search allows) and costs less than
// *cost becomes *best.
void fit_best_of(const SignalData& signal, const Eigen::MatrixXd& receivers, double extent,
                 const std::vector<Eigen::Vector2d>& starts, Eigen::Vector2d* best, double* cost) {
  for (Eigen::Vector2d s : starts) {
    const double fitted = fit_source(signal, receivers, &s);
    if (s.norm() <= extent && fitted < *cost) *cost = fitted, *best = s;
  }
}

Configuration BandReceiverSide::start_at(const Box& box, bool grid) const {
  const std::vector<double> lo(box.lower.data(), box.lower.data() + box.lower.size());
  const std::vector<double> hi(box.upper.data(), box.upper.data() + box.upper.size());
  std::vector<ReceiverBox> boxes;
  receiver_boxes(lo, hi, &boxes);
  BandTester tester(problem_);
  const double c = problem_.speed_per_unit;
  const int m = static_cast<int>(signals_.size());

  Configuration start;
  start.receivers = points_at(0.5 * (box.lower + box.upper), n_);
  start.sources = Eigen::MatrixXd::Zero(2, m);
  start.emission_times = Eigen::VectorXd::Zero(m);
  for (int j = 0; j < m; ++j) {
    const SignalData& signal = signals_[static_cast<std::size_t>(j)];
    double witness = 0.5, x = 0, y = 0;
    const bool found = tester.test(signal, boxes, &witness) == Verdict::kFeasible &&
                       tester.source_along(signal, boxes, witness, &x, &y);
    // The band test's point, fitted with the receivers fixed, seeds the source if its fit is as
    // good as the true source's can be: with the receivers at their boxes' centres, each residual
    // of the true source is within the box radii and c eps. Otherwise several starts (that point,
    // and the best grid point in each of 8 sectors around receiver 1) are fitted and the best fit
    // seeds it.
    double best_cost = std::numeric_limits<double>::infinity();
    Eigen::Vector2d best(x, y);
    if (found) fit_best_of(signal, start.receivers, problem_.extent, {best}, &best, &best_cost);
    double good = 0;
    for (const int i : signal.heard) {
      const double r = boxes[static_cast<std::size_t>(i)].radius + c * problem_.eps;
      good += 4 * r * r;  // residuals within twice the true source's bound
    }
    if ((grid || !found) && !(best_cost <= good)) {
      fit_best_of(signal, start.receivers, problem_.extent, sector_starts(signal, start.receivers, problem_.extent),
                  &best, &best_cost);
    }
    start.sources.col(j) = best;
    start.emission_times(j) = emission_at(signal, start.receivers, start.sources.col(j), c);
  }
  return start;
}

// A source is re-fitted when its signal's largest residual is at least this fraction of the
// largest over all signals, and replaced when the new fit's cost is below this fraction of the old.
constexpr double kReseedShare = 0.5;
constexpr double kReseedGain = 0.25;

bool BandReceiverSide::reseed(Configuration* configuration) const {
  const double c = problem_.speed_per_unit;
  const int m = static_cast<int>(signals_.size());
  std::vector<double> worst(static_cast<std::size_t>(m), 0.0);
  double overall = 0;
  for (int j = 0; j < m; ++j) {
    const SignalData& signal = signals_[static_cast<std::size_t>(j)];
    for (std::size_t k = 0; k < signal.heard.size(); ++k) {
      const double r = signal.time[k] - configuration->emission_times(j) -
                       (configuration->receivers.col(signal.heard[k]) - configuration->sources.col(j)).norm() / c;
      worst[static_cast<std::size_t>(j)] = std::max(worst[static_cast<std::size_t>(j)], std::abs(r));
    }
    overall = std::max(overall, worst[static_cast<std::size_t>(j)]);
  }
  if (!(overall > problem_.eps)) return false;  // every signal is explained already
  bool moved = false;
  for (int j = 0; j < m; ++j) {
    if (!(worst[static_cast<std::size_t>(j)] >= kReseedShare * overall)) continue;
    const SignalData& signal = signals_[static_cast<std::size_t>(j)];
    Eigen::Vector2d best = configuration->sources.col(j);
    const double before = fit_source(signal, configuration->receivers, &best);
    double best_cost = before;
    fit_best_of(signal, configuration->receivers, problem_.extent,
                sector_starts(signal, configuration->receivers, problem_.extent), &best, &best_cost);
    if (!(best_cost < kReseedGain * before)) continue;
    configuration->sources.col(j) = best;
    configuration->emission_times(j) = emission_at(signal, configuration->receivers, best, c);
    moved = true;
  }
  return moved;
}

}  // namespace

std::unique_ptr<Side> make_band_receiver_side(const Instance& instance, double eps, double extent,
                                              const BandSideOptions& options) {
  return std::make_unique<BandReceiverSide>(instance, eps, extent, options);
}

}  // namespace tdoa::search
