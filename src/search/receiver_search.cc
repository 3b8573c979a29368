// The receiver search: cells of receiver coordinates in the gauge frame, examined by the
// certified band test, explored depth-first (default) or breadth-first (the paper's Algorithm 1)
// on oneTBB, then grouped into clusters with a verified representative each.
#include "search/band_test.h"
#include "search/clusters.h"

#include <tdoa/refine.h>
#include <tdoa/search.h>
#include <tdoa/verify.h>

#include <Eigen/Dense>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace tdoa {
namespace {

using search::BandTester;
using search::ReceiverBox;
using search::SignalData;
using search::Verdict;
using Clock = std::chrono::steady_clock;

// Depth-first cells above this depth are explored in parallel (fork-join); deeper ones serially.
constexpr int kParallelDepth = 20;
constexpr int kCheckEvery = 64;  // nodes between checks of the limits

struct Cell {
  std::vector<double> lo, hi;
  std::vector<double> witness;  // per signal: the last feasible direction (band_kernel.h)
  int depth = 0;
};

double half_width(const Cell& cell) {
  double w = 0;
  for (std::size_t k = 0; k < cell.lo.size(); ++k) w = std::max(w, 0.5 * (cell.hi[k] - cell.lo[k]));
  return w;
}

struct ThreadState {
  explicit ThreadState(const search::BandProblem& problem) : tester(problem) {}
  BandTester tester;
  std::vector<ReceiverBox> boxes;
  std::vector<Box> leaves;
  std::vector<Box> open;
  std::int64_t nodes = 0, uncertified = 0, unreported = 0;
  double smallest = std::numeric_limits<double>::infinity();
};

class Search {
 public:
  Search(const Instance& instance, const SearchOptions& options, double eps, double extent, double width)
      : instance_(instance), options_(options), width_(width), start_(Clock::now()),
        states_([this] { return ThreadState(problem_); }) {
    n_ = instance.num_receivers();
    dims_ = 2 * n_ - 3;
    problem_.speed = instance.speed;
    problem_.time_unit = instance.time_unit;
    problem_.sample_rate = instance.sample_rate;
    problem_.eps = eps;
    problem_.extent = extent;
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
  }

  Cell root() const {
    const double r = problem_.extent;
    Cell cell;
    cell.lo.assign(static_cast<std::size_t>(dims_), -r);
    cell.hi.assign(static_cast<std::size_t>(dims_), r);
    cell.lo[0] = 0;  // receiver 2 on the positive x-axis
    cell.lo[2] = 0;  // receiver 3 in the upper half plane
    cell.witness.assign(signals_.size(), 0.5);
    return cell;
  }

  // Receiver k (0-based) of a cell: 0 is the origin, 1 has x only, then (x, y) pairs.
  void receiver_boxes(const Cell& cell, std::vector<ReceiverBox>* boxes) const {
    boxes->resize(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      ReceiverBox& b = (*boxes)[static_cast<std::size_t>(i)];
      b = ReceiverBox{};
      if (i >= 1) {
        const std::size_t x = i == 1 ? 0 : static_cast<std::size_t>(2 * i - 3);
        b.x_lo = cell.lo[x], b.x_hi = cell.hi[x];
        if (i >= 2) b.y_lo = cell.lo[x + 1], b.y_hi = cell.hi[x + 1];
      }
      b.cx = 0.5 * (b.x_lo + b.x_hi);
      b.cy = 0.5 * (b.y_lo + b.y_hi);
      const double hx = b.x_hi - b.cx, hy = b.y_hi - b.cy;
      b.radius = std::sqrt(hx * hx + hy * hy) * (1 + 1e-15);  // the certificate recomputes it rigorously
    }
  }

  // True if the cell may hold a solution; false only when certified impossible.
  bool examine(Cell& cell, ThreadState& state) const {
    receiver_boxes(cell, &state.boxes);
    for (int i = 1; i < n_; ++i) {
      if (search::certainly_outside_extent(state.boxes[static_cast<std::size_t>(i)], problem_.extent)) return false;
    }
    for (std::size_t j = 0; j < signals_.size(); ++j) {
      if (state.tester.test(signals_[j], state.boxes, &cell.witness[j]) != Verdict::kEmpty) continue;
      if (state.tester.certify_last_empty(signals_[j], state.boxes)) return false;
      ++state.uncertified;
    }
    return true;
  }

