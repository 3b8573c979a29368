#include "search/engine.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <iterator>
#include <cstdio>
#include <cstdlib>
#include <atomic>
#include <limits>
#include <mutex>

namespace tdoa::search {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kCheckEvery = 64;  // nodes between checks of the limits
constexpr std::size_t kChunkCells = std::size_t{1} << 16;  // breadth-first: cells made at a time
// After a stop the solution boxes are sorted and grouped into clusters and the result is
// written: 0.86 us a box on the 2-core machine (2.7 million boxes of a stopped degenerate 5-D
// search, 2 threads: sorting 0.8 s, grouping 1.2 s, the rest 0.3 s; 0.7 us in a jittered m = 10
// search with 1.2 million), and the machine's speed varies by 1.5 times: the time limit keeps
// this much per box in reserve, at most kMostReserve of the limit.
constexpr double kGroupingSecondsPerBox = 1.0e-6;
constexpr double kMostReserve = 0.5;

struct ThreadState {
  std::unique_ptr<CellTest> test;
  std::vector<Box> leaves, open;
  std::int64_t nodes = 0, uncertified = 0, unreported = 0;
  double smallest = std::numeric_limits<double>::infinity();
};

// Sorts boxes by their lower corners, then their upper ones, lexicographically: the order in
// which results are reported, whatever the threads did. The coordinates are compared in one
// contiguous array (a million boxes of a paved solution set took a third of a second to sort
// through their own heap storage).
void sort_boxes(std::vector<Box>& boxes) {
  if (boxes.empty()) return;
  const std::size_t dims = static_cast<std::size_t>(boxes[0].lower.size()), row = 2 * dims;
  std::vector<double> flat(boxes.size() * row);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    std::copy(boxes[i].lower.data(), boxes[i].lower.data() + dims, flat.data() + i * row);
    std::copy(boxes[i].upper.data(), boxes[i].upper.data() + dims, flat.data() + i * row + dims);
  }
  std::vector<std::size_t> order(boxes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  tbb::parallel_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double* x = flat.data() + a * row;
    const double* y = flat.data() + b * row;
    for (std::size_t k = 0; k < row; ++k) {
      if (x[k] != y[k]) return x[k] < y[k];
    }
    return false;
  });
  // Rebuilt in order from the array, so that neighbours in the order lie close in memory too.
  const auto d = static_cast<Eigen::Index>(dims);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const double* x = flat.data() + order[k] * row;
    boxes[k].lower = Eigen::Map<const Eigen::VectorXd>(x, d);
    boxes[k].upper = Eigen::Map<const Eigen::VectorXd>(x + dims, d);
  }
}

class Engine {
 public:
  Engine(const CellTestFactory& make_test, const SearchOptions& options, double width, Clock::time_point start,
         std::int64_t roots)
      : options_(options), width_(width), start_(start), open_now_(roots), max_open_(roots),
        states_([&make_test, width] { ThreadState state;
          state.test = make_test();
          state.test->set_target_width(width);
          return state; }) {}

  // Whether a limit is reached with `total` nodes and `boxes` solution boxes held (besides the
  // cells the breadth-first strategy holds); sets stop_ if so.
  bool limit_reached(std::int64_t total, std::int64_t boxes, double elapsed) {
    const std::int64_t bytes = boxes * box_bytes_ + cells_held_.load(std::memory_order_relaxed) * cell_bytes_;
    const double reserve = std::min(kMostReserve * options_.max_seconds, kGroupingSecondsPerBox * static_cast<double>(boxes));
    StopCause cause = StopCause::kNone;
    if (options_.cancel && options_.cancel->load()) cause = StopCause::kCancel;
    else if (options_.max_nodes > 0 && total >= options_.max_nodes) cause = StopCause::kNodes;
    else if (bytes >= options_.max_memory) cause = StopCause::kMemory;
    else if (elapsed >= options_.max_seconds - reserve) cause = StopCause::kTime;
    if (cause != StopCause::kNone) {
      StopCause none = StopCause::kNone;
      cause_.compare_exchange_strong(none, cause);
      stop_.store(true);
    }
    return stop_.load();
  }

