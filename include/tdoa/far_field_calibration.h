// Far-field calibration of an instance: the factorization of tdoa/far_field.h on the distances
// c t_ij, an optional refinement, and the answer in the common result schema (docs/RESULT.md),
// verified against the far-field model. What `tdoa farfield` runs.
#pragma once

#include <tdoa/far_field.h>
#include <tdoa/far_field_refine.h>
#include <tdoa/instance.h>
#include <tdoa/result.h>

#include <optional>
#include <string>

namespace tdoa {

enum class FarFieldRefinement { kNone, kLevenbergMarquardt, kAlternating };

const char* to_string(FarFieldRefinement refinement);  // "none", "lm", "alternating"
std::optional<FarFieldRefinement> parse_far_field_refinement(const std::string& name);

struct FarFieldCalibrationOptions {
  FarFieldOptions factorization;  // its dim is taken from the instance
  FarFieldRefinement refinement = FarFieldRefinement::kLevenbergMarquardt;
  FarFieldRefineOptions refine;
  std::optional<double> eps;      // tolerance of the verification (default: the instance's eps)
  // Also start the near-field refinement (tdoa/refine.h) from the far-field solution, with each
  // source placed this far from the receivers' centroid against its direction (in TOA mode at
  // the distance its offset implies), and report that configuration first.
  std::optional<double> near_field_distance;
};

struct FarFieldCalibration {
  Result result;                                 // method "farfield", status to_string(report.status)
  FarFieldReport report;                         // the factorization's own report
  std::optional<FarFieldRefineSummary> refinement;
};

// Throws std::invalid_argument when an entry is missing (the factorization needs them all; the
// readers can check this at read time: InstanceRequirements) or the options are invalid. Bad
// data give a status (report.status), not an exception.
FarFieldCalibration calibrate_far_field(const Instance& instance, const FarFieldCalibrationOptions& options = {});

// The near-field configuration that a far-field solution suggests: source j against direction n_j
// from the receivers' centroid, at `distance` and with the emission time that keeps C_j (TDOA),
// or, with known emission times (TOA), at the distance C_j implies.
Configuration near_field_start(const Instance& instance, const Solution& far_field_solution, double distance);

}  // namespace tdoa
