#include "search/engine.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>

namespace tdoa::search {
namespace {

using Clock = std::chrono::steady_clock;

// Depth-first cells above this depth are explored in parallel (fork-join); deeper ones serially.
constexpr int kParallelDepth = 20;
constexpr int kCheckEvery = 64;  // nodes between checks of the limits

struct ThreadState {
  std::unique_ptr<CellTest> test;
  std::vector<Box> leaves, open;
  std::int64_t nodes = 0, uncertified = 0, unreported = 0;
  double smallest = std::numeric_limits<double>::infinity();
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

class Engine {
 public:
  Engine(const CellTestFactory& make_test, const SearchOptions& options, double width, Clock::time_point start,
         std::int64_t roots)
      : options_(options), width_(width), start_(start), open_now_(roots), max_open_(roots),
        states_([&make_test] { ThreadState state;
          state.test = make_test();
          return state; }) {}

  bool should_stop(ThreadState& state) {
    if (stop_.load(std::memory_order_relaxed)) return true;
    if (++state.unreported < kCheckEvery) return false;
    const std::int64_t total = nodes_.fetch_add(state.unreported, std::memory_order_relaxed) + state.unreported;
    state.unreported = 0;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const std::int64_t memory = boxes_kept_.load(std::memory_order_relaxed) * box_bytes_;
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

  // One node of either strategy: true if the cell is to be split, false if it is settled (pruned,
  // kept as a solution box, or left open because the search is stopping).
  bool visit(Cell& cell, ThreadState& state) {
    open_now_.fetch_sub(1, std::memory_order_relaxed);
    if (should_stop(state)) {
      state.open.push_back(box_of(cell));
      return false;
    }
    ++state.nodes;
    if (!state.test->may_hold_solution(cell, &state.uncertified)) return false;
    const double w = half_width(cell);
    state.smallest = std::min(state.smallest, w);
    if (w <= width_) {
      state.leaves.push_back(box_of(cell));
      boxes_kept_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    return true;
  }

  // Default strategy: depth-first, bisecting the coordinate the test asks for, else the widest.
  void depth_first(Cell cell) {
    ThreadState& state = states_.local();
    if (!visit(cell, state)) return;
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
    if (left.depth < kParallelDepth) {
      tbb::parallel_invoke([&] { depth_first(std::move(left)); }, [&] { depth_first(std::move(cell)); });
    } else {
      depth_first(std::move(left));
      depth_first(std::move(cell));
    }
  }

  // The paper's strategy: breadth-first, every coordinate halved at once.
  void breadth_first(std::vector<Cell> level) {
    while (!level.empty()) {
      open_now_.store(static_cast<std::int64_t>(level.size()));
      note_open(static_cast<std::int64_t>(level.size()));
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

  // The most cells created and not yet visited at one time (depth-first: the pending siblings
  // on every thread's path; breadth-first: a whole level).
  void note_open(std::int64_t count) {
    std::int64_t seen = max_open_.load(std::memory_order_relaxed);
    while (count > seen && !max_open_.compare_exchange_weak(seen, count, std::memory_order_relaxed)) {
    }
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
      result.leaves.insert(result.leaves.end(), state.leaves.begin(), state.leaves.end());
      result.open.insert(result.open.end(), state.open.begin(), state.open.end());
    }
    std::sort(result.leaves.begin(), result.leaves.end(), lexicographically_less);
    std::sort(result.open.begin(), result.open.end(), lexicographically_less);
    result.max_open = max_open_.load();
    result.stopped = stop_.load();
    return result;
  }

  void set_box_bytes(std::size_t dims) { box_bytes_ = static_cast<std::int64_t>(2 * dims * sizeof(double) + 64); }

 private:
  const SearchOptions& options_;
  double width_ = 0;
  Clock::time_point start_;
  std::int64_t box_bytes_ = 0;
  std::atomic<bool> stop_{false};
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
  engine.set_box_bytes(roots.front().lo.size());
  tbb::task_arena arena(threads);
  arena.execute([&] {
    if (options.strategy == SearchStrategy::kPaper) {
      engine.breadth_first(roots);
    } else {
      tbb::parallel_for(std::size_t{0}, roots.size(), [&](std::size_t k) { engine.depth_first(roots[k]); });
    }
  });
  return engine.collect();
}

}  // namespace tdoa::search