  bool should_stop(ThreadState& state) {
    if (stop_.load(std::memory_order_relaxed)) return true;
    if (++state.unreported < kCheckEvery) return false;
    const std::int64_t total = nodes_.fetch_add(state.unreported, std::memory_order_relaxed) + state.unreported;
    state.unreported = 0;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const std::int64_t memory = boxes_kept_.load(std::memory_order_relaxed) * box_bytes();
    if ((options_.max_nodes > 0 && total >= options_.max_nodes) || elapsed >= options_.max_seconds ||
        memory >= options_.max_memory || (options_.cancel && options_.cancel->load())) {
      stop_.store(true);
      return true;
    }
    if (options_.progress && elapsed - last_report_.load() >= options_.progress_interval) {
      std::lock_guard<std::mutex> lock(report_mutex_);
      if (elapsed - last_report_.load() >= options_.progress_interval) {
        last_report_.store(elapsed);
        SearchProgress progress;
        progress.nodes = total;
        progress.solution_boxes = boxes_kept_.load();
        progress.seconds = elapsed;
        progress.smallest_width = state.smallest;
        options_.progress(progress);
      }
    }
    return false;
  }

  std::int64_t box_bytes() const { return static_cast<std::int64_t>(2 * dims_ * sizeof(double) + 64); }

  static Box box_of(const Cell& cell) {
    return {Eigen::Map<const Eigen::VectorXd>(cell.lo.data(), static_cast<Eigen::Index>(cell.lo.size())),
            Eigen::Map<const Eigen::VectorXd>(cell.hi.data(), static_cast<Eigen::Index>(cell.hi.size()))};
  }

  void keep_leaf(const Cell& cell, ThreadState& state) {
    state.leaves.push_back(box_of(cell));
    boxes_kept_.fetch_add(1, std::memory_order_relaxed);
  }

  // One node of either strategy: true if the cell is to be split, false if it is settled (pruned,
  // kept as a solution box, or left open because the search is stopping).
  bool visit(Cell& cell, ThreadState& state) {
    if (should_stop(state)) {
      state.open.push_back(box_of(cell));
      return false;
    }
    ++state.nodes;
    if (!examine(cell, state)) return false;
    const double w = half_width(cell);
    state.smallest = std::min(state.smallest, w);
    if (w <= width_) {
      keep_leaf(cell, state);
      return false;
    }
    return true;
  }

  // Default strategy: depth-first, bisecting the widest coordinate.
  void explore(Cell cell) {
    if (!visit(cell, states_.local())) return;
    std::size_t axis = 0;
    for (std::size_t k = 1; k < cell.lo.size(); ++k) {
      if (cell.hi[k] - cell.lo[k] > cell.hi[axis] - cell.lo[axis]) axis = k;
    }
    const double middle = 0.5 * (cell.lo[axis] + cell.hi[axis]);
    Cell left = cell;
    left.hi[axis] = middle;
    left.depth = cell.depth + 1;
    cell.lo[axis] = middle;
    cell.depth = left.depth;
    if (left.depth < kParallelDepth) {
      tbb::parallel_invoke([&] { explore(std::move(left)); }, [&] { explore(std::move(cell)); });
    } else {
      explore(std::move(left));
      explore(std::move(cell));
    }
  }

