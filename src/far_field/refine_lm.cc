#include "far_field/problem.h"
#include "far_field/refine_common.h"

#include <tdoa/far_field_refine.h>

#include <algorithm>
#include <cmath>

namespace tdoa {

FarFieldRefineSummary refine_far_field_lm(const Eigen::MatrixXd& distances, FarFieldSolution* solution,
                                          const FarFieldRefineOptions& options) {
  far_field::prepare_refinement(distances, options, solution);
  far_field::State state{solution->positions, solution->directions, solution->offsets};
  auto cost_of = [&](const far_field::State& s) { return 0.5 * far_field::residuals(distances, s).squaredNorm(); };

  FarFieldRefineSummary summary;
  double cost = cost_of(state);
  summary.initial_cost = cost;
  far_field::State best = state;
  double best_cost = cost;
  double lambda = options.lambda;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    const far_field::NormalEquations equations = far_field::normal_equations(distances, state);
    double change = 0;
    bool moved = false;
    if (options.adapt_lambda) {
      // Classic Levenberg-Marquardt: only a step that lowers the cost is taken.
      while (lambda <= 1e12) {
        const far_field::State candidate = far_field::retract(state, far_field::damped_step(equations, lambda));
        const double candidate_cost = cost_of(candidate);
        if (candidate_cost < cost) {
          change = cost - candidate_cost;
          state = candidate;
          cost = candidate_cost;
          moved = true;
          lambda = std::max(lambda / 10, 1e-10);
          break;
        }
        lambda *= 10;
      }
      if (!moved) {  // no step lowers the cost: a minimum to working precision
        summary.converged = true;
        break;
      }
    } else {
      // The paper's Algorithm 3: lambda fixed, every step taken; the best point is kept.
      state = far_field::retract(state, far_field::damped_step(equations, lambda));
      const double next = cost_of(state);
      change = std::abs(cost - next);
      cost = next;
    }
    if (cost < best_cost) {
      best = state;
      best_cost = cost;
    }
    summary.iterations = iteration;
    summary.cost_history.push_back(cost);
    if (options.callback) {
      FarFieldSolution current = *solution;
      current.positions = state.positions;
      current.directions = state.directions;
      update_offsets_and_residuals(distances, &current);
      if (!options.callback(iteration, current)) break;
    }
    if (change <= options.tolerance * cost) {
      summary.converged = true;
      break;
    }
  }
  state = best;
  solution->positions = state.positions;
  solution->directions = state.directions;
  update_offsets_and_residuals(distances, solution);
  summary.final_cost = far_field_cost(distances, solution->positions, solution->directions);
  return summary;
}

}  // namespace tdoa
