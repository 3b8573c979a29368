// The certified search in the plane (Schindelhauer & Wendeberg, made rigorous): a branch-and-bound
// that discards a box only when interval arithmetic proves that nothing in it explains the data
// within eps. What survives encloses every configuration within the extent (and the diameter, if
// one is given) that explains them.
// Two sides share one engine: the receiver side searches receiver coordinates and tests each
// signal; the sender side searches sender coordinates (and, for TDOA, emission times) and tests
// each receiver (docs/SEARCH.md, docs/SENDERS.md).
#pragma once

#include <tdoa/instance.h>
#include <tdoa/result.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace tdoa {

enum class SearchStrategy {
  // Depth-first, bisecting the widest coordinate, reusing each signal's last feasible direction.
  kDefault,
  // Schindelhauer & Wendeberg's Algorithm 1: breadth-first, all 2^(2n-3) children per cell, the
  // cell's half-diagonal as its tolerance (plus eps, so that noisy data stay sound).
  kPaper,
};

enum class SearchSide {
  kAuto,       // the side with fewer search dimensions (see choose_side)
  kReceivers,  // search receiver coordinates (2n - 3); TDOA: bands per signal, TOA: rings
  kSenders,    // search sender coordinates (2m - 3) and, for TDOA, emission times (m more)
};
const char* to_string(SearchSide side);

enum class SearchStatus {
  kUnique,      // finished; what survived is one cluster and the data determine the receivers
  kAmbiguous,   // finished; several clusters, or the data leave degrees of freedom
  kInfeasible,  // finished; proven that nothing within the extent (and diameter) explains the data at eps
  kIncomplete,  // a time, node or memory limit, or a cancel request, stopped the search
};
const char* to_string(SearchStatus status);

// How the default strategy's narrowing (TDOA receiver side, SearchOptions::narrow) treats small
// cells. Persisting pays on nearly exact data where the receivers are barely determined: there
// the cells that no signal alone can empty pave a region far wider than the solutions, and only
// the narrowing shrinks it (the paper's protocol at m = 5: a median 1.16 times less time per
// instance, distinct solutions told apart, and at most 19 clusters left by a stopped search where
// backing off left up to 380); and on nearly exact data at fine widths, where cells near a
// solution collapse to it (m = 7 to 50 at the default width: 1.06 to 1.45 times less time in
// median; docs/SEARCH.md, "Narrowing"). On noisy data the cells that hold solutions cannot be
// narrowed, and persisting there costs 4 to 8 times the time.
enum class NarrowingPersistence {
  // kPersistent where c eps is at most a fiftieth of the width and either the data leave at least
  // -1 degrees of freedom (SearchResult::degrees_of_freedom; n = 4 with m <= 6, n = 5 with m <= 4,
  // n = 6 with m = 3) or the width is at most 1/5000 of the extent (the default width is 1/10000),
  // else kBackingOff.
  kAuto,
  // Narrow every cell below 1/256 of the extent, down to the width, whatever its ancestors gained.
  kPersistent,
  // Narrow cells only while they are at least 16 widths wide, and leave a cell's subtree
  // unnarrowed until it is 16 times smaller where a round gains nothing.
  kBackingOff,
};
const char* to_string(NarrowingPersistence persistence);

// Called from the search thread that happens to report, at most every progress_interval s.
struct SearchProgress {
  std::int64_t nodes = 0;
  std::int64_t solution_boxes = 0;
  double seconds = 0;
  double smallest_width = 0;  // the narrowest box examined so far (L-infinity radius)
  std::int64_t open_cells = 0;  // cells to test: made and not yet tested (breadth-first: the level's)
};

struct SearchOptions {
  std::optional<double> eps;     // time units; default: the instance's eps (one is required)
  // Sources and receivers lie within this distance of receiver 1. Default: the instance's, else
  // the diameter, else 4 x the largest time difference (times c); those two are measured from the
  // receiver at the gauge origin.
  std::optional<double> extent;
  // Every two points (receivers, sources) lie within this distance of each other. Default: the
  // instance's. A diameter no larger than the extent replaces it and, being about every point,
  // lets the search reorder the receivers.
  std::optional<double> diameter;
  // Every two receivers lie within this distance of each other (an array's size; nothing about
  // the sources). Default: the instance's. Used by the default strategy on the receiver side and
  // on the TDOA sender side (every receiver within it of the anchor), not by the paper's strategy
  // nor on the TOA sender side, whose receivers are tested one by one.
  std::optional<double> aperture;
  std::optional<double> width;   // target box radius; default c * eps, not below 1e-4 x extent
  int threads = 0;               // 0: all cores
  SearchStrategy strategy = SearchStrategy::kDefault;
  SearchSide side = SearchSide::kAuto;   // certified_search() only; search_receivers/senders fix it
  // Default strategy, TDOA receiver side: narrow cells by certified interval Newton steps before
  // splitting them (off: bisection alone, to measure what narrowing gains).
  bool narrow = true;
  // With `narrow`: whether every small cell is narrowed, down to the width (see
  // NarrowingPersistence). Backing off saves time where solutions pave a region of their own; in
  // a search expected to prove infeasibility just below the optimal eps (the probes of fit_eps,
  // which persist), the cells one round cannot empty are emptied a few bisections later.
  NarrowingPersistence narrowing = NarrowingPersistence::kAuto;
  // Default strategy, TDOA receiver side: bisect the coordinate along which the signals'
  // conditions on the receivers vary most over the cell (smear), among those at least a quarter
  // as wide as the widest (off: always the widest).
  bool smear = true;
  // Default strategy: discard a cell where two searched points' boxes are certainly closer than
  // some entries' range difference between them allows (on the ring sides, TOA and TDOA senders,
  // also farther apart than two ranges to one free point allow), before any signal's test
  // (certified; the tests imply it, so it saves time and decides nothing new; off to measure it).
  bool pair_bounds = true;
  // Default strategy: search the boxes of clusters whose representative fails at eps again at 8
  // and 64 times finer widths (within a quarter of the search's nodes), so that clusters only a
  // coarse width left standing are excluded. Off: clusters as the search at `width` leaves them.
  bool resolve = true;
  // Default strategy, TDOA receiver side, extent from the diameter or the default: fix the gauge
  // on the receivers choose_receiver_order picks (a receiver of the closest pair at the origin)
  // rather than on receivers 1, 2, 3; the extent is then measured from that receiver. An extent
  // smaller than the diameter (or without one), the paper's strategy, or off: the instance's order.
  bool reorder = true;
  double max_seconds = std::numeric_limits<double>::infinity();
  std::int64_t max_nodes = 0;            // 0: no limit
  std::int64_t max_memory = 4LL << 30;   // bytes for boxes kept (solutions and open cells)
  bool keep_boxes = false;               // return every solution box, not only cluster hulls
  const std::atomic<bool>* cancel = nullptr;  // set to true to stop (Ctrl-C)
  std::function<void(const SearchProgress&)> progress;
  double progress_interval = 0.5;