  double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  bool should_stop(ThreadState& state) {
    if (stop_.load(std::memory_order_relaxed)) return true;
    if (++state.unreported < kCheckEvery) return false;
    const std::int64_t total = nodes_.fetch_add(state.unreported, std::memory_order_relaxed) + state.unreported;
    state.unreported = 0;
    const double elapsed = this->elapsed();
    if (limit_reached(total, boxes_kept_.load(std::memory_order_relaxed), elapsed)) return true;
    if (options_.progress && elapsed - last_report_.load() >= options_.progress_interval) {
      std::lock_guard<std::mutex> lock(report_mutex_);
      if (elapsed - last_report_.load() >= options_.progress_interval) {
        last_report_.store(elapsed);
        SearchProgress progress;
        progress.nodes = total;
        progress.solution_boxes = boxes_kept_.load();
        progress.seconds = elapsed;
        progress.smallest_width = state.smallest;
        progress.open_cells = open_now_.load(std::memory_order_relaxed);
        options_.progress(progress);
      }
    }
    return false;
  }

  enum class Visit : char {
    kSplit,    // to be split
    kSettled,  // pruned, or kept as a solution box
    kStopped,  // not tested: the search is stopping (the caller reports it as open)
  };

  // One node of either strategy.
  Visit visit(Cell& cell, ThreadState& state) {
    open_now_.fetch_sub(1, std::memory_order_relaxed);
    if (should_stop(state)) return Visit::kStopped;
    ++state.nodes;
    if (!state.test->may_hold_solution(cell, &state.uncertified)) return Visit::kSettled;
    const double w = half_width(cell);
    state.smallest = std::min(state.smallest, w);
    if (w <= width_) {
      state.leaves.push_back(box_of(cell));
      boxes_kept_.fetch_add(1, std::memory_order_relaxed);
      return Visit::kSettled;
    }
    return Visit::kSplit;
  }

  // Default strategy: depth-first, bisecting the coordinate the test asks for, else the widest.
  void depth_first(Cell cell) {
    ThreadState& state = states_.local();
    const Visit outcome = visit(cell, state);
    if (outcome == Visit::kStopped) state.open.push_back(box_of(cell));
    if (outcome != Visit::kSplit) return;
    note_open(open_now_.fetch_add(2, std::memory_order_relaxed) + 2);
    std::size_t axis = 0;
    for (std::size_t k = 1; k < cell.lo.size(); ++k) {
      if (cell.hi[k] - cell.lo[k] > cell.hi[axis] - cell.lo[axis]) axis = k;
    }
    if (const int hint = state.test->split_axis(cell);
        hint >= 0 && 0.5 * (cell.hi[static_cast<std::size_t>(hint)] - cell.lo[static_cast<std::size_t>(hint)]) > width_) {
      axis = static_cast<std::size_t>(hint);
    }
    const double middle = 0.5 * (cell.lo[axis] + cell.hi[axis]);
    Cell left = cell;
    left.hi[axis] = middle;
    left.depth = cell.depth + 1;
    cell.lo[axis] = middle;
    cell.depth = left.depth;
    // Fork-join at every depth: a task costs far less than a node's test (microseconds), and
    // the work can lie deep in one branch (the paving of a solution set, or a proof of
    // infeasibility just below the optimal eps), which a cut-off depth would leave to one thread.
    tbb::parallel_invoke([&] { depth_first(std::move(left)); }, [&] { depth_first(std::move(cell)); });
  }

