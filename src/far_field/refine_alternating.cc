#include "far_field/direction_fit.h"
#include "far_field/refine_common.h"

#include <tdoa/far_field_refine.h>

#include <Eigen/Dense>

namespace tdoa {

FarFieldRefineSummary refine_far_field_alternating(const Eigen::MatrixXd& distances,
                                                   FarFieldSolution* solution,
                                                   const FarFieldRefineOptions& options) {
  far_field::prepare_refinement(distances, options, solution);
  // The offsets are eliminated by centering: for fixed positions and directions their best
  // values are the column means, which leaves the centred data and centred positions.
  const Eigen::MatrixXd centred = distances.rowwise() - distances.colwise().mean();
  Eigen::MatrixXd positions = solution->positions, directions = solution->directions;

  FarFieldRefineSummary summary;
  double cost = far_field_cost(distances, positions, directions);
  summary.initial_cost = cost;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    // Positions given the directions: linear least squares, centred ~ Z_c N (minimum norm where
    // the directions leave a coordinate undetermined).
    const Eigen::MatrixXd previous_positions = positions, previous_directions = directions;
    const Eigen::MatrixXd z = directions.transpose().completeOrthogonalDecomposition().solve(centred.transpose());
    positions = z.colwise() - Eigen::VectorXd(z.col(0));
    // Each direction given the positions, globally.
    const Eigen::MatrixXd zc = (positions.colwise() - positions.rowwise().mean()).transpose();
    for (Eigen::Index j = 0; j < directions.cols(); ++j) {
      directions.col(j) = far_field::fit_unit_direction(zc, centred.col(j));
    }
    const double next = far_field_cost(distances, positions, directions);
    const double decrease = cost - next;
    if (decrease < 0) {  // only rounding can do this: keep the better point and stop
      positions = previous_positions;
      directions = previous_directions;
      summary.converged = true;
      break;
    }
    cost = next;
    summary.iterations = iteration;
    summary.cost_history.push_back(next);
    if (options.callback) {
      FarFieldSolution current = *solution;
      current.positions = positions;
      current.directions = directions;
      update_offsets_and_residuals(distances, &current);
      if (!options.callback(iteration, current)) break;
    }
    if (decrease <= options.tolerance * next) {
      summary.converged = true;
      break;
    }
  }
  solution->positions = positions;
  solution->directions = directions;
  update_offsets_and_residuals(distances, solution);
  summary.final_cost = far_field_cost(distances, positions, directions);
  return summary;
}

}  // namespace tdoa
