// The search driver shared by both sides: resolves eps, extent and width, picks the side, runs the
// engine, then groups the solution boxes into clusters with a refined, verified representative
// each, and decides the status.
#include "search/clusters.h"
#include "search/engine.h"
#include "search/receiver_order.h"
#include "search/refined_inside.h"
#include "search/search_side.h"
#include "search/time_shift.h"

#include <tdoa/refine.h>
#include <tdoa/search.h>
#include <tdoa/verify.h>

#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <stdexcept>

namespace tdoa {
namespace {

using Clock = std::chrono::steady_clock;

std::string figure(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", value);
  return buffer;
}

int degrees_of_freedom(const Instance& instance) {
  int heard = 0;
  for (int j = 0; j < instance.num_signals(); ++j) heard += instance.num_heard(j);
  const int unknowns = 2 * instance.num_receivers() - 3 + instance.num_signals() * (instance.mode == Mode::kToa ? 2 : 3);
  return unknowns - heard;
}

int receiver_dims(const Instance& instance) { return 2 * instance.num_receivers() - 3; }
// 2m - 3 sender coordinates; TDOA adds the anchor receiver (2) and the emission times it missed.
int sender_dims(const Instance& instance) {
  if (instance.num_signals() < 3) return 0;
  return static_cast<int>(search::make_ring_sender_side(instance, 0, 1)->variables().size());
}

double default_extent(const Instance& instance) {
  // Receivers are at least |d_k - d_1| apart; four times the largest such gap is a stated guess.
  const double c = instance.speed_per_time_unit();
  double largest = 0;
  for (int j = 0; j < instance.num_signals(); ++j) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < instance.num_receivers(); ++i) {
      if (instance.heard(i, j)) lo = std::min(lo, instance.times(i, j)), hi = std::max(hi, instance.times(i, j));
    }
    if (hi >= lo) largest = std::max(largest, c * (hi - lo));
  }
  if (instance.mode == Mode::kToa) {  // times of flight are distances themselves
    for (int j = 0; j < instance.num_signals(); ++j) {
      for (int i = 0; i < instance.num_receivers(); ++i) {
        if (instance.heard(i, j)) largest = std::max(largest, c * std::abs(instance.times(i, j)) / 2);
      }
    }
  }
  return largest > 0 ? 4 * largest : 1.0;
}

// The side that searches `side` (not kAuto): TDOA receivers by bands, everything else by rings.
std::unique_ptr<search::Side> make_side(const Instance& instance, SearchSide side, double eps, double extent,
                                        const search::BandSideOptions& band = {}) {
  if (side == SearchSide::kSenders) {
    return search::make_ring_sender_side(instance, eps, extent, band.diameter, band.pair_bounds, band.aperture);
  }
  if (instance.mode == Mode::kToa) {
    return search::make_ring_receiver_side(instance, eps, extent, band.diameter, band.pair_bounds, band.aperture);
  }
  return search::make_band_receiver_side(instance, eps, extent, band);
}

// The extent the search uses, and whether it is about receiver 1 only (a given extent) or about
// every point (the diameter, or the default): only then may the gauge origin be another receiver.
struct ExtentChoice {
  double value = 0;
  bool about_receiver_1 = false, from_diameter = false, defaulted = false;
  double diameter = std::numeric_limits<double>::infinity();  // given or not, it bounds every distance
};

ExtentChoice choose_extent(const Instance& instance, const SearchOptions& options) {
  const std::optional<double> extent = options.extent ? options.extent : instance.extent;
  const std::optional<double> diameter = options.diameter ? options.diameter : instance.diameter;
  // A diameter D puts every point within D of every receiver, receiver 1 included; an extent
  // below it says more, but only about receiver 1.
  const double bound = diameter ? *diameter : std::numeric_limits<double>::infinity();
  if (extent && (!diameter || *extent < *diameter)) return {*extent, true, false, false, bound};
  if (diameter) return {*diameter, false, true, false, bound};
  return {default_extent(instance), false, false, true, bound};
}