  // The paper's strategy: breadth-first, every coordinate halved at once. A level is made and
  // visited a chunk of parents at a time, so that only the cells still to be split are held, not
  // a whole level of 2^d children each (with the cells' per-signal memory that ran to gigabytes
  // at m = 50, and allocating it took seconds beyond a time limit), and a limit stops it within a
  // chunk. A stop reports what is undecided coarsely rather than box by box: a parent whose
  // children were not all tested is open as a whole (it covers them), as is every parent of a
  // chunk not yet made, and a tested cell still to be split is open itself. So a limit does not
  // wait for millions of boxes to be listed.
  void breadth_first(std::vector<Cell> roots) {
    std::vector<Box>& open = states_.local().open;
    std::vector<Cell> to_split;  // the cells of the last level visited that are to be split
    {
      note_open(static_cast<std::int64_t>(roots.size()));
      cells_held_.store(static_cast<std::int64_t>(roots.size()));
      std::vector<Visit> outcome(roots.size());
      tbb::parallel_for(std::size_t{0}, roots.size(), [&](std::size_t k) { outcome[k] = visit(roots[k], states_.local()); });
      for (std::size_t k = 0; k < roots.size(); ++k) {
        if (stop_.load() && outcome[k] != Visit::kSettled) open.push_back(box_of(roots[k]));
        if (outcome[k] == Visit::kSplit) to_split.push_back(std::move(roots[k]));
      }
      if (stop_.load()) return;
    }
    const std::size_t d = to_split.empty() ? 0 : to_split.front().lo.size();
    const std::size_t fan = std::size_t{1} << d;
    const std::size_t chunk = std::max<std::size_t>(1, kChunkCells / fan);  // parents per chunk
    while (!to_split.empty()) {
      note_open(static_cast<std::int64_t>(to_split.size() * fan));  // the level, as the paper counts it
      std::vector<Cell> next;
      for (std::size_t first = 0; first < to_split.size(); first += chunk) {
        const std::size_t last = std::min(first + chunk, to_split.size());
        const std::size_t count = (last - first) * fan;
        cells_held_.store(static_cast<std::int64_t>(to_split.size() - first + next.size() + count));
        if (!stop_.load()) limit_reached(nodes_so_far(), leaves_so_far(), elapsed());
        std::vector<Cell> children;
        std::vector<Visit> outcome;
        if (!stop_.load()) {
          children.resize(count);
          tbb::parallel_for(std::size_t{0}, last - first, [&](std::size_t p) {
            const Cell& cell = to_split[first + p];
            for (std::size_t corner = 0; corner < fan; ++corner) {
              Cell& child = children[p * fan + corner];
              child = cell;
              child.depth = cell.depth + 1;
              for (std::size_t k = 0; k < d; ++k) {
                const double middle = 0.5 * (cell.lo[k] + cell.hi[k]);
                if (corner >> k & 1) child.lo[k] = middle;
                else child.hi[k] = middle;
              }
            }
          });
          // What the level still has to test, this chunk's cells and those of the chunks after it.
          open_now_.store(static_cast<std::int64_t>((to_split.size() - first) * fan));
          outcome.resize(count);
          tbb::parallel_for(std::size_t{0}, count, [&](std::size_t k) { outcome[k] = visit(children[k], states_.local()); });
        }
        if (stop_.load()) {
          for (const Cell& cell : next) open.push_back(box_of(cell));
          for (std::size_t p = first; p < to_split.size(); ++p) {
            const std::size_t from = (p - first) * fan;
            bool untested = p >= last || outcome.empty();  // its chunk not made, or not all tested
            for (std::size_t k = from; k < from + fan && !untested; ++k) untested = outcome[k] == Visit::kStopped;
            if (untested) {
              open.push_back(box_of(to_split[p]));
              continue;
            }
            for (std::size_t k = from; k < from + fan; ++k) {
              if (outcome[k] != Visit::kSettled) open.push_back(box_of(children[k]));
            }
          }
          return;
        }
        for (std::size_t k = 0; k < count; ++k) {
          if (outcome[k] == Visit::kSplit) next.push_back(std::move(children[k]));
        }
      }
      to_split = std::move(next);
    }
  }

  // The most cells created and not yet visited at one time (depth-first: the pending siblings
  // on every thread's path; breadth-first: a whole level).
  void note_open(std::int64_t count) {
    std::int64_t seen = max_open_.load(std::memory_order_relaxed);
    while (count > seen && !max_open_.compare_exchange_weak(seen, count, std::memory_order_relaxed)) {
    }
  }

