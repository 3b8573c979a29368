// Far-field self-calibration by factorization (Kuang, Ask, Burgess & Astrom, "Understanding TOA
// and TDOA network calibration using far field approximation as initial estimate").
//
// When the receivers span a region small against their distance to the sources, the distance
// travelled by signal j to receiver i is D_ij = z_i . n_j + C_j: receiver positions z_i, unit
// directions of propagation n_j (from source j towards the receivers) and one offset C_j per
// signal. Removing the offsets leaves a matrix of rank dim = Z N, factored by an SVD up to a
// linear map A, which the constraints |n_j| = 1 fix up to a rotation and a mirror (B = A^T A
// solves n~_j^T B n~_j = 1, linear in B). Minimal: dim + 1 receivers and dim (dim + 1) / 2
// signals (4 and 6 in 3-D, 3 and 3 in the plane). docs/FARFIELD.md has the details.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace tdoa {

// What the factorization found. Every failure is reported by name; none returns a guess.
enum class FarFieldStatus {
  kSolved,               // full rank, B positive definite: one solution (exact in the minimal case)
  kFittedMetric,         // overdetermined, B not positive definite: A fitted by least squares
                         // to |A n~_j| = 1 instead; one solution, to be refined
  kRankDeficient,        // the data have rank below dim: receivers or directions span fewer
                         // dimensions; what can still be recovered is in the report
  kDirectionsOnCone,     // the directions lie on a common quadric cone n^T Omega n = 0, so B is
                         // not unique (report.cone holds Omega)
  kNotPositiveDefinite,  // B is unique but not positive definite and the data admit no fit:
                         // no real far-field solution (noise, or sources too close)
  kInconsistentSignal,   // full rank, but a signal's offset-free distances are all equal, which
                         // no unit direction explains
  kTooFewData,           // full rank with fewer than dim (dim + 1) / 2 signals (B not
                         // determined), or fewer than 2 receivers or 1 signal. Fewer than dim + 1
                         // receivers (or dim signals) cannot have full rank: kRankDeficient
  kInvalidInput,         // not finite, or invalid options
};

// "SOLVED", "FITTED_METRIC", "RANK_DEFICIENT", "DIRECTIONS_ON_CONE", "NOT_POSITIVE_DEFINITE",
// "INCONSISTENT_SIGNAL", "TOO_FEW_DATA", "INVALID_INPUT": the status strings of result files.
const char* to_string(FarFieldStatus status);

// How the unknown offsets C_j are removed before factoring.
enum class FarFieldReduction {
  kFirstReceiver,  // the paper's Lemma 1: subtract receiver 1's row (z_1 = 0, C_j = D_1j)
  kCentroid,       // subtract each column's mean: the least-squares optimum over the offsets,
                   // which weights every receiver alike (receiver 1's noise is not doubled)
};

struct FarFieldOptions {
  int dim = 3;                                   // 2 or 3
  FarFieldReduction reduction = FarFieldReduction::kCentroid;
  // The rank is the number of singular values above rank_tolerance * the largest. Raise it for
  // noisy data to have near-planar layouts reported as such.
  double rank_tolerance = 1e-9;
  // The constraints on B are taken as singular (directions on a cone) when the smallest
  // singular value of their matrix is below cone_tolerance * the largest.
  double cone_tolerance = 1e-9;
  // Overdetermined data with B not positive definite: fit A to the constraints (from A = I and
  // from the nearest positive definite B) instead of failing.
  bool fit_metric_when_indefinite = true;

  std::string validate() const;                  // empty when valid, else the reason
};

// One reconstruction, in the frame of receiver 1 (z_1 = 0). The frame is fixed up to a rotation
// and a mirror; to_gauge_frame-style axes are applied by far_field_calibration.
struct FarFieldSolution {
  Eigen::MatrixXd positions;   // dim x n receiver positions
  Eigen::MatrixXd directions;  // dim x m unit directions of propagation
  Eigen::VectorXd offsets;     // m: least-squares C_j given positions and directions
  double rms_residual = 0;     // of D_ij - z_i . n_j - C_j, in the units of D
  double max_residual = 0;
  // Empty for full reconstructions; for rank-deficient data it says what this solution assumes
  // and which coordinates are not determined.
  std::string assumption;
};

struct FarFieldReport {
  FarFieldStatus status = FarFieldStatus::kInvalidInput;
  std::string message;                     // one line for people: what happened, or why not
  int rank = 0;                            // numerical rank of the reduced matrix
  Eigen::VectorXd singular_values;         // of the reduced matrix, largest first
  bool minimal = false;                    // exactly the minimal number of receivers and signals
  // The factorization before the metric upgrade, with `rank` rows: every solution is
  // n_j = A n~_j, z_i = A^-T z~_i for some A (so z_i . n_j = z~_i . n~_j); for rank-deficient
  // data these are the families the solutions' notes describe.
  Eigen::MatrixXd factored_directions;     // rank x m
  Eigen::MatrixXd factored_positions;      // rank x n, receiver 1 at the origin
  double cone_margin = 0;                  // smallest / largest singular value of B's constraints
  Eigen::MatrixXd cone;                    // kDirectionsOnCone: Omega in the frame of
                                           // factored_directions (n~_j^T Omega n~_j = 0)
  std::vector<FarFieldSolution> solutions; // best first; empty on failure

  bool ok() const { return status == FarFieldStatus::kSolved || status == FarFieldStatus::kFittedMetric; }
};

// Factors D (n receivers x m signals, distances: speed times arrival time) into positions,
// directions and offsets. Algorithm 1 of the paper in the minimal case; in the overdetermined
// case the best rank-dim approximation, least-squares B, renormalized directions and
// least-squares positions. Rank-deficient data are analysed as in section 2.2 of the paper.
// Never throws for bad data: the status says what went wrong.
FarFieldReport solve_far_field(const Eigen::MatrixXd& distances, const FarFieldOptions& options = {});

// Offsets (column means of D - Z^T N) and residuals of a solution whose positions and
// directions are set: what every solver and refinement calls last.
void update_offsets_and_residuals(const Eigen::MatrixXd& distances, FarFieldSolution* solution);

}  // namespace tdoa
