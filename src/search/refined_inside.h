// Where a refined configuration may stay: the one condition shared by the search's
// representatives and eps auto's minimax tightening.
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/result.h>

#include <Eigen/Core>

namespace tdoa::search {

// Whether search coordinates x lie in `region` (within `width`) and every source within the
// extent of c's first receiver (the one the search put at the origin): refinement can otherwise
// push a source out towards infinity, where the search never looked.
inline bool refined_inside(const Eigen::VectorXd& x, const Configuration& c, const Box& region, double extent,
                           double width) {
  const bool sources_inside =
      c.sources.size() == 0 ||
      (c.sources.colwise() - c.receivers.col(0)).colwise().norm().maxCoeff() <= extent * (1 + 1e-9) + width;
  return x.allFinite() && sources_inside && ((x - region.lower).array() >= -width).all() &&
         ((region.upper - x).array() >= -width).all();
}

}  // namespace tdoa::search