// Whether the search reorders the receivers (receiver_order.h): the default strategy's TDOA
// receiver side, unless told not to, and only when the extent is about every point. The extent
// bounds distances from the receiver at the gauge origin, where the band test is tightest.
bool reorders(const Instance& instance, SearchSide side, const SearchOptions& options) {
  return options.reorder && options.strategy == SearchStrategy::kDefault && side == SearchSide::kReceivers &&
         instance.mode == Mode::kTdoa && !choose_extent(instance, options).about_receiver_1;
}

// Where NarrowingPersistence::kAuto persists: nearly exact data (c eps at most 1 / kWidthPerCEps
// of the width) that leave at least kPersistFromFreedom degrees of freedom, or are asked for a
// width of at most 1 / kExtentPerWidth of the extent. Measured on the paper's setup (n = 4, 2 threads,
// time persistent / backing off per instance, median; docs/SEARCH.md, "Narrowing"): at --width
// 1e-3 (1/2000 of the extent) exact m = 5 0.86 (100 instances), m = 6 0.97, m = 7 0.99, m = 8
// 1.03, m = 10 1.01, m = 20 1.10 (20 each); c eps = width / 50 (m = 5, five seeds) 0.24 to 1.6,
// width / 5 1.3 to 1.7, jittered m = 20 (c eps = width) 6; at width 5e-4 m = 10 1.01, m = 20 0.91,
// at 3e-4 0.85 and 0.88, at 2e-4 (the default, 1/10000) m = 7 to 50 0.69 to 0.94, at 1e-5 and
// 1e-7 m = 20 0.78 and 0.79 (10 or 8 instances each). Backing off narrows no cell at all once 16
// widths exceed 1/256 of the extent (widths above 1/4096 of it).
constexpr int kWidthPerCEps = 50;
constexpr int kPersistFromFreedom = -1;
constexpr int kExtentPerWidth = 5000;

// Resolves SearchOptions::narrowing into result->narrowed_persistently (and its reason, when
// chosen automatically). Only the default strategy's TDOA receiver side narrows.
void choose_narrowing(const Instance& instance, const SearchOptions& options, SearchResult* result) {
  const bool narrows = options.narrow && options.strategy == SearchStrategy::kDefault &&
                       result->side == SearchSide::kReceivers && instance.mode == Mode::kTdoa;
  if (!narrows) return;
  result->narrowed = true;
  if (options.narrowing != NarrowingPersistence::kAuto) {
    result->narrowed_persistently = options.narrowing == NarrowingPersistence::kPersistent;
    return;
  }
  const double c_eps = instance.speed_per_time_unit() * result->eps;
  if (!(kWidthPerCEps * c_eps <= result->width)) return;
  const std::string exact = "nearly exact data (c eps at most 1/" + std::to_string(kWidthPerCEps) + " of the width)";
  if (result->degrees_of_freedom >= kPersistFromFreedom) {
    result->narrowed_persistently = true;
    result->narrowing_reason = exact + " that leave " + std::to_string(result->degrees_of_freedom) + " degrees of freedom";
  } else if (kExtentPerWidth * result->width <= result->extent) {
    result->narrowed_persistently = true;
    result->narrowing_reason = exact + " at a width of at most 1/" + std::to_string(kExtentPerWidth) + " of the extent";
  }
}

// A cluster with its solution boxes.
struct Group {
  SearchCluster cluster;
  std::vector<Box> boxes;
  bool left = false;  // a re-search of it was stopped by a limit: it stays as it is
};

constexpr double kMinimaxReach = 2;
constexpr int kReseedRounds = 3;

