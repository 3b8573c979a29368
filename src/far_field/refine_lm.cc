#include "far_field/problem.h"
#include "far_field/refine_common.h"

#include <tdoa/far_field_refine.h>

#include <algorithm>

namespace tdoa {

FarFieldRefineSummary refine_far_field_lm(const Eigen::MatrixXd& distances, FarFieldSolution* solution,
                                          const FarFieldRefineOptions& options) {
  far_field::prepare_refinement(distances, options, solution);
  far_field::State state{solution->positions, solution->directions, solution->offsets};
  auto cost_of = [&](const far_field::State& s) { return 0.5 * far_field::residuals(distances, s).squaredNorm(); };

  FarFieldRefineSummary summary;
  double cost = cost_of(state);
  summary.initial_cost = cost;
  double lambda = options.lambda;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    bool accepted = false;
    double decrease = 0;
    const far_field::NormalEquations equations = far_field::normal_equations(distances, state);
    while (true) {
      const far_field::State candidate = far_field::retract(state, far_field::damped_step(equations, lambda));
      const double candidate_cost = cost_of(candidate);
      if (candidate_cost < cost) {
        decrease = cost - candidate_cost;
        state = candidate;
        cost = candidate_cost;
        accepted = true;
        if (options.adapt_lambda) lambda = std::max(lambda / 10, 1e-15);
        break;
      }
      if (!options.adapt_lambda || lambda > 1e12) break;
      lambda *= 10;
    }
    if (!accepted) {  // no step lowers the cost: a minimum to working precision
      summary.converged = true;
      break;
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
    if (decrease <= options.tolerance * cost) {
      summary.converged = true;
      break;
    }
  }
  solution->positions = state.positions;
  solution->directions = state.directions;
  update_offsets_and_residuals(distances, solution);
  summary.final_cost = far_field_cost(distances, solution->positions, solution->directions);
  return summary;
}

}  // namespace tdoa