  // The paper's strategy: breadth-first, every coordinate halved at once.
  void explore_breadth_first(Cell root_cell) {
    std::vector<Cell> level{std::move(root_cell)};
    while (!level.empty()) {
      max_open_ = std::max<std::int64_t>(max_open_, static_cast<std::int64_t>(level.size()));
      boxes_kept_.store(static_cast<std::int64_t>(level.size()) + leaves_so_far());
      std::vector<std::vector<Cell>> children(level.size());
      tbb::parallel_for(std::size_t{0}, level.size(), [&](std::size_t index) {
        Cell& cell = level[index];
        if (!visit(cell, states_.local())) return;
        const std::size_t d = cell.lo.size();
        for (std::size_t corner = 0; corner < (std::size_t{1} << d); ++corner) {
          Cell child = cell;
          child.depth = cell.depth + 1;
          for (std::size_t k = 0; k < d; ++k) {
            const double middle = 0.5 * (cell.lo[k] + cell.hi[k]);
            if (corner >> k & 1) child.lo[k] = middle;
            else child.hi[k] = middle;
          }
          children[index].push_back(std::move(child));
        }
      });
      std::vector<Cell> next;
      for (auto& group : children) {
        for (auto& child : group) next.push_back(std::move(child));
      }
      if (stop_.load()) {
        for (const Cell& cell : next) states_.local().open.push_back(box_of(cell));
        break;
      }
      level = std::move(next);
    }
  }

  std::int64_t leaves_so_far() {
    std::int64_t count = 0;
    for (const ThreadState& state : states_) count += static_cast<std::int64_t>(state.leaves.size());
    return count;
  }

  const Instance& instance_;
  const SearchOptions& options_;
  search::BandProblem problem_;
  std::vector<SignalData> signals_;
  int n_ = 0, dims_ = 0;
  double width_ = 0;
  Clock::time_point start_;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> nodes_{0};
  std::atomic<std::int64_t> boxes_kept_{0};
  std::atomic<double> last_report_{0};
  std::mutex report_mutex_;
  std::int64_t max_open_ = 0;
  tbb::enumerable_thread_specific<ThreadState> states_;
};

bool lexicographically_less(const Box& a, const Box& b) {
  for (Eigen::Index k = 0; k < a.lower.size(); ++k) {
    if (a.lower(k) != b.lower(k)) return a.lower(k) < b.lower(k);
  }
  for (Eigen::Index k = 0; k < a.upper.size(); ++k) {
    if (a.upper(k) != b.upper(k)) return a.upper(k) < b.upper(k);
  }
  return false;
}

// Receivers (2 x n, gauge frame) at the centre of a coordinate box.
Eigen::MatrixXd receivers_at(const Eigen::VectorXd& x, int n) {
  Eigen::MatrixXd receivers = Eigen::MatrixXd::Zero(2, n);
  if (n > 1) receivers(0, 1) = x(0);
  for (int i = 2; i < n; ++i) {
    receivers(0, i) = x(2 * i - 3);
    receivers(1, i) = x(2 * i - 2);
  }
  return receivers;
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

int degrees_of_freedom(const Instance& instance) {
  int heard = 0;
  for (int j = 0; j < instance.num_signals(); ++j) heard += instance.num_heard(j);
  const int unknowns = 2 * instance.num_receivers() - 3 + instance.num_signals() * (instance.mode == Mode::kToa ? 2 : 3);
  return unknowns - heard;
}

}  // namespace

Eigen::VectorXd search_coordinates(const Eigen::MatrixXd& receivers) {
  const int n = static_cast<int>(receivers.cols());
  Eigen::VectorXd x(2 * n - 3);
  x(0) = receivers(0, 1);
  for (int i = 2; i < n; ++i) {
    x(2 * i - 3) = receivers(0, i);
    x(2 * i - 2) = receivers(1, i);
  }
  return x;
}

const char* to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::kUnique: return "UNIQUE";
    case SearchStatus::kAmbiguous: return "AMBIGUOUS";
    case SearchStatus::kInfeasible: return "INFEASIBLE";
    case SearchStatus::kIncomplete: return "INCOMPLETE";
  }
  return "?";
}

