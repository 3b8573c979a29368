// Refinement of a configuration over all heard entries: least squares (Levenberg-Marquardt), and
// the largest residual (minimax).
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/instance.h>

#include <limits>

namespace tdoa {

struct RefineOptions {
  int max_iterations = 100;
  double initial_lambda = 1e-3;   // damping, relative to the diagonal of J^T J
  double tolerance = 1e-15;       // stop when the cost falls by less than this fraction
  // Every source is kept within this distance of receiver 1: one of the start, or of a step, that
  // lies farther is pulled back onto the circle (the search's extent; far-field fits escape it).
  double max_source_distance = std::numeric_limits<double>::infinity();
  // Every source is kept within this distance of every receiver (the scene's diameter): one that
  // lies farther is moved towards the receivers' centroid until it is within (before the pull
  // towards receiver 1 above, which keeps it so).
  double diameter = std::numeric_limits<double>::infinity();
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

struct MinimaxOptions {
  int max_rounds = 60;            // linearizations
  int lawson_iterations = 20;     // reweightings of each linearized problem
  double initial_lambda = 1e-6;   // damping, relative to the diagonal of the weighted J^T J
  double tolerance = 1e-6;        // stop when a round lowers the max residual by less than this fraction
  double max_source_distance = std::numeric_limits<double>::infinity();  // as in RefineOptions
  double diameter = std::numeric_limits<double>::infinity();             // as in RefineOptions
};

struct MinimaxSummary {
  int rounds = 0;
  double initial_max = 0;         // max |residual| (time units)
  double final_max = 0;
};

// Lowers the largest |t_ij - u_j - |M_i - S_j| / c| over the same unknowns as
// refine_configuration, from a nearby start (a least-squares fit, say): each round linearizes
// the residuals and approaches the linear minimax step by Lawson's iteratively reweighted least
// squares; a step is taken only if the true max residual falls. The eps at which a configuration
// verifies is its max residual, so this is what `--eps auto` and representatives that miss eps
// after least squares need. A local method: it certifies nothing.
MinimaxSummary refine_max_residual(const Instance& instance, Configuration* configuration,
                                   const MinimaxOptions& options = {});

}  // namespace tdoa
