#include "search/time_shift.h"

#include "search/refined_inside.h"

#include <tdoa/verify.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tdoa::search {
namespace {

// Moves [lo, hi] by `by`, widened by a few units in the last place so that it still encloses
// what it did before the rounding of the sum and of `by` itself.
void move_bounds(double by, double* lo, double* hi) {
  const double scale = std::max({std::abs(*lo), std::abs(*hi), std::abs(by)});
  const double slack = 4 * (std::nextafter(scale, std::numeric_limits<double>::infinity()) - scale);
  *lo = *lo + by - slack;
  *hi = *hi + by + slack;
}

void move_box(const std::vector<std::pair<int, double>>& moves, Box* box) {
  for (const auto& [index, by] : moves) move_bounds(by, &box->lower(index), &box->upper(index));
}

}  // namespace

TimeShift shift_arrival_times(const Instance& instance) {
  TimeShift shift;
  shift.instance = instance;
  shift.offsets.assign(static_cast<std::size_t>(instance.num_signals()), 0.0);
  if (instance.mode != Mode::kTdoa) return shift;
  for (int j = 0; j < instance.num_signals(); ++j) {
    double earliest = std::numeric_limits<double>::infinity(), latest = -earliest;
    for (int i = 0; i < instance.num_receivers(); ++i) {
      if (!instance.heard(i, j)) continue;
      earliest = std::min(earliest, instance.times(i, j));
      latest = std::max(latest, instance.times(i, j));
    }
    if (!(earliest > 0 && latest <= 2 * earliest)) continue;
    for (int i = 0; i < instance.num_receivers(); ++i) {
      if (instance.heard(i, j)) shift.instance.times(i, j) = instance.times(i, j) - earliest;  // exact
    }
    shift.offsets[static_cast<std::size_t>(j)] = earliest;
    shift.any = true;
  }
  return shift;
}

void unshift_result(const Instance& original, const TimeShift& shift,
                    const std::vector<std::pair<int, int>>& emission, SearchResult* result) {
  if (!shift.any) return;
  // Searched emission times, in range units: coordinate, and how far it moves.
  std::vector<std::pair<int, double>> moves;
  const double c = original.speed_per_time_unit();
  for (const auto& [coordinate, signal] : emission) {
    moves.emplace_back(coordinate, c * shift.offsets[static_cast<std::size_t>(signal)]);
  }
  for (Box& box : result->boxes) move_box(moves, &box);
  for (Box& box : result->open) move_box(moves, &box);
  const auto unshift_solution = [&](Solution* solution) {
    if (solution->box) move_box(moves, &*solution->box);
    for (Box& box : solution->boxes) move_box(moves, &box);
    Configuration& configuration = solution->configuration;
    for (Eigen::Index j = 0; j < configuration.emission_times.size(); ++j) {
      configuration.emission_times(j) += shift.offsets[static_cast<std::size_t>(j)];
    }
    judge_solution(original, *result, solution);
  };
  for (SearchCluster& cluster : result->clusters) {
    move_box(moves, &cluster.hull);
    unshift_solution(&cluster.representative);
  }
  if (result->best_so_far) unshift_solution(&*result->best_so_far);
}

}  // namespace tdoa::search
