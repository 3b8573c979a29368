// The order in which one thread tests the independent conditions of a cell (the receiver side's
// signals, the ring sides' free points): the one that last pruned a cell comes first. Depth-first,
// the next cells lie beside the last one and the same conditions often prune them. A cell is
// pruned when any condition's emptiness is certified and a kept cell tests them all, so the order
// changes no verdict, only how soon a pruned cell is settled.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace tdoa::search {

class TestOrder {
 public:
  // Conditions 0 .. count-1; the order is kept while the count stays the same.
  void reset(std::size_t count) {
    if (order_.size() == count) return;
    order_.resize(count);
    std::iota(order_.begin(), order_.end(), std::size_t{0});
  }
  std::size_t size() const { return order_.size(); }
  // The condition tested k-th.
  std::size_t operator[](std::size_t k) const { return order_[k]; }
  // The condition tested k-th pruned the cell: it moves to the front.
  void pruned_by(std::size_t k) {
    std::rotate(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(k),
                order_.begin() + static_cast<std::ptrdiff_t>(k) + 1);
  }

 private:
  std::vector<std::size_t> order_;
};

}  // namespace tdoa::search
