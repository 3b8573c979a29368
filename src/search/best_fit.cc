#include <tdoa/best_fit.h>

#include <algorithm>
#include <cmath>

namespace tdoa {
namespace {

// The smallest max residual among verified representatives, or +infinity if none verified.
double verified_residual(const SearchResult& result) {
  double best = std::numeric_limits<double>::infinity();
  for (const SearchCluster& cluster : result.clusters) {
    if (cluster.representative.verified) best = std::min(best, cluster.representative.max_residual);
  }
  return best;
}

}  // namespace

BestFitResult fit_eps(const Instance& instance, const BestFitOptions& options) {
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
  // A verified representative needs no fine boxes, so the way up uses coarse ones. Proving
  // infeasibility just below the optimum needs boxes narrower than the gap, so unless the caller
  // fixed a width, the way down uses half of c * eps.
  const bool fixed_width = options.search.width.has_value();
  const double c = instance.speed_per_time_unit();
  const double extent = options.search.extent.value_or(instance.extent.value_or(0.0));
  bool coarse = true;
  auto run = [&](double eps) {
    search.eps = eps;
    if (!fixed_width) {
      search.width = coarse && extent > 0 ? std::max(c * eps, 5e-4 * extent) : std::max(0.5 * c * eps, 1e-12);
    }
    ++fit.searches;
    return certified_search(instance, search);
  };

  // Upward until feasible and verified.
  double eps = start;
  SearchResult result = run(eps);
  while (verified_residual(result) > eps) {
    if (result.status == SearchStatus::kIncomplete) {
      fit.message = "a search at eps " + std::to_string(eps) + " was stopped by a limit";
      return fit;
    }
    // A coarse search cannot prove infeasibility any less soundly than a fine one.
    if (result.status == SearchStatus::kInfeasible) fit.eps_lo = std::max(fit.eps_lo, eps);
    if (fit.searches >= options.max_searches) {
      fit.message = "no verified solution within the search budget";
      return fit;
    }
    eps *= 4;
    result = run(eps);
  }
  // A verified representative explains the data at its own max residual: that is eps_hi.
  fit.eps_hi = verified_residual(result);
  fit.at_hi = std::move(result);
  coarse = false;

  // Downward until proven infeasible.
  double probe = fit.eps_lo > 0 ? fit.eps_lo : fit.eps_hi / 4;
  while (fit.eps_lo == 0 && fit.searches < options.max_searches) {
    SearchResult low = run(probe);
    if (low.status == SearchStatus::kInfeasible) {
      fit.eps_lo = probe;
    } else if (low.status == SearchStatus::kIncomplete) {
      fit.message = "a search at eps " + std::to_string(probe) + " was stopped by a limit";
      return fit;
    } else {
      if (verified_residual(low) < fit.eps_hi) {
        fit.eps_hi = verified_residual(low);
        fit.at_hi = std::move(low);
      }
      probe /= 4;
      if (probe < 1e-300) break;
    }
  }
  // Geometric bisection of [eps_lo, eps_hi].
  while (fit.eps_lo > 0 && fit.eps_hi - fit.eps_lo > options.relative_gap * fit.eps_hi &&
         fit.searches < options.max_searches) {
    const double middle = std::sqrt(fit.eps_lo * fit.eps_hi);
    SearchResult mid = run(middle);
    if (mid.status == SearchStatus::kInfeasible) {
      fit.eps_lo = middle;
    } else if (mid.status == SearchStatus::kIncomplete) {
      fit.message = "a search at eps " + std::to_string(middle) + " was stopped by a limit";
      break;
    } else if (verified_residual(mid) <= middle) {
      fit.eps_hi = verified_residual(mid);
      fit.at_hi = std::move(mid);
    } else {
      // Not excluded, not verified: neither bound moves by a proof. Stop honestly.
      fit.message = "at eps " + std::to_string(middle) + " the search neither excluded nor verified a solution";
      break;
    }
  }
  fit.bracketed = fit.eps_lo > 0 && fit.eps_hi >= fit.eps_lo;
  if (fit.message.empty()) {
    fit.message = fit.bracketed ? "bracketed to a relative gap of " +
                                      std::to_string((fit.eps_hi - fit.eps_lo) / fit.eps_hi)
                                : "no eps proven infeasible";
  }
  return fit;
}

}  // namespace tdoa