// A configuration refined from the centre of `box` and checked against the exact inequalities.
// Refinement works in the receivers' gauge frame and may only move it within (a width around)
// `region`; otherwise the unrefined start is kept. A least-squares fit that misses eps is then
// refined for its largest residual: on noisy data it can leave the eps tube where a configuration
// inside it lies close by.
Solution represent(const Instance& instance, const search::Side& side, const Box& box, const Box& region,
                   const SearchResult& result) {
  const double diameter = search::scene_diameter(result);
  const auto within = [&](const Configuration& c) {
    return search::refined_inside(side.coordinates(c), c, region, result);
  };
  const Configuration start = to_gauge_frame(side.start(box));
  Configuration refined = start;
  // Sources stay within the extent, and within the diameter of every receiver, which is all the
  // search looked at (receiver 1 of the gauge frame is the one at its origin): a least-squares fit
  // on noisy data can push a poorly localized source out beyond them, and the fit would then be
  // dropped for the unrefined start.
  RefineOptions bounded;
  bounded.max_source_distance = result.extent;
  bounded.diameter = diameter;
  refine_configuration(instance, &refined, bounded);
  refined = to_gauge_frame(refined);  // refinement may mirror receiver 3 below the x-axis
  Solution solution;
  const bool refined_inside = within(refined);
  solution.configuration = refined_inside ? refined : start;
  VerifyReport report = verify_configuration(instance, solution.configuration, result.eps);
  // A source at a second, wrong fit leaves its signal's residuals far above the others' while the
  // receivers are nearly right (on exact data seed 25027 of the protocol's m = 25: one source 0.04
  // off, max residual 1.4e-5 s): re-fit such sources from starts over the extent, and refine again.
  for (int round = 0; round < kReseedRounds && !report.pass && refined_inside; ++round) {
    Configuration again = solution.configuration;
    if (!side.reseed(&again)) break;
    refine_configuration(instance, &again, bounded);
    again = to_gauge_frame(again);
    if (!within(again)) break;
    const VerifyReport better = verify_configuration(instance, again, result.eps);
    if (!(better.max_residual < report.max_residual)) break;
    solution.configuration = again, report = better;
  }
  // Only a fit that stayed inside and misses by a little: on jittered data least squares' max
  // residual was 1.4 to 1.6 times the minimax one; a cluster beside a solution, whose fit left
  // it, would only pay for a refinement that leaves it too.
  if (!report.pass && refined_inside && report.max_residual <= kMinimaxReach * result.eps) {
    Configuration tight = solution.configuration;
    MinimaxOptions tightening;
    tightening.max_source_distance = result.extent;
    tightening.diameter = diameter;
    refine_max_residual(instance, &tight, tightening);
    tight = to_gauge_frame(tight);
    if (within(tight)) {
      const VerifyReport tighter = verify_configuration(instance, tight, result.eps);
      if (tighter.max_residual < report.max_residual) solution.configuration = tight, report = tighter;
    }
  }
  search::judge_solution(instance, result, &solution);
  return solution;
}

// Which limit stopped a search, in the words of the options that set it.
std::string stop_cause_text(search::StopCause cause, const SearchOptions& options) {
  switch (cause) {
    case search::StopCause::kTime: return "stopped by the time limit (" + figure(options.max_seconds) + " s)";
    case search::StopCause::kNodes: return "stopped by the node limit (" + std::to_string(options.max_nodes) + " nodes)";
    case search::StopCause::kMemory:
      return "stopped by the memory limit (" + figure(static_cast<double>(options.max_memory) / (1024.0 * 1024.0)) +
             " MB)";
    case search::StopCause::kCancel: return "stopped on request (cancelled)";
    case search::StopCause::kNone: break;
  }
  return "stopped by a limit";
}

// How many boxes of a cluster its representative may be refined from, until one verifies.
constexpr std::size_t kClusterStarts = 8;
constexpr double kRefineGrace = 1.05;
constexpr double kLongestDeadline = 1e9;  // seconds

// What a representative that was not refined says of itself.
constexpr const char* kUnrefinedNote =
    "not refined: the search was stopped by a limit and had no time left; a quick fit from the cluster's central box";

