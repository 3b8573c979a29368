#include "far_field/refine_common.h"

#include <stdexcept>

namespace tdoa::far_field {

void prepare_refinement(const Eigen::MatrixXd& distances, const FarFieldRefineOptions& options,
                        FarFieldSolution* solution) {
  if (const std::string error = options.validate(); !error.empty()) {
    throw std::invalid_argument("far-field refinement: " + error);
  }
  if (solution->positions.cols() != distances.rows() || solution->directions.cols() != distances.cols() ||
      solution->positions.rows() != solution->directions.rows() || distances.rows() < 2) {
    throw std::invalid_argument("far-field refinement: the solution does not match the distances");
  }
  if (!distances.allFinite() || !solution->positions.allFinite() || !solution->directions.allFinite()) {
    throw std::invalid_argument("far-field refinement: distances and solution must be finite");
  }
  solution->positions = solution->positions.colwise() - Eigen::VectorXd(solution->positions.col(0));
  for (Eigen::Index j = 0; j < solution->directions.cols(); ++j) {
    const double norm = solution->directions.col(j).norm();
    if (!(norm > 0)) throw std::invalid_argument("far-field refinement: a direction is zero");
    solution->directions.col(j) /= norm;
  }
  update_offsets_and_residuals(distances, solution);
}

}  // namespace tdoa::far_field
