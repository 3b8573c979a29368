// solve_far_field: Algorithm 1 of Kuang et al., its overdetermined extension (section 2.3) and
// the analysis of rank-deficient data (section 2.2).
#include "far_field/metric.h"

#include <tdoa/far_field.h>

#include <Eigen/Dense>

#include <cmath>
#include <optional>
#include <string>

namespace tdoa {

const char* to_string(FarFieldStatus status) {
  switch (status) {
    case FarFieldStatus::kSolved: return "SOLVED";
    case FarFieldStatus::kFittedMetric: return "FITTED_METRIC";
    case FarFieldStatus::kRankDeficient: return "RANK_DEFICIENT";
    case FarFieldStatus::kDirectionsOnCone: return "DIRECTIONS_ON_CONE";
    case FarFieldStatus::kNotPositiveDefinite: return "NOT_POSITIVE_DEFINITE";
    case FarFieldStatus::kInconsistentSignal: return "INCONSISTENT_SIGNAL";
    case FarFieldStatus::kTooFewData: return "TOO_FEW_DATA";
    case FarFieldStatus::kInvalidInput: return "INVALID_INPUT";
  }
  return "?";
}

std::string FarFieldOptions::validate() const {
  if (dim != 2 && dim != 3) return "dim must be 2 or 3";
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return "rank_tolerance must be in (0, 1)";
  if (!(cone_tolerance > 0 && cone_tolerance < 1)) return "cone_tolerance must be in (0, 1)";
  return "";
}

void update_offsets_and_residuals(const Eigen::MatrixXd& distances, FarFieldSolution* solution) {
  const Eigen::MatrixXd r = distances - solution->positions.transpose() * solution->directions;
  solution->offsets = r.colwise().mean().transpose();
  const Eigen::MatrixXd residual = r.rowwise() - solution->offsets.transpose();
  solution->rms_residual = std::sqrt(residual.squaredNorm() / static_cast<double>(residual.size()));
  solution->max_residual = residual.cwiseAbs().maxCoeff();
}

namespace {

using far_field::symmetric_size;

// Below this relative singular value (of the data, or of the constraints on B) a solution is
// reported with a warning that it is poorly determined.
constexpr double kFragile = 1e-6;

std::string count_text(Eigen::Index count, const char* what) {
  return std::to_string(count) + " " + what + (count == 1 ? "" : "s");
}

// The data with the offsets removed, and how its rows map back to receivers.
struct Reduced {
  Eigen::MatrixXd data;  // rows: receivers 2..n (first receiver) or 1..n (centroid)
  bool first_receiver = false;
};

Reduced reduce(const Eigen::MatrixXd& distances, FarFieldReduction reduction) {
  Reduced reduced;
  reduced.first_receiver = reduction == FarFieldReduction::kFirstReceiver;
  if (reduced.first_receiver) {
    reduced.data = distances.bottomRows(distances.rows() - 1).rowwise() - distances.row(0);
  } else {
    reduced.data = distances.rowwise() - distances.colwise().mean();
  }
  return reduced;
}

// Positions (dim x n, z_1 = 0) from the least-squares fit of the reduced data given directions
// that span `span` of the dim coordinates (the rest of each position is left at zero).
Eigen::MatrixXd positions_given_directions(const Reduced& reduced, const Eigen::MatrixXd& directions) {
  const Eigen::Index dim = directions.rows();
  // reduced ~ Z N with Z (rows x dim): solve N^T Z^T = reduced^T column by column.
  const Eigen::MatrixXd z = directions.transpose().colPivHouseholderQr().solve(reduced.data.transpose());
  Eigen::MatrixXd positions(dim, reduced.data.rows() + (reduced.first_receiver ? 1 : 0));
  if (reduced.first_receiver) {
    positions.col(0).setZero();
    positions.rightCols(z.cols()) = z;
  } else {
    positions = z.colwise() - z.col(0);
  }
  return positions;
}

// The directions of a metric factor A: columns of A N~, made unit length (a zero column, which
// no unit direction explains, stays zero).
Eigen::MatrixXd unit_directions(const Eigen::MatrixXd& factor, const Eigen::MatrixXd& scaled) {
  Eigen::MatrixXd directions = factor * scaled;
  for (Eigen::Index j = 0; j < directions.cols(); ++j) {
    const double norm = directions.col(j).norm();
    if (norm > 0) directions.col(j) /= norm;
  }
  return directions;
}

// The factored directions N~: the rows of V_r^T, scaled to mean column length 1. Any linear
// image of the true directions would do; the orthonormal rows keep the constraints on B as well
// conditioned as the directions themselves allow (S V^T would square the data's condition).
struct Factored {
  Eigen::MatrixXd directions;  // r x m
  Eigen::MatrixXd positions;   // r x n, receiver 1 at the origin: reduced ~ Z~^T N~
};

Factored factor_data(const Reduced& reduced, const Eigen::JacobiSVD<Eigen::MatrixXd>& svd, int rank) {
  Factored f;
  f.directions = svd.matrixV().leftCols(rank).transpose();
  const double mean_length = f.directions.colwise().norm().mean();
  f.directions /= mean_length;
  const Eigen::MatrixXd z =
      (svd.matrixU().leftCols(rank) * svd.singularValues().head(rank).asDiagonal() * mean_length).transpose();
  f.positions.resize(rank, reduced.data.rows() + (reduced.first_receiver ? 1 : 0));
  if (reduced.first_receiver) {
    f.positions.col(0).setZero();
    f.positions.rightCols(z.cols()) = z;
  } else {
    f.positions = z.colwise() - Eigen::VectorXd(z.col(0));
  }
  return f;
}

Eigen::MatrixXd embed(const Eigen::MatrixXd& points, int dim) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(dim, points.cols());
  out.topRows(points.rows()) = points;
  return out;
}

// Rank r < dim (section 2.2). Either the directions span only r dimensions, and the metric of
// those r coordinates is found as in the full case (the receivers' remaining coordinates are
// then unobservable); or the receivers span only r dimensions, and their coordinates are known up
// to an r x r linear map A restricted by |A n~_j| <= 1, each direction's remaining component
// following up to its sign.
void analyse_rank_deficient(const Eigen::MatrixXd& distances, const Reduced& reduced,
                            const Eigen::JacobiSVD<Eigen::MatrixXd>& svd, const FarFieldOptions& options,
                            FarFieldReport* report) {
  const int dim = options.dim, rank = report->rank;
  const char* space = rank == 1 ? "line" : "plane";
  report->status = FarFieldStatus::kRankDeficient;
  report->message = "the data have rank " + std::to_string(rank) + " < " + std::to_string(dim) +
                    ": the receivers or the directions lie on a common " + space;
  if (rank == 0) {
    report->message = "the data have rank 0: all receivers coincide or the signals carry no geometry";
    return;
  }
  const Factored factored = factor_data(reduced, svd, rank);
  report->factored_directions = factored.directions;
  report->factored_positions = factored.positions;
  const Eigen::MatrixXd& scaled = factored.directions;
  const Eigen::Index m = distances.cols();

  std::optional<FarFieldSolution> directions_in_space;
  bool directions_consistent = false;
  if (m >= symmetric_size(rank)) {
    const far_field::MetricEstimate metric = far_field::estimate_metric(scaled, options.cone_tolerance);
    const std::optional<Eigen::MatrixXd> factor =
        metric.unique ? far_field::factor_metric(metric.metric) : std::nullopt;
    if (factor) {
      FarFieldSolution s;
      s.directions = embed(unit_directions(*factor, scaled), dim);
      s.positions = embed(positions_given_directions(reduced, s.directions.topRows(rank)), dim);
      update_offsets_and_residuals(distances, &s);
      s.assumption = std::string("the directions lie on a common ") + space + " (the first " +
                     std::to_string(rank) + " axes): the receivers' coordinates there are determined up to a "
                     "rotation; their other coordinates are not observable (shown as 0)";
      // With more signals than the metric's unknowns, unit length is a test of the assumption;
      // with exactly as many it always passes.
      directions_consistent = metric.max_constraint_error <= 1e-6;
      if (!directions_consistent) {
        s.assumption += "; but the directions cannot all have unit length (error up to " +
                        std::to_string(metric.max_constraint_error) + ")";
      } else if (m == symmetric_size(rank)) {
        s.assumption += "; with exactly " + std::to_string(m) + " signals the data cannot tell this reading "
                        "from the other one";
      }
      directions_in_space = std::move(s);
    }
  }

  // The receivers span r dimensions: A = a I with the largest a allowed is one member of the
  // family, on its boundary.
  FarFieldSolution receivers_in_space;
  const double a = 1.0 / scaled.colwise().norm().maxCoeff();
  receivers_in_space.directions = Eigen::MatrixXd::Zero(dim, distances.cols());
  receivers_in_space.directions.topRows(rank) = a * scaled;
  for (Eigen::Index j = 0; j < distances.cols(); ++j) {
    const double in_space = receivers_in_space.directions.col(j).head(rank).squaredNorm();
    receivers_in_space.directions(rank, j) = std::sqrt(std::max(0.0, 1.0 - in_space));
  }
  receivers_in_space.positions =
      embed(positions_given_directions(reduced, receivers_in_space.directions.topRows(rank)), dim);
  update_offsets_and_residuals(distances, &receivers_in_space);
  receivers_in_space.assumption =
      std::string("the receivers lie on a common ") + space + " (the first " + std::to_string(rank) +
      " axes): their coordinates there are determined only up to a linear map A with |A n~_j| <= 1 for "
      "every signal (n~_j the factored directions); shown for A = a I with the largest such a" +
      (rank == 1 ? " (a = 1/l, l = max_j |n~_j|)" : "") + "; the directions' components off the " + space +
      " follow up to their signs (shown >= 0)";
  if (directions_in_space && directions_consistent && m == symmetric_size(rank)) {
    receivers_in_space.assumption += "; with exactly " + std::to_string(m) +
                                     " signals the data cannot tell this reading from the other one";
  }

  if (directions_consistent) report->solutions.push_back(*directions_in_space);
  report->solutions.push_back(std::move(receivers_in_space));
  if (directions_in_space && !directions_consistent) report->solutions.push_back(*directions_in_space);
  report->message += "; " + count_text(static_cast<Eigen::Index>(report->solutions.size()), "partial reconstruction");
}

}  // namespace

