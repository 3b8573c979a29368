// One side of the search: which coordinates are searched, how a cell is tested, and how a
// solution box becomes a configuration. The receiver side tests each signal with hyperbolic bands
// (band_test.h); the ring sides test each free point with annuli (ring_test.h).
#pragma once

#include "search/engine.h"

#include <tdoa/configuration.h>
#include <tdoa/instance.h>

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace tdoa::search {

class Side {
 public:
  virtual ~Side() = default;
  virtual Cell root() const = 0;
  virtual std::unique_ptr<CellTest> make_test() const = 0;
  // A configuration to refine from, at the centre of a solution box; any Euclidean frame.
  virtual Configuration start(const Box& box) const = 0;
  // A cheaper start, for clusters a stopped search has no time left to refine: the receiver side
  // uses start()'s grid of source starts only where the band test found no point.
  virtual Configuration quick_start(const Box& box) const { return start(box); }
  // Re-fits, one by one with everything else held fixed, the points that start() fits (sources, on
  // the receiver side) whose residuals stand out, from several starts over the extent: a
  // least-squares fit can settle with one of them at a second, wrong fit. `configuration` is in
  // the gauge frame. Returns whether any point moved.
  virtual bool reseed(Configuration* /*configuration*/) const { return false; }
  // The search coordinates of a configuration given in any Euclidean frame.
  virtual Eigen::VectorXd coordinates(const Configuration& configuration) const = 0;
  // Names of the search coordinates, in order ("x2", "x3", "y3", ... or "sx2", ..., "w1", ...).
  virtual std::vector<std::string> variables() const = 0;
  // Which search coordinates are emission times (in range units, c u_j), as (coordinate, signal)
  // pairs: they move when a signal's times are shifted (time_shift.h).
  virtual std::vector<std::pair<int, int>> emission_coordinates() const { return {}; }
};

// How the default strategy treats a cell of the band side: `narrow`: narrow it by interval Newton
// steps before it is split (band_contractor.h); `smear`: ask the engine to bisect where the
// signals' conditions vary most (band_smear.h) rather than the widest coordinate. (Smear on the
// ring sides was tried: more nodes for TDOA senders, little either way for TOA; see SENDERS.md.)
struct BandSideOptions {
  bool narrow = false;
  bool narrow_persistently = false;  // SearchOptions::narrowing, resolved (SearchResult::narrowed_persistently)
  bool smear = false;
  // Prune a cell where two searched points' boxes are certainly closer (or, on the ring sides,
  // farther apart) than some entries' ranges allow (pair_bounds.h). The ring sides take it too.
  bool pair_bounds = false;
  // Every two points (receivers, sources) lie within this distance of each other, or any.
  double diameter = std::numeric_limits<double>::infinity();
  // Every two receivers lie within this distance of each other, or any.
  double aperture = std::numeric_limits<double>::infinity();
};

// TDOA receivers, tested signal by signal with hyperbolic bands around a focus.
std::unique_ptr<Side> make_band_receiver_side(const Instance& instance, double eps, double extent,
                                              const BandSideOptions& options = {});

// Ring sides: the searched points' coordinates (and, for TDOA senders, the emission times) are
// searched; every other point is tested on its own against annuli. Senders: TDOA or TOA;
// receivers: TOA only (TDOA receivers use the band side).
// With a diameter, every point is also within it of every other; with `pair_bounds`, the rings
// bound the distances of the searched points (pair_bounds.h); with an aperture, every two
// receivers are within it (receivers side: the searched boxes; TDOA senders: each free receiver
// and the anchor; TOA senders cannot use it, their receivers being tested one by one).
std::unique_ptr<Side> make_ring_sender_side(const Instance& instance, double eps, double extent,
                                            double diameter = std::numeric_limits<double>::infinity(),
                                            bool pair_bounds = false,
                                            double aperture = std::numeric_limits<double>::infinity());
std::unique_ptr<Side> make_ring_receiver_side(const Instance& instance, double eps, double extent,
                                              double diameter = std::numeric_limits<double>::infinity(),
                                              bool pair_bounds = false,
                                              double aperture = std::numeric_limits<double>::infinity());

// The gauge coordinates (p2.x, p3.x, p3.y, p4.x, ...) of planar points given in any frame, after
// moving point 1 to the origin, point 2 onto the positive x-axis and point 3 into the upper half
// plane (to_gauge_frame applied to the points themselves).
Eigen::VectorXd gauge_coordinates(const Eigen::MatrixXd& points);

// Where point i's (0-based) coordinates sit among the gauge coordinates (x2, x3, y3, x4, y4, ...);
// -1 where the gauge fixes one (point 1 at the origin, point 2 on the x-axis).
inline int gauge_x_index(int i) { return i == 0 ? -1 : (i == 1 ? 0 : 2 * i - 3); }
inline int gauge_y_index(int i) { return i <= 1 ? -1 : 2 * i - 2; }

// Points (2 x k) at the gauge coordinates x: the inverse of gauge_coordinates in the gauge frame.
Eigen::MatrixXd points_at(const Eigen::VectorXd& x, int k);

// Names "<prefix>x2", "<prefix>x3", "<prefix>y3", ... of the gauge coordinates of k points.
std::vector<std::string> gauge_variable_names(int k, const std::string& prefix);

}  // namespace tdoa::search