// Clusters, largest first, each with a representative refined from its most central box (and up
// to kClusterStarts boxes until one verifies). `stopped_until`: the search was stopped by a limit,
// so one box per cluster, and past this time all but the largest get a quick start only.
std::vector<Group> make_clusters(const Instance& instance, const search::Side& side, std::vector<Box> leaves,
                                 const SearchResult& result,
                                 std::optional<Clock::time_point> stopped_until = std::nullopt) {
  const std::size_t max_starts = stopped_until ? 1 : kClusterStarts;
  std::vector<Group> clusters;
  // Boxes closer than the width are one cluster: narrowing (and, at a coarse width, a box that
  // cannot be excluded beside the solution) leaves gaps below the resolution asked for, and
  // solutions that close cannot be told apart at that width anyway.
  const std::vector<std::vector<int>> groups =
      search::connected_boxes(leaves, std::max(1e-9 * result.extent, result.width));
  for (const std::vector<int>& group : groups) {
    SearchCluster cluster;
    cluster.boxes = static_cast<std::int64_t>(group.size());
    cluster.hull = leaves[static_cast<std::size_t>(group[0])];
    for (const int index : group) {
      cluster.hull.lower = cluster.hull.lower.cwiseMin(leaves[static_cast<std::size_t>(index)].lower);
      cluster.hull.upper = cluster.hull.upper.cwiseMax(leaves[static_cast<std::size_t>(index)].upper);
    }
    // The most central box first; should its fit fail, boxes at evenly spaced ranks of the boxes'
    // distances from the hull's centre (least squares from one box can settle in a local minimum
    // with some sources on wrong fits, mostly where receivers lie close together).
    const Eigen::VectorXd centre = 0.5 * (cluster.hull.lower + cluster.hull.upper);
    std::vector<std::pair<double, int>> by_distance;
    by_distance.reserve(group.size());
    for (const int index : group) {
      const Box& box = leaves[static_cast<std::size_t>(index)];
      by_distance.emplace_back((0.5 * (box.lower + box.upper) - centre).squaredNorm(), index);
    }
    const auto central = std::min_element(by_distance.begin(), by_distance.end());
    const Box& central_box = leaves[static_cast<std::size_t>(central->second)];
    if (stopped_until && !clusters.empty() && Clock::now() >= *stopped_until) {
      // The quick start is checked like any representative: if it passes, it is verified.
      Solution& quick = cluster.representative;
      quick.configuration = to_gauge_frame(side.quick_start(central_box));
      quick.note = kUnrefinedNote;
      search::judge_solution(instance, result, &quick);
    } else {
      cluster.representative = represent(instance, side, central_box, cluster.hull, result);
      const std::size_t starts = std::min(by_distance.size(), max_starts);
      if (!cluster.representative.verified && starts > 1) std::sort(by_distance.begin(), by_distance.end());
      for (std::size_t k = 1; k < starts && !cluster.representative.verified; ++k) {
        const int index = by_distance[k * by_distance.size() / starts].second;
        Solution candidate = represent(instance, side, leaves[static_cast<std::size_t>(index)], cluster.hull, result);
        if (candidate.max_residual < cluster.representative.max_residual) cluster.representative = std::move(candidate);
      }
    }
    cluster.representative.box = cluster.hull;
    cluster.representative.box_count = cluster.boxes;
    Group entry{std::move(cluster), {}};
    entry.boxes.reserve(group.size());
    for (const int index : group) entry.boxes.push_back(std::move(leaves[static_cast<std::size_t>(index)]));
    clusters.push_back(std::move(entry));
  }
  return clusters;
}

// A stopped search whose clusters have no verified representative (or no clusters at all) still
// offers the best configuration it can: fits from the centres of the smallest open cells (those the
// search had split furthest), within the extent, kept if one beats every representative.
constexpr std::size_t kBestSoFarCells = 4;  // each fit costs up to ~10 ms at m = 20 (the start's grid)

