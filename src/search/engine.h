// The branch-and-bound engine shared by both sides of the search: cells of search coordinates,
// a side's certified test of one cell, explored depth-first (default) or breadth-first (the
// paper's Algorithm 1) on oneTBB, with the limits of SearchOptions. It knows nothing of geometry.
#pragma once

#include <tdoa/result.h>
#include <tdoa/search.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace tdoa::search {

struct Cell {
  std::vector<double> lo, hi;
  std::vector<double> witness;  // the side's per-cell memory (feasible directions or points)
  int depth = 0;
};

double half_width(const Cell& cell);  // the L-infinity radius
Box box_of(const Cell& cell);

// A side's test of one cell; one object per thread, so it may keep scratch space.
class CellTest {
 public:
  virtual ~CellTest() = default;
  // False only when it is certified that no solution lies in the cell. A fast "empty" that the
  // certificate cannot confirm keeps the cell and adds one to *uncertified. May update the
  // cell's witness, which its children inherit, and may narrow the cell's bounds to a sub-box
  // that is certified to hold every solution the cell held.
  virtual bool may_hold_solution(Cell& cell, std::int64_t* uncertified) = 0;
  // The coordinate the depth-first strategy should bisect in `cell`, asked right after
  // may_hold_solution kept it (same object, same cell), so the test may answer from what it
  // found there; -1: the widest. The engine takes it while that coordinate's radius is above
  // the target width, else it bisects the widest.
  virtual int split_axis(const Cell& /*cell*/) { return -1; }
  // The radius at which cells become solution boxes in this exploration, told once before the
  // first cell, so that a test can leave out work that only pays over many more levels.
  virtual void set_target_width(double /*width*/) {}
};

// What stopped an exploration (the first that a thread saw, where several apply).
enum class StopCause : char { kNone, kTime, kNodes, kMemory, kCancel };

struct Exploration {
  std::vector<Box> leaves;      // solution boxes (radius <= width), sorted
  std::vector<Box> open;        // cells left undecided by a stop, sorted
  std::int64_t nodes = 0, uncertified = 0, max_open = 0;
  bool stopped = false;         // a limit or a cancel request ended it
  StopCause cause = StopCause::kNone;
};

using CellTestFactory = std::function<std::unique_ptr<CellTest>()>;

// Explores from `root` with options.strategy, keeping cells of radius <= width as solution boxes.
// The result does not depend on the thread count.
Exploration explore(const Cell& root, const CellTestFactory& make_test, const SearchOptions& options,
                    double width, int threads, std::chrono::steady_clock::time_point start);

// The same from several roots at once (breadth-first: they are the first level). Limits count
// from `start` and over all roots together.
Exploration explore(const std::vector<Cell>& roots, const CellTestFactory& make_test, const SearchOptions& options,
                    double width, int threads, std::chrono::steady_clock::time_point start);

}  // namespace tdoa::search
