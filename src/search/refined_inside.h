// Where a refined configuration may stay (the one condition shared by the search's
// representatives and eps auto's minimax tightening), and the verdict on a reported one.
#pragma once

#include <tdoa/configuration.h>
#include <tdoa/result.h>
#include <tdoa/search.h>
#include <tdoa/verify.h>

#include <Eigen/Core>

#include <limits>
#include <string>

namespace tdoa::search {

// Whether every two receivers and every source and receiver of c lie within `diameter`, give or
// take the width on either end: what the searches assume of a scene with a diameter (sources are
// not bounded against each other by the receiver search, so neither are they here).
inline bool within_diameter(const Configuration& c, double diameter, double width) {
  if (!(diameter < std::numeric_limits<double>::infinity())) return true;
  const double reach = diameter * (1 + 1e-9) + 2 * width;
  for (Eigen::Index i = 0; i < c.receivers.cols(); ++i) {
    const auto too_far = [&](const Eigen::MatrixXd& points) {
      return points.size() > 0 && ((points.colwise() - c.receivers.col(i)).colwise().norm().array() > reach).any();
    };
    if (too_far(c.receivers) || too_far(c.sources)) return false;
  }
  return true;
}

// Whether every two receivers of c lie within `aperture`, give or take the width on either end.
inline bool within_aperture(const Configuration& c, double aperture, double width) {
  if (!(aperture < std::numeric_limits<double>::infinity())) return true;
  const double reach = aperture * (1 + 1e-9) + 2 * width;
  for (Eigen::Index i = 0; i < c.receivers.cols(); ++i) {
    if (((c.receivers.colwise() - c.receivers.col(i)).colwise().norm().array() > reach).any()) return false;
  }
  return true;
}

// The diameter the search assumed, or infinity.
inline double scene_diameter(const SearchResult& result) {
  return result.diameter.value_or(std::numeric_limits<double>::infinity());
}

// The aperture the search used, or infinity.
inline double receiver_aperture(const SearchResult& result) {
  return result.aperture_used ? *result.aperture : std::numeric_limits<double>::infinity();
}

// Whether search coordinates x lie in `region` (within the search's width), every source within
// the search's extent of c's first receiver (the one the search put at the origin) and, given a
// diameter, every receiver and source within it of every receiver (within_diameter), and given
// an aperture, every two receivers within it: refinement can otherwise push a source out towards
// infinity, or beyond the diameter from another receiver, where the search never looked (a
// configuration out there, even one that explains the data, is not one the search's clusters
// speak for).
inline bool refined_inside(const Eigen::VectorXd& x, const Configuration& c, const Box& region,
                           const SearchResult& result) {
  const double width = result.width;
  const bool sources_inside =
      c.sources.size() == 0 ||
      (c.sources.colwise() - c.receivers.col(0)).colwise().norm().maxCoeff() <= result.extent * (1 + 1e-9) + width;
  return x.allFinite() && sources_inside && ((x - region.lower).array() >= -width).all() &&
         ((region.upper - x).array() >= -width).all() && within_diameter(c, scene_diameter(result), width) &&
         within_aperture(c, receiver_aperture(result), width);
}

inline constexpr const char* kBeyondDiameterNote =
    "explains the data at eps, but a source or receiver lies farther than the diameter from a receiver, which the search ruled out";
inline constexpr const char* kBeyondApertureNote =
    "explains the data at eps, but two receivers lie farther apart than the aperture, which the search ruled out";

// Checks a solution against the exact inequalities at the search's eps: verified only if it
// passes and, where the search had a diameter or an aperture, lies within them (else noted).
// Every verdict on a reported configuration goes through here, also after it is moved back to
// the instance's receiver order or emission times.
inline void judge_solution(const Instance& instance, const SearchResult& result, Solution* solution) {
  const VerifyReport report = verify_configuration(instance, solution->configuration, result.eps);
  solution->max_residual = report.max_residual;
  solution->verified = report.pass;
  const auto reject = [solution](const char* why) {
    solution->verified = false;
    if (solution->note.find(why) == std::string::npos) {
      solution->note += (solution->note.empty() ? "" : "; ") + std::string(why);
    }
  };
  if (report.pass && !within_diameter(solution->configuration, scene_diameter(result), result.width)) {
    reject(kBeyondDiameterNote);
  }
  if (report.pass && !within_aperture(solution->configuration, receiver_aperture(result), result.width)) {
    reject(kBeyondApertureNote);
  }
}

}  // namespace tdoa::search