std::optional<Solution> best_so_far(const Instance& instance, const search::Side& side, const SearchResult& result) {
  double bar = std::numeric_limits<double>::infinity();
  for (const SearchCluster& cluster : result.clusters) {
    if (cluster.representative.verified) return std::nullopt;
    bar = std::min(bar, cluster.representative.max_residual);
  }
  std::vector<std::size_t> order(result.open.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto radius = [&result](std::size_t k) {
    const Box& box = result.open[k];
    return box.lower.size() == 0 ? 0.0 : 0.5 * (box.upper - box.lower).maxCoeff();
  };
  const std::size_t tried = std::min(kBestSoFarCells, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(tried), order.end(),
                    [&](std::size_t a, std::size_t b) { return radius(a) < radius(b) || (radius(a) == radius(b) && a < b); });
  const Box whole = search::box_of(side.root());
  std::optional<Solution> best;
  for (std::size_t k = 0; k < tried; ++k) {
    const Box& cell = result.open[order[k]];
    Solution candidate = represent(instance, side, cell, whole, result);
    if (!(candidate.max_residual < bar)) continue;
    bar = candidate.max_residual;
    candidate.box = cell;
    best = std::move(candidate);
    if (best->verified) break;
  }
  if (best) {
    best->note = best->verified
                     ? "best so far: explains the data at eps (verified); found in an open cell of a stopped "
                       "search, so other solutions may remain in the open cells"
                     : "best so far: the closest fit in the open cells of a stopped search; not verified at eps";
  }
  return best;
}

// Re-searching clusters whose representative fails at eps (default strategy): at a coarse width a
// cluster can be made of boxes beside a solution, or near a configuration that only nearly
// explains the data, which no box of that width can exclude. Their boxes are searched again at
// widths kResolveFactor, kResolveFactor^2, ... times finer, with the same certified test: a
// cluster that leaves no box is excluded (proven), one whose boxes remain gets representatives
// from its finer boxes. A re-search stopped by a limit changes nothing (its coarse boxes still
// enclose everything). All re-searches together may use a quarter of the search's nodes (at least
// kResolveMinNodes); the smallest clusters go first, since a cluster of a few boxes beside a
// solution usually empties in a few hundred nodes, while paving a real solution more finely (whose
// representative failed for other reasons) can take the whole budget.
constexpr double kResolveFactor = 8;
constexpr int kResolveRounds = 2;
constexpr std::int64_t kResolveMinNodes = 20000;
constexpr std::int64_t kResolveShare = 4;  // budget: the search's nodes / kResolveShare

struct Resolution {
  int searched = 0, excluded = 0;  // clusters searched again (in any round), and those that left nothing
  int stopped = 0;                 // re-searches a limit stopped (their clusters stay as they were)
  double finest = 0;               // the finest width a re-search finished at
};

Resolution resolve_unverified(const Instance& instance, const search::Side& side, const SearchOptions& options,
                              Clock::time_point started, std::vector<Group>* groups, SearchResult* result) {
  Resolution done;
  std::int64_t budget = std::max(kResolveMinNodes, result->nodes / kResolveShare);
  for (int round = 1; round <= kResolveRounds; ++round) {
    const double width = result->width / std::pow(kResolveFactor, round);
    // Each cluster's outcome goes to its own slot, so the order of the result does not depend on
    // the order of the re-searches: smallest clusters first (groups are ordered largest first).
    std::vector<std::vector<Group>> slots(groups->size());
    bool searched = false;
    for (std::size_t k = groups->size(); k-- > 0;) {
      Group& group = (*groups)[k];
      if (group.left || group.cluster.representative.verified || budget <= 0) {
        slots[k].push_back(std::move(group));
        continue;
      }
      std::vector<search::Cell> roots;
      for (const Box& box : group.boxes) {
        search::Cell cell = side.root();
        cell.lo.assign(box.lower.data(), box.lower.data() + box.lower.size());
        cell.hi.assign(box.upper.data(), box.upper.data() + box.upper.size());
        roots.push_back(std::move(cell));
      }
      SearchOptions limited = options;
      limited.max_nodes = budget;
      if (options.progress) {  // the count goes on from the nodes searched so far
        const std::int64_t before = result->nodes;
        limited.progress = [&options, before](SearchProgress p) {
          p.nodes += before;
          options.progress(p);
        };
      }
      const search::Exploration fine = search::explore(
          roots, [&side] { return side.make_test(); }, limited, width, result->threads, started);
      budget -= fine.nodes;
      result->nodes += fine.nodes;
      result->uncertified += fine.uncertified;
      ++done.searched;
      searched = true;
      if (fine.stopped) {
        ++done.stopped;
        group.left = true;
        slots[k].push_back(std::move(group));
        continue;
      }
      done.finest = width;
      slots[k] = make_clusters(instance, side, std::move(fine.leaves), *result);
      if (slots[k].empty()) ++done.excluded;
    }
    groups->clear();
    for (std::vector<Group>& slot : slots) {
      for (Group& group : slot) groups->push_back(std::move(group));
    }
    std::stable_sort(groups->begin(), groups->end(),
                     [](const Group& a, const Group& b) { return a.cluster.boxes > b.cluster.boxes; });
    if (!searched) break;
  }
  return done;
}

SearchResult run_search(const Instance& given, const SearchOptions& options) {
  if (const std::string error = options.validate(given); !error.empty()) {
    throw std::invalid_argument("search: " + error);
  }
  const Clock::time_point started = Clock::now();
  SearchResult result;
  result.side = options.side;
  if (result.side == SearchSide::kAuto) {
    const SideChoice choice = choose_side(given);
    result.side = choice.side;
    result.side_reason = choice.reason;
  }
  // The search sees the receivers in the order it fixes the gauge on (receiver_order.h), and each
  // signal's times relative to its first arrival (time_shift.h).
  std::vector<int> order(static_cast<std::size_t>(given.num_receivers()));
  std::iota(order.begin(), order.end(), 0);
  if (reorders(given, result.side, options)) order = search::choose_receiver_order(given);
  result.receiver_order = order;
  const bool reordered = result.reordered();
  const Instance ordered = reordered ? search::with_receivers_in_order(given, order) : Instance{};
  const Instance& original = reordered ? ordered : given;
  const search::TimeShift shift = search::shift_arrival_times(original);
  const Instance& instance = shift.instance;
  result.eps = options.eps ? *options.eps : *instance.eps;
  const double c = instance.speed_per_time_unit();
  const ExtentChoice extent = choose_extent(instance, options);
  result.extent = extent.value;
  result.extent_defaulted = extent.defaulted;
  result.extent_from_diameter = extent.from_diameter;
  if (extent.diameter < std::numeric_limits<double>::infinity()) result.diameter = extent.diameter;
  result.width = options.width ? *options.width : std::max(c * result.eps, 1e-4 * result.extent);
  result.degrees_of_freedom = degrees_of_freedom(instance);
  choose_narrowing(instance, options, &result);
  result.threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();

  // The paper's Algorithm 1 knows no diameter, aperture or pair bounds (its node counts are
  // theirs); leaving them out only keeps more, so its claim holds all the same. On the TOA sender
  // side the receivers are tested one by one, so an aperture (about pairs of them) has no hold.
  const bool by_default = options.strategy == SearchStrategy::kDefault;
  result.aperture = options.aperture ? options.aperture : instance.aperture;
  result.aperture_used = result.aperture && by_default &&
                         !(result.side == SearchSide::kSenders && instance.mode == Mode::kToa);
  if (result.aperture && !result.aperture_used) {
    result.aperture_unused_reason = !by_default ? "the paper strategy knows none"
                                                : "the TOA sender side tests each receiver on its own";
  }
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const std::unique_ptr<search::Side> side =
      make_side(instance, result.side, result.eps, result.extent,
                {result.narrowed, result.narrowed_persistently, by_default && options.smear,
                 by_default && options.pair_bounds, by_default ? extent.diameter : kNone,
                 result.aperture_used ? *result.aperture : kNone});
  result.variables = reordered ? search::ordered_variable_names(order) : side->variables();

  search::Exploration exploration = search::explore(
      side->root(), [&side] { return side->make_test(); }, options, result.width, result.threads, started);
  result.nodes = exploration.nodes;
  result.uncertified = exploration.uncertified;
  result.max_open = exploration.max_open;
  result.open = std::move(exploration.open);
  // A stopped search has used its time: one start per cluster, and past a twentieth of its time
  // limit beyond that limit, quick starts for all but the largest cluster (at 10 ms each on
  // jittered m = 40, a hundred clusters' fits took 1 s beyond a limit of 2 s).
  std::optional<Clock::time_point> stopped_until;
  if (exploration.stopped) {
    stopped_until = options.max_seconds < kLongestDeadline  // a clock's range is finite
                        ? started + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(options.max_seconds * kRefineGrace))
                        : Clock::time_point::max();
  }
  std::vector<Group> groups = make_clusters(instance, *side, std::move(exploration.leaves), result, stopped_until);
  Resolution resolution;
  if (!exploration.stopped && options.strategy == SearchStrategy::kDefault && options.resolve) {
    resolution = resolve_unverified(instance, *side, options, started, &groups, &result);
  }
  for (Group& group : groups) {
    if (options.keep_boxes) {
      group.cluster.representative.boxes = group.boxes;
      result.boxes.insert(result.boxes.end(), group.boxes.begin(), group.boxes.end());
    }
    result.clusters.push_back(std::move(group.cluster));
  }

  if (exploration.stopped) {
    result.best_so_far = best_so_far(instance, *side, result);
    result.status = SearchStatus::kIncomplete;
    result.message = stop_cause_text(exploration.cause, options) + ": " + std::to_string(result.open.size()) +
                     " cells still open";
  } else if (result.clusters.empty()) {
    result.status = SearchStatus::kInfeasible;
    result.message = std::string("proven: no configuration within the extent") +
                     (result.diameter ? " and diameter" : "") +
                     (result.aperture_used ? " with receivers within the aperture" : "") +
                     " explains the data at this eps";
  } else if (result.clusters.size() == 1 && result.degrees_of_freedom <= 0) {
    result.status = SearchStatus::kUnique;
    result.message = "one cluster";
  } else {
    result.status = SearchStatus::kAmbiguous;
    result.message = std::to_string(result.clusters.size()) + " cluster(s)";
    if (result.degrees_of_freedom > 0) {
      result.message += "; under-determined: " + std::to_string(result.degrees_of_freedom) +
                        " more unknowns than heard entries, so solutions form a continuum";
    }
  }
  if (resolution.searched > 0) {
    result.message += "; " + std::to_string(resolution.searched) + " unverified cluster(s) searched again";
    if (resolution.finest > 0) result.message += " down to width " + figure(resolution.finest);
    result.message += ", " + std::to_string(resolution.excluded) + " excluded";
    if (resolution.stopped > 0) {
      result.message += ", " + std::to_string(resolution.stopped) + " left as they were (the re-search's node or time limit)";
    }
  }
  search::unshift_result(original, shift, side->emission_coordinates(), &result);
  search::restore_receiver_order(given, &result);
  int unverified = 0;
  for (const SearchCluster& cluster : result.clusters) unverified += cluster.representative.verified ? 0 : 1;
  if (result.best_so_far) {
    result.message += std::string("; best configuration so far ") +
                      (result.best_so_far->verified ? "verified" : "NOT verified") + ", max residual " +
                      figure(result.best_so_far->max_residual);
  }
  if (unverified > 0) {
    result.message += "; " + std::to_string(unverified) + " representative(s) not verified at eps (a smaller "
                      "width may exclude them)";
  }
  int unrefined = 0;
  for (const SearchCluster& cluster : result.clusters) unrefined += cluster.representative.note.starts_with(kUnrefinedNote) ? 1 : 0;
  if (unrefined > 0) {
    result.message += "; " + std::to_string(unrefined) + " representative(s) not refined (no time left after the stop)";
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

// Mean over tested points of (entries seen - unknowns of the point): how over-determined the
// side's per-point tests are. Receiver side: per signal, heard - 3 (source and time; - 2 for TOA);
// sender side: per receiver, heard - 2.
double test_margin(const Instance& instance, SearchSide side) {
  const int n = instance.num_receivers(), m = instance.num_signals();
  double sum = 0;
  if (side == SearchSide::kReceivers) {
    for (int j = 0; j < m; ++j) sum += instance.num_heard(j) - (instance.mode == Mode::kToa ? 2 : 3);
    return m > 0 ? sum / m : 0;
  }
  for (int i = 0; i < n; ++i) {
    int heard = 0;
    for (int j = 0; j < m; ++j) heard += instance.heard(i, j) ? 1 : 0;
    sum += heard - 2;
  }
  return n > 0 ? sum / n : 0;
}

}  // namespace

Eigen::VectorXd search_coordinates(const Eigen::MatrixXd& receivers) {
  const int n = static_cast<int>(receivers.cols());
  Eigen::VectorXd x(std::max(0, 2 * n - 3));
  if (n >= 2) x(0) = receivers(0, 1);
  for (int i = 2; i < n; ++i) {
    x(2 * i - 3) = receivers(0, i);
    x(2 * i - 2) = receivers(1, i);
  }
  return x;
}

Eigen::VectorXd search_variables_of(const Instance& instance, const SearchResult& result,
                                    const Configuration& configuration) {
  const std::vector<int>& order = result.receiver_order;
  if (!result.reordered()) {
    return make_side(instance, result.side, 0, 1)->coordinates(configuration);  // coordinates need no eps or extent
  }
  return make_side(search::with_receivers_in_order(instance, order), result.side, 0, 1)
      ->coordinates(search::receivers_in_order(configuration, order));
}

const char* to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::kUnique: return "UNIQUE";
    case SearchStatus::kAmbiguous: return "AMBIGUOUS";
    case SearchStatus::kInfeasible: return "INFEASIBLE";
    case SearchStatus::kIncomplete: return "INCOMPLETE";
  }
  return "?";
}

