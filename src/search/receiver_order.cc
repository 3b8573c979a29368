#include "search/receiver_order.h"

#include "search/pair_bounds.h"
#include "search/refined_inside.h"

#include <tdoa/verify.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace tdoa::search {

std::vector<int> choose_receiver_order(const Instance& instance) {
  const int n = instance.num_receivers();
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  if (n < 3) return order;
  // |M_i - M_k| >= |d_ij - d_kj| for every signal both heard (the pair bounds, pair_bounds.h);
  // with many signals the largest such difference is close to the distance itself. NaN: no
  // shared signal.
  const double c = instance.speed_per_time_unit();
  Eigen::MatrixXd apart = Eigen::MatrixXd::Constant(n, n, std::nan(""));
  for (const PairBound& bound : make_pair_bounds(instance)) {
    const double later = std::max(bound.a_later.a - bound.a_later.b, bound.b_later.b - bound.b_later.a);
    apart(bound.a, bound.b) = apart(bound.b, bound.a) = c * later;
  }
  int a = -1, b = -1;
  for (int i = 0; i < n; ++i) {
    for (int k = i + 1; k < n; ++k) {
      if (!std::isnan(apart(i, k)) && (a < 0 || apart(i, k) < apart(a, b))) a = i, b = k;
    }
  }
  if (a < 0) return order;
  const auto next_nearest = [&](int p, int partner) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
      if (k != p && k != partner && !std::isnan(apart(p, k))) nearest = std::min(nearest, apart(p, k));
    }
    return nearest;
  };
  const int first = next_nearest(b, a) < next_nearest(a, b) ? b : a;
  order.erase(order.begin() + first);
  order.insert(order.begin(), first);
  return order;
}

Instance with_receivers_in_order(const Instance& instance, const std::vector<int>& order) {
  Instance ordered = instance;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int from = order[k];
    ordered.receivers[k] = instance.receivers[static_cast<std::size_t>(from)];
    ordered.times.row(static_cast<Eigen::Index>(k)) = instance.times.row(from);
  }
  return ordered;
}

Configuration receivers_in_order(const Configuration& configuration, const std::vector<int>& order, bool back) {
  Configuration moved = configuration;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto searched = static_cast<Eigen::Index>(k), own = static_cast<Eigen::Index>(order[k]);
    if (back) moved.receivers.col(own) = configuration.receivers.col(searched);
    else moved.receivers.col(searched) = configuration.receivers.col(own);
  }
  return moved;
}

std::vector<std::string> ordered_variable_names(const std::vector<int>& order) {
  std::vector<std::string> names;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::string label = std::to_string(order[k] + 1);
    names.push_back("x" + label);
    if (k >= 2) names.push_back("y" + label);
  }
  return names;
}

void restore_receiver_order(const Instance& original, SearchResult* result) {
  if (!result->reordered()) return;
  const std::vector<int>& order = result->receiver_order;
  const auto restore = [&](Solution* solution) {
    solution->configuration = to_gauge_frame(receivers_in_order(solution->configuration, order, /*back=*/true));
    judge_solution(original, *result, solution);
  };
  for (SearchCluster& cluster : result->clusters) restore(&cluster.representative);
  if (result->best_so_far) restore(&*result->best_so_far);
}

}  // namespace tdoa::search
