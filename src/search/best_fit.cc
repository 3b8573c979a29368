#include <tdoa/best_fit.h>
#include "search/receiver_order.h"
#include "search/refined_inside.h"
#include <tdoa/refine.h>
#include <tdoa/verify.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <cmath>
#include <limits>

namespace tdoa {
namespace {

std::string figure(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

// The smallest max residual among verified representatives, or +infinity if none verified.
// A stopped search's verified best configuration so far counts too: it explains the data all the
// same.
double verified_residual(const SearchResult& result) {
  double best = std::numeric_limits<double>::infinity();
  for (const SearchCluster& cluster : result.clusters) {
    if (cluster.representative.verified) best = std::min(best, cluster.representative.max_residual);
  }
  if (result.best_so_far && result.best_so_far->verified) best = std::min(best, result.best_so_far->max_residual);
  return best;
}

// The eps at which a configuration verifies is its max residual, so each verified representative
// is refined for its largest residual (least squares, which made it, leaves a larger one); kept
// where it stays in its cluster's hull (within the width) and its sources within the extent.
void tighten_representatives(const Instance& instance, SearchResult* result) {
  for (SearchCluster& cluster : result->clusters) {
    Solution& representative = cluster.representative;
    if (!representative.verified) continue;
    Configuration tight = representative.configuration;
    refine_max_residual(instance, &tight);
    tight = to_gauge_frame(tight);
    // The extent is measured from the receiver the search put at the origin.
    if (!search::refined_inside(search_variables_of(instance, *result, tight),
                                search::receivers_in_order(tight, result->receiver_order), cluster.hull,
                                *result)) {
      continue;
    }
    const VerifyReport report = verify_configuration(instance, tight, result->eps);
    if (report.pass && report.max_residual < representative.max_residual) {
      representative.configuration = tight;
      representative.max_residual = report.max_residual;
    }
  }
}

}  // namespace

BestFitResult fit_eps(const Instance& instance, const BestFitOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();
  BestFitResult fit;
  SearchOptions search = options.search;
  // Start at the instance's eps (the user's knowledge of the noise), else at a thousandth of the
  // largest time difference.
  double spread = 0;
  for (int j = 0; j < instance.num_signals(); ++j) {
    for (int i = 0; i < instance.num_receivers(); ++i) {
      if (instance.heard(i, j) && instance.heard(0, j)) spread = std::max(spread, std::abs(instance.times(i, j) - instance.times(0, j)));
    }
  }
  double start = instance.eps.value_or(0.0) > 0 ? *instance.eps : 1e-3 * spread;
  if (!(start > 0)) start = 1e-9;
  const std::optional<double> fixed_width = options.search.width;
  const double c = instance.speed_per_time_unit();
  const double extent = options.search.extent.value_or(
      instance.extent.value_or(options.search.diameter.value_or(instance.diameter.value_or(0.0))));
  // max_seconds bounds the whole bracketing; a search may use `share` of what is left.
  const double budget = options.search.max_seconds;
  auto left = [&] { return budget - std::chrono::duration<double>(Clock::now() - started).count(); };
  // A search at `eps` with boxes of radius `width` (0: the default for the way up).
  auto run = [&](double eps, double width, double share) {
    search.eps = eps;
    search.width = width > 0 ? width : fixed_width ? *fixed_width
                                     : extent > 0  ? std::max(c * eps, 5e-4 * extent)
                                                   : std::max(0.5 * c * eps, 1e-12);
    search.max_seconds = std::max(share * left(), 1e-3);
    ++fit.searches;
    SearchResult result = certified_search(instance, search);
    tighten_representatives(instance, &result);
    return result;
  };
  auto stopped = [&](double eps) {
    fit.message = "a search at eps " + figure(eps) + " was stopped by a limit";
  };

  // Upward until feasible and verified: a verified representative needs no fine boxes.
  double eps = start;
  SearchResult result = run(eps, 0, 1);
  while (verified_residual(result) > eps) {
    if (result.status == SearchStatus::kIncomplete) {
      stopped(eps);
      return fit;
    }
    // A coarse search cannot prove infeasibility any less soundly than a fine one.
    if (result.status == SearchStatus::kInfeasible) fit.eps_lo = std::max(fit.eps_lo, eps);
    if (fit.searches >= options.max_searches) {
      fit.message = "no verified solution within the search budget";
      return fit;
    }
    eps *= 4;
    result = run(eps, 0, 1);
  }
  // A verified representative explains the data at its own max residual: that is eps_hi.
  fit.eps_hi = verified_residual(result);
  fit.at_hi = std::move(result);

  // Downward: probes below eps_hi, each either proven infeasible (eps_lo rises) or explained by a
  // verified representative (eps_hi falls). Proving infeasibility at eps needs boxes narrower
  // than its distance to the optimum, which eps_hi bounds: at most a quarter of c (eps_hi - eps),
  // and of half c eps; finer than the user's width if need be (a proof at any width is a proof).
  // Where a search neither excludes nor verifies, it is tried once more with boxes 16 times finer.
  // Proofs get costlier towards the optimum, so a bisecting probe may use half the time left, and
  // one that a limit stops becomes a ceiling below which the next probes bisect.
  auto width_for = [&](double probe) {
    double width = std::min(0.5 * c * probe, 0.25 * c * (fit.eps_hi - probe));
    if (fixed_width) width = std::min(width, *fixed_width);
    return std::max(width, 1e-12 * std::max(extent, 1.0));
  };
  double ceiling = fit.eps_hi;  // probes at or above it were stopped by a limit (or eps_hi)
  enum class Probe { kDecided, kStopped, kUndecided };
  search.narrowing = NarrowingPersistence::kPersistent;  // the probes below eps_hi are expected to be infeasible
  auto probe_at = [&](double probe, double share) {
    double width = width_for(probe);
    for (int attempt = 0; attempt < 2; ++attempt, width /= 16) {
      SearchResult low = run(probe, width, share);
      if (low.status == SearchStatus::kInfeasible) {
        fit.eps_lo = std::max(fit.eps_lo, probe);
        return Probe::kDecided;
      }
      if (verified_residual(low) <= probe) {  // stopped or not, a verified configuration is a bound
        if (verified_residual(low) < fit.eps_hi) {
          fit.eps_hi = verified_residual(low);
          fit.at_hi = std::move(low);
        }
        ceiling = std::min(ceiling, fit.eps_hi);
        return Probe::kDecided;
      }
      if (low.status == SearchStatus::kIncomplete) {
        stopped(probe);
        ceiling = std::min(ceiling, probe);
        return Probe::kStopped;
      }
      if (fit.searches >= options.max_searches) break;
    }
    // Not excluded, not verified: neither bound moves by a proof. Stop honestly.
    fit.message = "at eps " + figure(probe) + " the search neither excluded nor verified a solution";
    return Probe::kUndecided;
  };
  auto time_left = [&] { return !std::isfinite(budget) || left() > 0.01 * budget; };
  double probe = fit.eps_lo > 0 ? fit.eps_lo : fit.eps_hi / 4;
  // The first proof far below the optimum costs about as much as the search that verified
  // (most of it is the tree above the cells the bands can prune), so it may use all the time left.
  while (fit.eps_lo == 0 && fit.searches < options.max_searches && time_left()) {
    if (probe_at(probe, 1) != Probe::kDecided) return fit;
    probe /= 4;
    if (probe < 1e-300) break;
  }
  // Geometric bisection of [eps_lo, ceiling], the ceiling being eps_hi unless a probe was stopped.
  // Every probe narrows its small cells persistently: just below eps* the receivers' conditions
  // together empty cells that no signal alone excludes (band_contractor.h), and a cell one round
  // cannot empty is often emptied a few bisections later.
  while (fit.eps_lo > 0 && ceiling - fit.eps_lo > options.relative_gap * ceiling &&
         fit.searches < options.max_searches && time_left()) {
    if (probe_at(std::sqrt(fit.eps_lo * ceiling), 0.5) == Probe::kUndecided) break;
  }
  fit.bracketed = fit.eps_lo > 0 && fit.eps_hi >= fit.eps_lo;
  const double gap = fit.eps_hi > 0 ? (fit.eps_hi - fit.eps_lo) / fit.eps_hi : 0;
  fit.closed = fit.bracketed && gap <= options.relative_gap;
  if (fit.closed) {
    fit.message = "bracketed to a relative gap of " + figure(gap);
  } else if (!fit.message.empty()) {
    if (fit.bracketed) fit.message = "bracketed to a relative gap of " + figure(gap) + " (" + fit.message + ")";
  } else {
    const std::string why = fit.searches >= options.max_searches
                                ? "the budget of " + std::to_string(options.max_searches) + " searches was spent"
                                : !time_left() ? "the time limit was reached" : "";
    fit.message = fit.bracketed ? "bracketed to a relative gap of " + figure(gap) : "no eps proven infeasible";
    if (!why.empty()) fit.message += " (" + why + ")";
  }
  return fit;
}

}  // namespace tdoa