const char* to_string(NarrowingPersistence persistence) {
  switch (persistence) {
    case NarrowingPersistence::kAuto: return "auto";
    case NarrowingPersistence::kPersistent: return "persistent";
    case NarrowingPersistence::kBackingOff: return "backing-off";
  }
  return "?";
}

const char* to_string(SearchSide side) {
  switch (side) {
    case SearchSide::kAuto: return "auto";
    case SearchSide::kReceivers: return "receivers";
    case SearchSide::kSenders: return "senders";
  }
  return "?";
}

SideChoice choose_side(const Instance& instance) {
  const int r = receiver_dims(instance), s = sender_dims(instance);
  SideChoice choice;
  if (instance.num_signals() < 3) choice.side = SearchSide::kReceivers;
  else if (instance.num_receivers() < 3) choice.side = SearchSide::kSenders;
  else if (r != s) choice.side = r < s ? SearchSide::kReceivers : SearchSide::kSenders;
  else {
    choice.side = test_margin(instance, SearchSide::kSenders) > test_margin(instance, SearchSide::kReceivers)
                      ? SearchSide::kSenders
                      : SearchSide::kReceivers;
  }
  int missing = 0;
  for (int j = 0; j < instance.num_signals(); ++j) missing += instance.num_receivers() - instance.num_heard(j);
  choice.reason = "receivers would search " + std::to_string(r) +
                  " dimensions (2n-3), senders " + std::to_string(s) +
                  (instance.mode == Mode::kTdoa ? " (2m-3, and 2 for the receiver that bounds the emission times)"
                                                : " (2m-3)");
  if (r == s) {
    choice.reason += "; a tie, so the side whose tests see more entries per unknown (receivers " +
                     figure(test_margin(instance, SearchSide::kReceivers)) + ", senders " +
                     figure(test_margin(instance, SearchSide::kSenders)) + ")";
  }
  if (missing > 0) choice.reason += "; " + std::to_string(missing) + " entries missing";
  return choice;
}

