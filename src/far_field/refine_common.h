// What both far-field refinements do before and after iterating.
#pragma once

#include <tdoa/far_field_refine.h>

namespace tdoa::far_field {

// Validates options and sizes (std::invalid_argument), moves receiver 1 to the origin and
// makes the directions unit length.
void prepare_refinement(const Eigen::MatrixXd& distances, const FarFieldRefineOptions& options,
                        FarFieldSolution* solution);

}  // namespace tdoa::far_field