  std::int64_t nodes_so_far() {
    std::int64_t count = 0;
    for (const ThreadState& state : states_) count += state.nodes;
    return count;
  }

  std::int64_t leaves_so_far() {
    std::int64_t count = 0;
    for (const ThreadState& state : states_) count += static_cast<std::int64_t>(state.leaves.size());
    return count;
  }

  Exploration collect() {
    Exploration result;
    for (ThreadState& state : states_) {
      result.nodes += state.nodes;
      result.uncertified += state.uncertified;
      result.leaves.insert(result.leaves.end(), std::make_move_iterator(state.leaves.begin()),
                           std::make_move_iterator(state.leaves.end()));
      result.open.insert(result.open.end(), std::make_move_iterator(state.open.begin()),
                         std::make_move_iterator(state.open.end()));
    }
    sort_boxes(result.leaves);
    sort_boxes(result.open);
    result.max_open = max_open_.load();
    result.stopped = stop_.load();
    result.cause = cause_.load();
    return result;
  }

  // What a solution box and a held cell (with its side's memory) cost: their doubles and about
  // 32 bytes per allocation besides.
  void set_sizes(const Cell& cell) {
    box_bytes_ = static_cast<std::int64_t>(2 * cell.lo.size() * sizeof(double) + 64);
    cell_bytes_ = static_cast<std::int64_t>(sizeof(Cell) + (2 * cell.lo.size() + cell.witness.size()) * sizeof(double) + 96);
  }

 private:
  const SearchOptions& options_;
  double width_ = 0;
  Clock::time_point start_;
  std::int64_t box_bytes_ = 0, cell_bytes_ = 0;
  std::atomic<std::int64_t> cells_held_{0};  // breadth-first: the cells a level holds
  std::atomic<bool> stop_{false};
  std::atomic<StopCause> cause_{StopCause::kNone};
  std::atomic<std::int64_t> nodes_{0};
  std::atomic<std::int64_t> boxes_kept_{0};
  std::atomic<double> last_report_{0};
  std::mutex report_mutex_;
  std::atomic<std::int64_t> open_now_;  // cells created and not yet visited
  std::atomic<std::int64_t> max_open_;
  tbb::enumerable_thread_specific<ThreadState> states_;
};

}  // namespace

double half_width(const Cell& cell) {
  double w = 0;
  for (std::size_t k = 0; k < cell.lo.size(); ++k) w = std::max(w, 0.5 * (cell.hi[k] - cell.lo[k]));
  return w;
}

Box box_of(const Cell& cell) {
  return {Eigen::Map<const Eigen::VectorXd>(cell.lo.data(), static_cast<Eigen::Index>(cell.lo.size())),
          Eigen::Map<const Eigen::VectorXd>(cell.hi.data(), static_cast<Eigen::Index>(cell.hi.size()))};
}

Exploration explore(const Cell& root, const CellTestFactory& make_test, const SearchOptions& options,
                    double width, int threads, Clock::time_point start) {
  return explore(std::vector<Cell>{root}, make_test, options, width, threads, start);
}

Exploration explore(const std::vector<Cell>& roots, const CellTestFactory& make_test, const SearchOptions& options,
                    double width, int threads, Clock::time_point start) {
  Engine engine(make_test, options, width, start, static_cast<std::int64_t>(roots.size()));
  if (roots.empty()) return engine.collect();
  engine.set_sizes(roots.front());
  tbb::task_arena arena(threads);
  arena.execute([&] {
    if (options.strategy == SearchStrategy::kPaper) {
      engine.breadth_first(roots);
    } else {
      tbb::parallel_for(std::size_t{0}, roots.size(), [&](std::size_t k) { engine.depth_first(roots[k]); });
    }
  });
  return arena.execute([&] { return engine.collect(); });
}

}  // namespace tdoa::search