std::string SearchOptions::validate(const Instance& instance) const {
  if (instance.dim != 2) return "the search works in the plane (dim 2); this instance has dim 3";
  const SearchSide chosen = side == SearchSide::kAuto ? choose_side(instance).side : side;
  if (chosen == SearchSide::kReceivers && instance.num_receivers() < 3) return "the receiver side needs at least 3 receivers";
  if (chosen == SearchSide::kSenders && instance.num_signals() < 3) return "the sender side needs at least 3 signals";
  if (!eps && !instance.eps) return "no eps: give --eps or '# eps:' in the instance";
  const double e = eps ? *eps : *instance.eps;
  if (!(e >= 0) || !std::isfinite(e)) return "eps must be finite and not negative";
  if (extent && !(*extent > 0 && std::isfinite(*extent))) return "extent must be positive";
  if (diameter && !(*diameter > 0 && std::isfinite(*diameter))) return "diameter must be positive";
  if (aperture && !(*aperture > 0 && std::isfinite(*aperture))) return "aperture must be positive";
  if (width && !(*width > 0 && std::isfinite(*width))) return "width must be positive";
  if (threads < 0) return "threads must not be negative";
  if (!(max_seconds > 0)) return "max_seconds must be positive";
  if (max_nodes < 0 || max_memory <= 0) return "limits must be positive";
  return "";
}

SearchResult certified_search(const Instance& instance, const SearchOptions& options) { return run_search(instance, options); }

SearchResult search_receivers(const Instance& instance, const SearchOptions& options) {
  SearchOptions fixed = options;
  fixed.side = SearchSide::kReceivers;
  return run_search(instance, fixed);
}

SearchResult search_senders(const Instance& instance, const SearchOptions& options) {
  SearchOptions fixed = options;
  fixed.side = SearchSide::kSenders;
  return run_search(instance, fixed);
}

}  // namespace tdoa
