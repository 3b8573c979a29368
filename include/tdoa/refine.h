// Least-squares refinement of a configuration over all heard entries (Levenberg-Marquardt).
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/instance.h>

namespace tdoa {

struct RefineOptions {
  int max_iterations = 100;
  double initial_lambda = 1e-3;   // damping, relative to the diagonal of J^T J
  double tolerance = 1e-15;       // stop when the cost falls by less than this fraction
};

struct RefineSummary {
  int iterations = 0;
  double initial_cost = 0;        // 1/2 sum of squared residuals (time units)
  double final_cost = 0;
  bool converged = false;
};

// Minimizes sum (t_ij - u_j - |M_i - S_j| / c)^2 over the free coordinates of the gauge frame
// (receiver 1 fixed; receiver k < dim keeps its first k-1 coordinates free, the rest fixed), the
// sources and, in TDOA mode, the emission times. The configuration must match the instance.
RefineSummary refine_configuration(const Instance& instance, Configuration* configuration,
                                   const RefineOptions& options = {});

}  // namespace tdoa