  // Empty if the options suit the instance, else the reason.
  std::string validate(const Instance& instance) const;
};

// One connected group of solution boxes: one distinct solution (or a continuum of them).
struct SearchCluster {
  Box hull;                    // smallest box holding all of the cluster's boxes (variables)
  std::int64_t boxes = 0;
  Solution representative;     // refined from a box centre, then checked by verify
};

struct SearchResult {
  SearchStatus status = SearchStatus::kIncomplete;
  std::string message;
  SearchSide side = SearchSide::kReceivers;  // the side that was searched
  std::string side_reason;                   // why, when it was chosen automatically
  std::vector<std::string> variables;        // names of the box coordinates, in order
  // The gauge the boxes are in: receiver_order[0] (0-based) at the origin, [1] on the positive
  // x-axis, [2] above it; 0, 1, 2, ... unless the search reordered (SearchOptions::reorder), and
  // the extent is measured from receiver_order[0]. Configurations are always reported in the
  // instance's own gauge (receiver 1 at the origin).
  std::vector<int> receiver_order;
  bool reordered() const;  // receiver_order is not 0, 1, 2, ...
  double eps = 0, extent = 0, width = 0;     // what the search used
  bool extent_defaulted = false;
  bool extent_from_diameter = false;         // the extent is the diameter (about every point)
  std::optional<double> diameter;            // every two points within it, if one was used
  std::optional<double> aperture;            // every two receivers within it, if one was given
  bool aperture_used = false;                // whether this search used it (SearchOptions::aperture)
  std::string aperture_unused_reason;        // given but not used: why
  int degrees_of_freedom = 0;                // unknowns - heard entries (> 0: under-determined)
  // Whether cells were narrowed (SearchOptions::narrow, for the sides that narrow), and whether
  // persistently (SearchOptions::narrowing); with kAuto, `narrowing_reason` says why it persisted.
  bool narrowed = false;
  bool narrowed_persistently = false;
  std::string narrowing_reason;
  std::vector<SearchCluster> clusters;       // largest first
  std::vector<Box> boxes;                    // with keep_boxes: every solution box, cluster by cluster
  std::vector<Box> open;                     // INCOMPLETE: cells not yet decided
  // INCOMPLETE, when no cluster's representative verifies: a configuration fitted in one of the
  // smallest open cells that beats every representative (its box is that cell); its note says
  // whether it explains the data at eps. Not a cluster: other solutions may lie in open cells.
  std::optional<Solution> best_so_far;
  std::int64_t nodes = 0;
  std::int64_t uncertified = 0;              // double said empty, intervals could not confirm: kept (per test; the
                                             // count can vary with the order a thread tests signals in)
  std::int64_t max_open = 0;                 // most cells created and not yet decided at one time
  double seconds = 0;
  int threads = 1;

  std::string brief_report() const;
  Result to_result(const Instance& instance) const;  // the result-file form
};

// The search variables (x2, x3, y3, x4, y4, ...) of planar receivers given in the gauge frame
// (see to_gauge_frame): the coordinates of result boxes searched in the instance's receiver order
// (search_variables_of covers any order).
Eigen::VectorXd search_coordinates(const Eigen::MatrixXd& receivers);

// The coordinates `result`'s boxes are in (its side and receiver order) of a configuration given
// in any frame, in the order of SearchResult::variables: to check whether a known configuration
// lies in a box.
Eigen::VectorXd search_variables_of(const Instance& instance, const SearchResult& result,
                                    const Configuration& configuration);

// Which side auto picks: the one with fewer search dimensions (receivers 2n - 3; senders 2m - 3,
// plus for TDOA the 2 coordinates of the receiver whose arrival times bound the emission times);
// on a tie the side whose per-point tests see more entries per unknown (missing entries weaken
// them). `reason` says so in one line, without naming the side chosen (that is `side`).
struct SideChoice {
  SearchSide side = SearchSide::kReceivers;
  std::string reason;
};
SideChoice choose_side(const Instance& instance);

// All throw std::invalid_argument if options.validate(instance) is not empty. certified_search() searches
// options.side (auto: choose_side); the others fix the side. Configurations are reported in the
// receivers' gauge frame whatever the side; boxes are in the searched side's variables.
SearchResult certified_search(const Instance& instance, const SearchOptions& options);
SearchResult search_receivers(const Instance& instance, const SearchOptions& options);
SearchResult search_senders(const Instance& instance, const SearchOptions& options);

}  // namespace tdoa