std::string SearchOptions::validate(const Instance& instance) const {
  if (instance.dim != 2) return "the receiver search works in the plane (dim 2); this instance has dim 3";
  if (instance.mode != Mode::kTdoa) return "the receiver search takes TDOA data (mode tdoa)";
  if (instance.num_receivers() < 3) return "the receiver search needs at least 3 receivers";
  if (!eps && !instance.eps) return "no eps: give --eps or '# eps:' in the instance";
  const double e = eps ? *eps : *instance.eps;
  if (!(e >= 0) || !std::isfinite(e)) return "eps must be finite and not negative";
  if (extent && !(*extent > 0 && std::isfinite(*extent))) return "extent must be positive";
  if (width && !(*width > 0 && std::isfinite(*width))) return "width must be positive";
  if (threads < 0) return "threads must not be negative";
  if (!(max_seconds > 0)) return "max_seconds must be positive";
  if (max_nodes < 0 || max_memory <= 0) return "limits must be positive";
  return "";
}

SearchResult search_receivers(const Instance& instance, const SearchOptions& options) {
  if (const std::string error = options.validate(instance); !error.empty()) {
    throw std::invalid_argument("search_receivers: " + error);
  }
  SearchResult result;
  result.eps = options.eps ? *options.eps : *instance.eps;
  const double c = instance.speed_per_time_unit();
  if (options.extent) {
    result.extent = *options.extent;
  } else if (instance.extent) {
    result.extent = *instance.extent;
  } else {
    // Receivers are at least |d_k - d_1| apart; four times the largest such gap is a stated guess.
    double largest = 0;
    for (int j = 0; j < instance.num_signals(); ++j) {
      for (int i = 0; i < instance.num_receivers(); ++i) {
        for (int k = 0; k < instance.num_receivers(); ++k) {
          if (instance.heard(i, j) && instance.heard(k, j)) {
            largest = std::max(largest, c * std::abs(instance.times(i, j) - instance.times(k, j)));
          }
        }
      }
    }
    result.extent = largest > 0 ? 4 * largest : 1.0;
    result.extent_defaulted = true;
  }
  result.width = options.width ? *options.width : std::max(c * result.eps, 1e-4 * result.extent);
  result.degrees_of_freedom = degrees_of_freedom(instance);

  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  result.threads = threads;
  Search search(instance, options, result.eps, result.extent, result.width);
  tbb::task_arena arena(threads);
  arena.execute([&] {
    if (options.strategy == SearchStrategy::kPaper) search.explore_breadth_first(search.root());
    else search.explore(search.root());
  });

  std::vector<Box> leaves;
  for (ThreadState& state : search.states_) {
    result.nodes += state.nodes;
    result.uncertified += state.uncertified;
    leaves.insert(leaves.end(), state.leaves.begin(), state.leaves.end());
    result.open.insert(result.open.end(), state.open.begin(), state.open.end());
  }
  std::sort(leaves.begin(), leaves.end(), lexicographically_less);
  std::sort(result.open.begin(), result.open.end(), lexicographically_less);
  result.max_open = search.max_open_;

  // Clusters, largest first, each with a representative refined from its most central box.
  const std::vector<std::vector<int>> groups = search::connected_boxes(leaves, 1e-9 * result.extent);
  const int n = instance.num_receivers();
  ThreadState scratch(search.problem_);
  for (const std::vector<int>& group : groups) {
    SearchCluster cluster;
    cluster.boxes = static_cast<std::int64_t>(group.size());
    cluster.hull = leaves[static_cast<std::size_t>(group[0])];
    for (const int index : group) {
      cluster.hull.lower = cluster.hull.lower.cwiseMin(leaves[static_cast<std::size_t>(index)].lower);
      cluster.hull.upper = cluster.hull.upper.cwiseMax(leaves[static_cast<std::size_t>(index)].upper);
    }
    const Eigen::VectorXd centre = 0.5 * (cluster.hull.lower + cluster.hull.upper);
    int best = group[0];
    for (const int index : group) {
      const Box& box = leaves[static_cast<std::size_t>(index)];
      const Box& current = leaves[static_cast<std::size_t>(best)];
      if ((0.5 * (box.lower + box.upper) - centre).squaredNorm() <
          (0.5 * (current.lower + current.upper) - centre).squaredNorm()) {
        best = index;
      }
    }
    const Box& box = leaves[static_cast<std::size_t>(best)];
    Cell cell;
    cell.lo.assign(box.lower.data(), box.lower.data() + box.lower.size());
    cell.hi.assign(box.upper.data(), box.upper.data() + box.upper.size());
    search.receiver_boxes(cell, &scratch.boxes);

    Configuration start;
    start.receivers = receivers_at(0.5 * (box.lower + box.upper), n);
    start.sources = Eigen::MatrixXd::Zero(2, instance.num_signals());
    start.emission_times = Eigen::VectorXd::Zero(instance.num_signals());
    for (int j = 0; j < instance.num_signals(); ++j) {
      const SignalData& signal = search.signals_[static_cast<std::size_t>(j)];
      double witness = 0.5, x = 0, y = 0;
      const bool found = scratch.tester.test(signal, scratch.boxes, &witness) == Verdict::kFeasible &&
                         scratch.tester.source_along(signal, scratch.boxes, witness, &x, &y);
      // Several starts (the band test's point, and the best grid point in each of 8 sectors
      // around receiver 1), each fitted with the receivers fixed; the best fit seeds the source.
      std::vector<Eigen::Vector2d> starts = sector_starts(signal, start.receivers, result.extent);
      if (found) starts.emplace_back(x, y);
      double best_cost = std::numeric_limits<double>::infinity();
      for (Eigen::Vector2d s : starts) {
        const double cost = fit_source(signal, start.receivers, &s);
        if (cost < best_cost) best_cost = cost, x = s.x(), y = s.y();
      }
      start.sources(0, j) = x;
      start.sources(1, j) = y;
      double sum = 0;
      for (std::size_t k = 0; k < signal.heard.size(); ++k) {
        sum += signal.time[k] - (start.receivers.col(signal.heard[k]) - start.sources.col(j)).norm() / c;
      }
      start.emission_times(j) = sum / static_cast<double>(signal.heard.size());
    }
    // Refinement may only move the representative within (a width around) its own cluster.
    Configuration refined = start;
    refine_configuration(instance, &refined);
    const Eigen::VectorXd x = search_coordinates(refined.receivers);
    const bool inside = ((x - cluster.hull.lower).array() >= -result.width).all() &&
                        ((cluster.hull.upper - x).array() >= -result.width).all();
    const Configuration& chosen = inside ? refined : start;
    const VerifyReport report = verify_configuration(instance, chosen, result.eps);
    cluster.representative.configuration = chosen;
    cluster.representative.max_residual = report.max_residual;
    cluster.representative.verified = report.pass;
    cluster.representative.box = cluster.hull;
    cluster.representative.box_count = cluster.boxes;
    if (options.keep_boxes) {
      for (const int index : group) cluster.representative.boxes.push_back(leaves[static_cast<std::size_t>(index)]);
    }
    result.clusters.push_back(std::move(cluster));
  }
  if (options.keep_boxes) result.boxes = leaves;

  const bool stopped = search.stop_.load();
  if (stopped) {
    result.status = SearchStatus::kIncomplete;
    result.message = "stopped by a limit: " + std::to_string(result.open.size()) + " cells still open";
  } else if (result.clusters.empty()) {
    result.status = SearchStatus::kInfeasible;
    result.message = "proven: no configuration within the extent explains the data at this eps";
  } else if (result.clusters.size() == 1 && result.degrees_of_freedom <= 0) {
    result.status = SearchStatus::kUnique;
    result.message = "one cluster";
  } else {
    result.status = SearchStatus::kAmbiguous;
    result.message = std::to_string(result.clusters.size()) + " cluster(s)";
    if (result.degrees_of_freedom > 0) {
      result.message += "; under-determined: " + std::to_string(result.degrees_of_freedom) +
                        " more unknowns than heard entries, so solutions form a continuum";
    }
  }
  int unverified = 0;
  for (const SearchCluster& cluster : result.clusters) unverified += cluster.representative.verified ? 0 : 1;
  if (unverified > 0) {
    result.message += "; " + std::to_string(unverified) + " representative(s) not verified at eps (a smaller "
                      "width may exclude them)";
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - search.start_).count();
  return result;
}

}  // namespace tdoa
