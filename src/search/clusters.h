// Grouping solution boxes into connected clusters: one cluster per distinct solution.
#pragma once

#include <tdoa/result.h>

#include <vector>

namespace tdoa::search {

// Indices of `boxes` grouped by connectivity: two boxes are connected when they overlap or touch
// (within `tolerance`) in every coordinate. Groups are ordered largest first, then by their
// smallest index; indices inside a group ascend. Deterministic for a given input order.
std::vector<std::vector<int>> connected_boxes(const std::vector<Box>& boxes, double tolerance);

}  // namespace tdoa::search
