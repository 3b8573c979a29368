#include "far_field/metric.h"

#include <tdoa/compare.h>
#include <tdoa/far_field_calibration.h>
#include <tdoa/refine.h>
#include <tdoa/verify.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace tdoa {

const char* to_string(FarFieldRefinement refinement) {
  switch (refinement) {
    case FarFieldRefinement::kNone: return "none";
    case FarFieldRefinement::kLevenbergMarquardt: return "lm";
    case FarFieldRefinement::kAlternating: return "alternating";
  }
  return "?";
}

std::optional<FarFieldRefinement> parse_far_field_refinement(const std::string& name) {
  for (const auto r : {FarFieldRefinement::kNone, FarFieldRefinement::kLevenbergMarquardt, FarFieldRefinement::kAlternating}) {
    if (name == to_string(r)) return r;
  }
  return std::nullopt;
}

namespace {

// The solution in the gauge frame of every result (tdoa/configuration.h), directions turned
// with the receivers, then checked against the far-field model.
Solution to_solution(const Instance& instance, const FarFieldSolution& s, double eps) {
  Configuration receivers_only;
  receivers_only.receivers = s.positions;
  receivers_only.sources.resize(s.positions.rows(), 0);
  const Configuration gauge = to_gauge_frame(receivers_only);
  const Eigen::MatrixXd rotation = best_rigid_transform(s.positions, gauge.receivers).rotation;

  Solution solution;
  solution.configuration = gauge;
  solution.far_field = FarFieldModel{rotation * s.directions, s.offsets};
  solution.note = s.assumption;
  const VerifyReport report = verify_far_field(instance, gauge.receivers, *solution.far_field, eps);
  solution.max_residual = report.max_residual;
  solution.verified = report.pass;
  return solution;
}

std::string refinement_text(FarFieldRefinement method, const FarFieldRefineSummary& summary) {
  std::ostringstream out;
  out.precision(3);
  out << "refined by " << (method == FarFieldRefinement::kAlternating ? "alternating optimization" : "Levenberg-Marquardt")
      << " in " << summary.iterations << " iteration" << (summary.iterations == 1 ? "" : "s")
      << (summary.converged ? "" : " (iteration limit reached)") << ", cost " << summary.initial_cost << " -> "
      << summary.final_cost;
  return out.str();
}

}  // namespace

Configuration near_field_start(const Instance& instance, const Solution& far_field_solution, double distance) {
  if (!far_field_solution.far_field) throw std::invalid_argument("near_field_start: not a far-field solution");
  if (!(distance > 0) || !std::isfinite(distance)) throw std::invalid_argument("near_field_start: distance must be positive");
  const FarFieldModel& model = *far_field_solution.far_field;
  const Eigen::MatrixXd& z = far_field_solution.configuration.receivers;
  const Eigen::VectorXd centre = z.rowwise().mean();
  const double c = instance.speed_per_time_unit();
  Configuration start;
  start.receivers = z;
  start.sources.resize(z.rows(), model.directions.cols());
  start.emission_times.resize(model.directions.cols());
  for (Eigen::Index j = 0; j < model.directions.cols(); ++j) {
    // |z - S_j| ~ R_j + (z - centre) . n_j, and c t = c u_j + |z - S_j| = z . n_j + C_j. With
    // known emission times (TOA, u_j = 0) that fixes R_j = C_j + centre . n_j; otherwise it
    // fixes only c u_j + R_j, and R_j = distance.
    const double implied = model.offsets(j) + centre.dot(model.directions.col(j));
    const double range = instance.mode == Mode::kToa && implied > 0 ? implied : distance;
    start.sources.col(j) = centre - range * model.directions.col(j);
    start.emission_times(j) = instance.mode == Mode::kToa ? 0.0 : (implied - range) / c;
  }
  return start;
}

FarFieldCalibration calibrate_far_field(const Instance& instance, const FarFieldCalibrationOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  if (!instance.times.allFinite()) {
    throw std::invalid_argument("far-field calibration needs every receiver to hear every signal");
  }
  if (const std::string error = options.refine.validate(); !error.empty()) throw std::invalid_argument(error);
  if (options.near_field_distance && !(*options.near_field_distance > 0)) {
    throw std::invalid_argument("the near-field distance must be positive");
  }
  FarFieldOptions factorization = options.factorization;
  factorization.dim = instance.dim;
  if (const std::string error = factorization.validate(); !error.empty()) throw std::invalid_argument(error);
  const double c = instance.speed_per_time_unit();
  const Eigen::MatrixXd distances = c * instance.times;
  const double eps = options.eps.value_or(instance.eps.value_or(0.0));

  FarFieldCalibration out;
  out.report = solve_far_field(distances, factorization);
  std::vector<FarFieldSolution> solutions = out.report.solutions;
  std::string message = out.report.message;
  if (out.report.ok() && options.refinement != FarFieldRefinement::kNone) {
    out.refinement = options.refinement == FarFieldRefinement::kAlternating
                         ? refine_far_field_alternating(distances, &solutions.front(), options.refine)
                         : refine_far_field_lm(distances, &solutions.front(), options.refine);
    message += "; " + refinement_text(options.refinement, *out.refinement);
    // A lower cost can come from flattening the directions towards a plane while the positions
    // stretch along its normal (large noise): the geometry is then worse, not better.
    const double before = far_field::inverse_condition(out.report.solutions.front().directions);
    const double after = far_field::inverse_condition(solutions.front().directions);
    if (after < 0.1 * before && after < 0.05) {
      message += "; but the refinement flattened the directions (smallest singular value " + std::to_string(after) +
                 " of the largest, " + std::to_string(before) + " before): positions along their normal are poorly "
                 "determined, compare with --refine none";
    }
  }

  Result& result = out.result;
  result.method = "farfield";
  result.status = to_string(out.report.status);
  result.dim = instance.dim;
  result.length_unit = instance.length_unit;
  result.time_unit = to_string(instance.time_unit);
  result.eps = eps;
  for (const FarFieldSolution& s : solutions) result.solutions.push_back(to_solution(instance, s, eps));

  if (options.near_field_distance && out.report.ok()) {
    Solution near;
    near.configuration = near_field_start(instance, result.solutions.front(), *options.near_field_distance);
    const RefineSummary summary = refine_configuration(instance, &near.configuration);
    near.configuration = to_gauge_frame(near.configuration);
    const VerifyReport report = verify_configuration(instance, near.configuration, eps);
    near.max_residual = report.max_residual;
    near.verified = report.pass;
    near.note = "near-field refinement started from the far-field solution, sources at distance " +
                std::to_string(*options.near_field_distance) + " (" + std::to_string(summary.iterations) +
                " iterations)";
    result.solutions.insert(result.solutions.begin(), std::move(near));
  }
  result.message = message;
  result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

}  // namespace tdoa
