// How a search result reads: a one-paragraph report and the result-file form.
#include <tdoa/search.h>

#include <cstdio>

namespace tdoa {
namespace {

std::string figure(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

}  // namespace

bool SearchResult::reordered() const {
  for (std::size_t k = 0; k < receiver_order.size(); ++k) {
    if (receiver_order[k] != static_cast<int>(k)) return true;
  }
  return false;
}

std::string SearchResult::brief_report() const {
  std::string report = std::string(to_string(status)) + ": " + message + "\n";
  report += "  side " + std::string(to_string(side)) + " (" + std::to_string(variables.size()) + " dimensions)";
  report += side_reason.empty() ? "\n" : ", chosen automatically: " + side_reason + "\n";
  if (reordered() && receiver_order.size() >= 3) {
    const auto label = [this](std::size_t k) { return std::to_string(receiver_order[k] + 1); };
    report += "  boxes in the gauge of receiver " + label(0) + " at the origin, " + label(1) + " on the x-axis, " +
              label(2) + " above it, the " + (extent_from_diameter ? "diameter as extent" : "default extent") +
              " from receiver " + label(0) +
              " (chosen for speed; --keep-order: 1, 2, 3); configurations with receiver 1 at the origin\n";
  }
  if (!narrowing_reason.empty()) {
    report += "  narrowing every small cell: " + narrowing_reason + " (--narrowing backing-off: only where it gains)\n";
  }
  report += "  " + std::to_string(clusters.size()) + " cluster(s), " + std::to_string(nodes) + " nodes in " +
            figure(seconds) + " s on " + std::to_string(threads) + " thread(s)\n";
  report += "  eps " + figure(eps) + ", extent " + figure(extent) +
            (extent_defaulted ? " (default: 4 x the largest time difference; set --diameter or --extent)"
             : extent_from_diameter ? " (the diameter)"
             : diameter             ? ", diameter " + figure(*diameter)
                                    : "") +
            (!aperture          ? ""
             : aperture_used    ? ", aperture " + figure(*aperture)
                                : ", aperture " + figure(*aperture) + " (not used: " + aperture_unused_reason + ")") +
            ", width " + figure(width) + "\n";
  if (uncertified > 0) {
    report += "  " + std::to_string(uncertified) +
              " cell test(s) looked empty in double precision but could not be certified; those cells were kept\n";
  }
  return report;
}

Result SearchResult::to_result(const Instance& instance) const {
  Result result;
  result.method = "search";
  result.status = to_string(status);
  result.message = message;
  result.dim = instance.dim;
  result.length_unit = instance.length_unit;
  result.time_unit = to_string(instance.time_unit);
  result.eps = eps;
  result.extent = extent;
  result.extent_receiver = receiver_order.empty() ? 1 : receiver_order[0] + 1;
  result.diameter = diameter;
  if (aperture_used) result.aperture = aperture;
  result.box_variables = variables;
  for (const SearchCluster& cluster : clusters) result.solutions.push_back(cluster.representative);
  if (best_so_far) result.solutions.push_back(*best_so_far);
  result.open = open;
  result.stats.nodes = nodes;
  result.stats.seconds = seconds;
  result.stats.threads = threads;
  if (narrowed) {
    result.stats.narrowing =
        to_string(narrowed_persistently ? NarrowingPersistence::kPersistent : NarrowingPersistence::kBackingOff);
  }
  return result;
}

}  // namespace tdoa