FarFieldReport solve_far_field(const Eigen::MatrixXd& distances, const FarFieldOptions& options) {
  FarFieldReport report;
  if (const std::string error = options.validate(); !error.empty()) {
    report.message = "invalid options: " + error;
    return report;
  }
  if (!distances.allFinite()) {
    report.message = "the distances must be finite (far-field factorization needs every receiver to hear every signal)";
    return report;
  }
  const int dim = options.dim;
  const Eigen::Index n = distances.rows(), m = distances.cols();
  const Eigen::Index need_receivers = dim + 1, need_signals = symmetric_size(dim);
  report.minimal = n == need_receivers && m == need_signals;
  if (n < 2 || m < 1) {
    report.status = FarFieldStatus::kTooFewData;
    report.message = "need at least " + count_text(need_receivers, "receiver") + " and " +
                     count_text(need_signals, "signal") + " in " + std::to_string(dim) + "-D, got " +
                     std::to_string(n) + " and " + std::to_string(m);
    return report;
  }

  const Reduced reduced = reduce(distances, options.reduction);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(reduced.data, Eigen::ComputeThinU | Eigen::ComputeThinV);
  report.singular_values = svd.singularValues();
  const double largest = report.singular_values.size() > 0 ? report.singular_values(0) : 0.0;
  for (Eigen::Index k = 0; k < report.singular_values.size() && k < dim; ++k) {
    if (largest > 0 && report.singular_values(k) > options.rank_tolerance * largest) ++report.rank;
  }

  if (report.rank < dim) {
    analyse_rank_deficient(distances, reduced, svd, options, &report);
    if (n < need_receivers) {
      report.message += " (with " + count_text(n, "receiver") + " the rank cannot exceed " + std::to_string(n - 1) + ")";
    }
    if (m < dim) {
      report.message += " (with " + count_text(m, "signal") + " the rank cannot exceed " + std::to_string(m) + ")";
    }
    return report;
  }
  if (m < need_signals) {
    report.status = FarFieldStatus::kTooFewData;
    report.message = "the metric has " + std::to_string(need_signals) + " unknowns but there " +
                     (m == 1 ? "is " : "are ") + count_text(m, "signal") + ": need at least " +
                     std::to_string(need_signals);
    return report;
  }

  const Factored factored = factor_data(reduced, svd, dim);
  report.factored_directions = factored.directions;
  report.factored_positions = factored.positions;
  const Eigen::MatrixXd& scaled = factored.directions;
  const Eigen::VectorXd lengths = scaled.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < m; ++j) {
    if (lengths(j) <= 1e-12 * lengths.maxCoeff()) {
      report.status = FarFieldStatus::kInconsistentSignal;
      report.message = "signal " + std::to_string(j + 1) + " has the same offset-free distance to every receiver, "
                       "which no unit direction explains while the receivers span " + std::to_string(dim) + "-D";
      return report;
    }
  }
  const far_field::MetricEstimate metric = far_field::estimate_metric(scaled, options.cone_tolerance);
  report.cone_margin = metric.relative_singular;
  if (!metric.unique) {
    report.status = FarFieldStatus::kDirectionsOnCone;
    report.cone = metric.cone;
    report.message = std::string("the directions lie on a common ") +
                     (dim == 2 ? "pair of lines" : "quadric cone") + " n^T Omega n = 0 (relative singular value " +
                     std::to_string(metric.relative_singular) + "), so the metric is not unique";
    return report;
  }
  std::optional<Eigen::MatrixXd> factor = far_field::factor_metric(metric.metric);
  report.status = FarFieldStatus::kSolved;
  report.message = report.minimal ? "minimal case solved" : "solved";
  if (!factor) {
    if (report.minimal || !options.fit_metric_when_indefinite) {
      report.status = FarFieldStatus::kNotPositiveDefinite;
      report.message = "B is not positive definite: no real far-field solution explains the data "
                       "(noise, or sources too close for the far-field model)";
      return report;
    }
    factor = far_field::fit_metric_factor(scaled, metric.metric);
    report.status = FarFieldStatus::kFittedMetric;
    report.message = "B is not positive definite: A fitted to |A n~_j| = 1 by least squares";
  }
  // Near the degenerate cases the answer is fragile: say so.
  const double rank_margin = report.singular_values(dim - 1) / largest;
  if (rank_margin < kFragile) {
    report.message += "; nearly rank deficient (singular value " + std::to_string(dim) + " is " +
                      std::to_string(rank_margin) + " of the largest): positions poorly determined";
  }
  if (metric.relative_singular < kFragile) {
    report.message += "; directions nearly on a cone (relative singular value " +
                      std::to_string(metric.relative_singular) + "): positions poorly determined";
  }
  // The far-field model has rank dim; much more than rounding beyond it means a higher
  // dimension, or sources too close for the model.
  if (report.singular_values.size() > dim && report.singular_values(dim) > 1e-2 * largest) {
    report.message += "; but singular value " + std::to_string(dim + 1) + " is " +
                      std::to_string(report.singular_values(dim) / largest) +
                      " of the largest: sources too close for the far-field model" +
                      (dim == 2 ? ", or receivers or sources not in a plane (is the instance 3-D?)" : "");
  }
  FarFieldSolution solution;
  solution.directions = unit_directions(*factor, scaled);
  solution.positions = positions_given_directions(reduced, solution.directions);
  update_offsets_and_residuals(distances, &solution);
  report.solutions.push_back(std::move(solution));
  return report;
}

}  // namespace tdoa
