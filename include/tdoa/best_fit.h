// Certified best fit: the smallest eps for which the data are explainable, bracketed by certified
// searches (`tdoa solve --eps auto`). This is the global L-infinity optimum of the calibration.
#pragma once

#include <tdoa/search.h>

namespace tdoa {

struct BestFitOptions {
  SearchOptions search;            // eps is ignored; without a width each search uses c * eps / 2
  double relative_gap = 1e-3;      // stop when (eps_hi - eps_lo) <= relative_gap * eps_hi
  int max_searches = 40;
};

struct BestFitResult {
  bool bracketed = false;          // eps_lo proven infeasible and eps_hi verified feasible
  bool closed = false;             // ... and within options.relative_gap of each other
  double eps_lo = 0;               // the largest eps proven INFEASIBLE (0 if none was)
  double eps_hi = 0;               // the smallest eps at which a representative verified
  SearchResult at_hi;              // the search at eps_hi
  int searches = 0;
  std::string message;             // why it stopped, for people
};

// Starts from the instance's eps (else a thousandth of the largest time difference), grows it
// until a representative verifies (coarse boxes suffice for that; each verified representative is
// then refined for its largest residual, refine_max_residual, which is eps_hi), shrinks it until a
// search proves infeasibility, then bisects geometrically, with boxes finer than the distance to
// eps_hi. options.search.max_seconds bounds the whole bracketing (a bisecting search may use half
// of what is left); a stopped search ends it where it is, with the bracket proven so far.
BestFitResult fit_eps(const Instance& instance, const BestFitOptions& options);

}  // namespace tdoa
