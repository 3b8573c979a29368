// Which receiver the receiver search puts at the gauge origin. The gauge (origin, positive x-axis,
// upper half plane) may be fixed on any three receivers, and which ones changed the search's time
// up to 3.4 times on the paper's protocol instances without their extent, mostly ill-conditioned
// ones (two receivers close together; docs/SEARCH.md, "Receiver order"). With the default extent
// or a diameter (both about every receiver), the default strategy of the TDOA receiver side
// searches in the order choose_receiver_order gives and moves its result back to the instance's
// receiver order.
#pragma once

#include <tdoa/instance.h>
#include <tdoa/search.h>

#include <string>
#include <vector>

namespace tdoa::search {

// order[k] (0-based) is the instance's receiver searched as receiver k + 1: order[0] at the
// origin, order[1] on the positive x-axis, order[2] above it. The receiver of the closest pair
// (pairwise distances bounded below by c * max_j |t_ij - t_kj|) whose next-nearest receiver is
// nearer goes first; the others keep their order. The identity when no pair shares a signal.
std::vector<int> choose_receiver_order(const Instance& instance);

// The instance with its receivers (names and rows of times) in `order`.
Instance with_receivers_in_order(const Instance& instance, const std::vector<int>& order);

// A configuration's receivers (columns) in `order`, or (`back`) from `order` to the instance's.
Configuration receivers_in_order(const Configuration& configuration, const std::vector<int>& order,
                                 bool back = false);

// Gauge coordinate names ("x3", "x1", "y1", ...) naming the instance's receivers searched in order.
std::vector<std::string> ordered_variable_names(const std::vector<int>& order);

// Moves a result searched in its receiver_order back to the instance's receivers: every configuration's
// receivers back in the instance's order and in its gauge frame (receiver 1 at the origin),
// verified again against `original`. Boxes stay in the searched gauge (result->variables).
void restore_receiver_order(const Instance& original, SearchResult* result);

}  // namespace tdoa::search
