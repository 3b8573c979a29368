// The sender side of the search and TOA data: the ring test against brute force and its
// certificate, soundness for TDOA (m = 3) and TOA, agreement of the two sides, the automatic
// choice of side, determinism.
#include "search/pair_bounds.h"
#include "search/ring_exact.h"
#include "search/ring_test.h"
#include "test_support.h"

#include <tdoa/best_fit.h>
#include <tdoa/configuration.h>
#include <tdoa/search.h>
#include <tdoa/simulate.h>
#include <tdoa/verify.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tdoa {
namespace {

using search::PointBox;
using search::Ring;
using search::RingProblem;
using search::RingTester;
using search::Verdict;
using testing::encloses;

PointBox box_around(double x, double y, double half, double w_lo = 0, double w_hi = 0) {
  return {x - half, x + half, y - half, y + half, w_lo, w_hi};
}

// Free points within the square [-3, 3]^2, extent rings of radius 2.
RingProblem square_problem(double eps) {
  RingProblem problem;
  problem.eps = eps;
  problem.extent = 2;
  problem.bound = 3;
  return problem;
}

// Brute force on a fine grid: a position whose distance to each ring's box centre lies in the
// ring's range (so it explains the rings for the centres themselves).
bool brute_force_feasible(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes,
                          const RingProblem& problem) {
  const int steps = 600;
  for (int a = 0; a <= steps; ++a) {
    for (int b = 0; b <= steps; ++b) {
      const double x = problem.bound * (2.0 * a / steps - 1), y = problem.bound * (2.0 * b / steps - 1);
      bool fits = true;
      for (const Ring& ring : rings) {
        const PointBox& p = boxes[static_cast<std::size_t>(ring.point)];
        const double d = std::hypot(x - 0.5 * (p.x_lo + p.x_hi), y - 0.5 * (p.y_lo + p.y_hi));
        const double lo = ring.extent ? 0 : ring.time - problem.eps - p.w_hi;
        const double hi = ring.extent ? ring.radius : ring.time + problem.eps - p.w_lo;
        fits = fits && d >= lo && d <= hi;
      }
      if (fits) return true;
    }
  }
  return false;
}

TEST(RingTest, NeverPrunesWhatBruteForceExplainsAndCertifiesItsEmpties) {
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> unit(-1, 1), share(0, 1);
  const RingProblem problem = square_problem(0.02);
  RingTester tester(problem);
  int empty = 0, feasible = 0;
  for (int trial = 0; trial < 150; ++trial) {
    // Three or four centres, and distances from a point that explains them, disturbed so that
    // some instances have no solution.
    const double qx = unit(engine), qy = unit(engine);
    std::vector<PointBox> boxes;
    std::vector<Ring> rings;
    const int count = 3 + trial % 2;
    for (int k = 0; k < count; ++k) {
      const double x = 1.5 * unit(engine), y = 1.5 * unit(engine), half = 0.02 * share(engine);
      const double w = 0.1 * unit(engine);
      boxes.push_back(box_around(x, y, half, w - 0.01, w + 0.01));
      const double disturbance = trial % 3 == 0 ? 0.0 : 0.3 * unit(engine);
      rings.push_back({k, std::hypot(qx - x, qy - y) + w + disturbance, false});
    }
    if (trial % 5 == 0) rings.push_back({0, 0.0, true, problem.extent});  // clipped to the extent around centre 1
    double wx = std::nan(""), wy = wx;
    const Verdict verdict = tester.test(rings, boxes, &wx, &wy);
    if (verdict == Verdict::kEmpty) {
      ++empty;
      EXPECT_FALSE(brute_force_feasible(rings, boxes, problem)) << "trial " << trial;
      EXPECT_TRUE(tester.certify_last_empty(rings, boxes)) << "trial " << trial;
      EXPECT_TRUE(tester.certify_last_empty_exactly(rings, boxes)) << "trial " << trial;  // never weaker
    } else if (verdict == Verdict::kFeasible) {
      ++feasible;
    }
  }
  EXPECT_GT(empty, 20);  // both verdicts occur: the comparison is not vacuous
  EXPECT_GT(feasible, 20);
}

// A position inherited from the parent cell that misses the rings narrowly is mended by a few
// Newton steps: the test returns a position that satisfies every ring (checked here against the
// boxes) without searching quadrants.
TEST(RingTest, MendsAnInheritedPositionThatMissesNarrowly) {
  std::mt19937 engine(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  const RingProblem problem = square_problem(1e-6);
  RingTester tester(problem);
  int missed = 0, mended = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double qx = unit(engine), qy = unit(engine);
    std::vector<PointBox> boxes;
    std::vector<Ring> rings;
    for (int k = 0; k < 4; ++k) {
      const double x = 1.5 * unit(engine), y = 1.5 * unit(engine), w = 0.1 * unit(engine);
      boxes.push_back(box_around(x, y, 0.003, w - 0.001, w + 0.001));
      rings.push_back({k, std::hypot(qx - x, qy - y) + w, false});
    }
    // Whether (x, y) satisfies every ring for some centre in its box and offset in its range.
    auto fits = [&](double x, double y) {
      for (const Ring& ring : rings) {
        const PointBox& p = boxes[static_cast<std::size_t>(ring.point)];
        const double gx = std::max({p.x_lo - x, x - p.x_hi, 0.0}), gy = std::max({p.y_lo - y, y - p.y_hi, 0.0});
        const double fx = std::max(p.x_hi - x, x - p.x_lo), fy = std::max(p.y_hi - y, y - p.y_lo);
        if (std::hypot(gx, gy) > ring.time + problem.eps - p.w_lo) return false;
        if (std::hypot(fx, fy) < ring.time - problem.eps - p.w_hi) return false;
      }
      return true;
    };
    const double angle = 3.14159 * unit(engine);
    double wx = qx + 0.02 * std::cos(angle), wy = qy + 0.02 * std::sin(angle);
    if (fits(wx, wy)) continue;
    ++missed;
    ASSERT_EQ(tester.test(rings, boxes, &wx, &wy), Verdict::kFeasible) << "trial " << trial;
    EXPECT_TRUE(fits(wx, wy)) << "trial " << trial;
    if (tester.last_quadrants() == 0) ++mended;
  }
  EXPECT_GT(missed, 100);
  EXPECT_GT(mended, missed * 3 / 4) << mended << " of " << missed;
}

// Rings from exact distances to point boxes meet in a sliver: the quadtree finds a point of it
// rather than following a quadrant along its edge to the depth limit ("unknown").
TEST(RingTest, FindsThinFeasibleSetsWithoutReachingTheDepthLimit) {
  std::mt19937 engine(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  const RingProblem problem = square_problem(1e-9);
  RingTester tester(problem);
  int feasible = 0, unknown = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double qx = unit(engine), qy = unit(engine);
    std::vector<PointBox> boxes;
    std::vector<Ring> rings;
    for (int k = 0; k < 3; ++k) {
      const double x = 1.5 * unit(engine), y = 1.5 * unit(engine);
      boxes.push_back(box_around(x, y, 1e-4 * std::abs(unit(engine))));
      rings.push_back({k, std::hypot(qx - x, qy - y), false});
    }
    double wx = std::nan(""), wy = wx;
    const Verdict verdict = tester.test(rings, boxes, &wx, &wy);
    EXPECT_NE(verdict, Verdict::kEmpty) << "trial " << trial;  // (qx, qy) satisfies them
    feasible += verdict == Verdict::kFeasible;
    unknown += verdict == Verdict::kUnknown;
  }
  // Following one child at a time, 97 of these 200 ended unknown; with the children's centres
  // checked before any is split, 16.
  EXPECT_GT(feasible, 170) << unknown << " unknown";
}

// Exact arithmetic decides what rounding cannot: the doubles 0.6 and 0.8 lie 4.4e-17 outside the
// unit circle in squared distance, less than the rounding of any double product there (2.2e-16),
// while the point (0, 1) lies exactly on it.
TEST(RingTest, ExactArithmeticDecidesBelowTheRounding) {
  RingProblem problem;
  problem.eps = 0;
  problem.extent = 10;
  problem.bound = 10;
  const std::vector<PointBox> centre = {box_around(0, 0, 0)};
  const std::vector<Ring> unit_circle = {{0, 1.0, false}};
  ASSERT_GT(0.6 * 0.6 + 0.8 * 0.8, 0.99);  // (the doubles nearest 0.6 and 0.8)
  EXPECT_TRUE(exactly_outside(problem, unit_circle, centre, {{0.6, 1.0, 0.8, 1.0}}));
  EXPECT_FALSE(exactly_outside(problem, unit_circle, centre, {{0.0, 1.0, 1.0, 2.0}}));  // touches: kept
  EXPECT_FALSE(exactly_outside(problem, unit_circle, centre, {{0.5, 1.0, 0.8, 1.0}}));  // crosses
  // Inner radii: the quad [0, 0.3] x [0, 0.4] stays within the circle of radius 0.6, so it lies
  // outside that ring (eps 0); its far corner, the doubles nearest (0.3, 0.4), reaches just past
  // 0.5, so it meets the circle of radius 0.5.
  EXPECT_TRUE(exactly_outside(problem, {{0, 0.6, false}}, centre, {{0.0, 0.3, 0.0, 0.4}}));
  EXPECT_FALSE(exactly_outside(problem, {{0, 0.5, false}}, centre, {{0.0, 0.3, 0.0, 0.4}}));
}

TEST(RingTest, DegenerateRings) {
  RingProblem problem;
  problem.eps = 0;
  problem.extent = 10;
  problem.bound = 10;
  RingTester tester(problem);
  double wx = std::nan(""), wy = wx;
  // Two point centres 2 apart; circles of radius 1 touch in exactly one point: with eps 0 the
  // test may not call that empty (it is feasible), and it must not crash.
  const std::vector<PointBox> pair = {box_around(0, 0, 0), box_around(2, 0, 0)};
  EXPECT_NE(tester.test({{0, 1.0, false}, {1, 1.0, false}}, pair, &wx, &wy), Verdict::kEmpty);
  // Radii that cannot meet: 0.5 + 0.5 < 2.
  wx = wy = std::nan("");
  ASSERT_EQ(tester.test({{0, 0.5, false}, {1, 0.5, false}}, pair, &wx, &wy), Verdict::kEmpty);
  EXPECT_TRUE(tester.certify_last_empty({{0, 0.5, false}, {1, 0.5, false}}, pair));
  // A negative range (an emission after the arrival) is empty at once.
  wx = wy = std::nan("");
  ASSERT_EQ(tester.test({{0, -1.0, false}}, pair, &wx, &wy), Verdict::kEmpty);
  EXPECT_TRUE(tester.certify_last_empty({{0, -1.0, false}}, pair));
  // The witness is used and kept when it fits.
  wx = 1, wy = 0;
  EXPECT_EQ(tester.test({{0, 1.0, false}, {1, 1.0, false}}, pair, &wx, &wy), Verdict::kFeasible);
  EXPECT_EQ(wx, 1);
  // A circle entirely outside the extent ring around centre 1.
  RingProblem clipped = problem;
  clipped.extent = 1;
  RingTester clipped_tester(clipped);
  wx = wy = std::nan("");
  ASSERT_EQ(clipped_tester.test({{1, 0.5, false}, {0, 0.0, true}}, {box_around(0, 0, 0), box_around(3, 0, 0)}, &wx, &wy),
            Verdict::kEmpty);
}

Simulation unit_disc(int n, int m, std::uint64_t seed, bool toa, double jitter = 0) {
  SimulationOptions options;
  options.receivers = n;
  options.signals = m;
  options.seed = seed;
  options.toa = toa;
  options.uniform_noise = jitter;
  return simulate(options);
}

// TDOA with three signals and six to ten receivers: the sender side is 5-dimensional there, the
// receiver side 9 to 17. The searches are stopped by a node limit (the sender side is slow on
// these minimal and near-minimal cases, docs/SENDERS.md); the truth must lie in a solution box
// or an open cell either way.
TEST(SenderSearch, TdoaThreeSignalsAlwaysEnclosesTheTruth) {
  for (int k = 0; k < 10; ++k) {
    const int n = 6 + k % 5;
    const bool jitter = k >= 5;
    const Simulation s = unit_disc(n, 3, 300 + static_cast<std::uint64_t>(k), false, jitter ? 5e-4 : 0);
    SearchOptions options;
    options.eps = jitter ? 1e-3 : 1e-9;
    options.width = 0.05;
    options.max_nodes = 40000;
    options.keep_boxes = true;
    const SearchResult result = search_senders(s.instance, options);
    EXPECT_EQ(result.side, SearchSide::kSenders);
    EXPECT_EQ(result.variables.size(), 5u);
    EXPECT_TRUE(encloses(result, search_variables_of(s.instance, result, s.truth)))
        << "n " << n << " seed " << 300 + k;
  }
}

// Absolute clock readings on the sender side, where the emission time of a signal the anchor
// missed is a search variable (w1, range units): it is searched relative to the signal's first
// arrival and its bounds are moved back, so the truth on the original clock stays enclosed.
TEST(SenderSearch, AbsoluteClockReadingsMoveSearchedEmissionTimes) {
  Simulation s = unit_disc(6, 4, 17, false);
  for (int i = 0; i < 6; ++i) s.instance.times(i, i % 4) = std::nan("");  // each hears 3 of 4
  for (int j = 0; j < 4; ++j) {
    s.instance.times.col(j).array() += 1000.0 * (j + 1);
    s.truth.emission_times(j) += 1000.0 * (j + 1);
  }
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 0.05;
  options.max_nodes = 20000;
  options.keep_boxes = true;
  const SearchResult result = search_senders(s.instance, options);
  ASSERT_EQ(result.variables.size(), 8u);  // 2m - 3, the anchor, and w1 (the anchor missed signal 1)
  ASSERT_EQ(result.variables.back(), "w1");
  const Eigen::VectorXd truth = search_variables_of(s.instance, result, s.truth);
  EXPECT_GT(truth(7), 999.0);
  EXPECT_TRUE(encloses(result, truth));
}

// n = 6, m = 3 is exactly determined (G2 = 0): finitely many solutions, at most 150. A coarse
// search finishes; it encloses the truth, every cluster is listed, the status says AMBIGUOUS when
// there are several, and distinct verified clusters (real solutions) never exceed the bound.
TEST(SenderSearch, SixReceiversThreeSignalsListsEverySolution) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Simulation s = unit_disc(6, 3, seed, false);
    SearchOptions options;
    options.eps = 1e-9;
    options.width = 0.3;
    options.keep_boxes = true;
    const SearchResult result = search_senders(s.instance, options);
    ASSERT_NE(result.status, SearchStatus::kIncomplete) << "seed " << seed;
    EXPECT_TRUE(encloses(result.boxes, search_variables_of(s.instance, result, s.truth)));
    EXPECT_EQ(result.degrees_of_freedom, 0);
    ASSERT_GE(result.clusters.size(), 1u);
    EXPECT_EQ(result.status, result.clusters.size() > 1 ? SearchStatus::kAmbiguous : SearchStatus::kUnique);
    int verified = 0;
    for (const SearchCluster& cluster : result.clusters) verified += cluster.representative.verified ? 1 : 0;
    EXPECT_LE(verified, 150);
    EXPECT_LE(result.clusters.size(), 150u * 1000u);
  }
}

// With the setup's diameter (every two points within 2) every receiver is bound to lie within it
// of every sender and the anchor, and the senders of each other: the search still encloses the
// truth and needs fewer nodes and boxes than with the extent alone.
TEST(SenderSearch, DiameterKeepsTheTruthAndPrunesMore) {
  for (std::uint64_t seed : {1u, 2u}) {
    Simulation s = unit_disc(6, 3, seed, false);
    ASSERT_EQ(s.instance.diameter, 2.0);
    SearchOptions options;
    options.eps = 1e-9;
    options.width = 0.3;
    options.keep_boxes = true;
    const SearchResult bounded = search_senders(s.instance, options);
    s.instance.diameter.reset();
    const SearchResult extent_only = search_senders(s.instance, options);
    ASSERT_NE(bounded.status, SearchStatus::kIncomplete) << "seed " << seed;
    EXPECT_EQ(bounded.diameter, 2.0);
    EXPECT_FALSE(extent_only.diameter);
    EXPECT_TRUE(encloses(bounded.boxes, search_variables_of(s.instance, bounded, s.truth))) << "seed " << seed;
    EXPECT_TRUE(encloses(extent_only.boxes, search_variables_of(s.instance, extent_only, s.truth)));
    EXPECT_LT(bounded.nodes, extent_only.nodes) << "seed " << seed;
    EXPECT_LT(bounded.boxes.size(), extent_only.boxes.size()) << "seed " << seed;
  }
}

// TOA: n = 4..10 receivers, m = 3..6 signals, exact and jittered; both sides where cheap.
TEST(SenderSearch, ToaAlwaysEnclosesTheTruth) {
  const std::vector<std::pair<int, int>> sizes = {{4, 3}, {4, 6}, {5, 4}, {6, 3}, {7, 5}, {8, 4}, {10, 3}, {10, 6}};
  int k = 0;
  for (const auto& [n, m] : sizes) {
    const bool jitter = k % 2 == 1;
    const Simulation s = unit_disc(n, m, 500 + static_cast<std::uint64_t>(k++), true, jitter ? 5e-4 : 0);
    SearchOptions options;
    options.eps = jitter ? 1e-3 : 1e-9;
    options.width = jitter ? 4e-3 : 1e-3;
    options.keep_boxes = true;
    options.max_nodes = 400000;
    const SearchResult result = search_senders(s.instance, options);
    EXPECT_NE(result.status, SearchStatus::kIncomplete) << "n " << n << " m " << m;
    EXPECT_TRUE(encloses(result, search_variables_of(s.instance, result, s.truth)))
        << "n " << n << " m " << m;
    if (!jitter && result.status == SearchStatus::kUnique) {
      EXPECT_TRUE(result.clusters[0].representative.verified) << "n " << n << " m " << m;
    }
    // The TOA receiver side (rings per source) on the same data, where it is cheap (2n - 3 <= 9).
    if (n > 6) continue;
    const SearchResult receivers = search_receivers(s.instance, options);
    EXPECT_TRUE(encloses(receivers, search_variables_of(s.instance, receivers, s.truth)))
        << "n " << n << " m " << m;
  }
}

// Rings bound two centres' distance above by the sum of one free point's two ranges (plus 2 c eps,
// less the centres' offsets) and below by their difference; a cell is discarded only when
// certainly outside.
TEST(PairBounds, RingsBoundTheCentresBothWays) {
  search::BandProblem problem;  // speed 1, seconds
  const search::PlaneBox origin{0, 0, 0, 0};
  EXPECT_FALSE(search::certainly_too_far(problem, origin, {1.5, 2, 0, 0}, 1, 0.5));  // exactly 1.5: kept
  EXPECT_TRUE(search::certainly_too_far(problem, origin, {1.5 + 1e-15, 2, 0, 0}, 1, 0.5));
  EXPECT_FALSE(search::certainly_too_far(problem, {-1, 0, -1, 0}, {0.9, 2, 0.9, 2}, 1, 0.5));  // 0.9 sqrt 2 < 1.5
  EXPECT_TRUE(search::certainly_too_far(problem, {-1, 0, -1, 0}, {1.1, 2, 1.1, 2}, 1, 0.5));   // 1.1 sqrt 2 > 1.5
  EXPECT_FALSE(search::certainly_too_far(problem, origin, {1.2, 2, 0, 0}, 1, 0.5, 0.2, 0.1));  // 1.5 - 0.3: kept
  EXPECT_TRUE(search::certainly_too_far(problem, origin, {1.21, 2, 0, 0}, 1, 0.5, 0.2, 0.1));
  EXPECT_TRUE(search::certainly_too_far(problem, origin, {0, 0, 0, 0}, 0.1, 0.1, 0.5, 0));  // a negative bound
  problem.eps = 0.01;
  EXPECT_FALSE(search::certainly_too_far(problem, origin, {1.52, 2, 0, 0}, 1, 0.5));  // 1.5 + 2 eps
  EXPECT_TRUE(search::certainly_too_far(problem, origin, {1.521, 2, 0, 0}, 1, 0.5));

  // Free point 0 hears centres 0, 1, 2; free point 1 hears 0 and 2, and an extent ring (ignored).
  const std::vector<std::vector<Ring>> rings = {{{0, 1.0}, {1, 0.25}, {2, 0.5}},
                                                {{0, 0.75}, {2, 0.8}, {1, 0.0, true, 2.0}}};
  const std::vector<search::PairBound> bounds = search::make_ring_pair_bounds(rings, 3);
  ASSERT_EQ(bounds.size(), 3u);
  EXPECT_EQ(bounds[0].a_later.a, 1.0);   // centres 0, 1: t_0 - t_1 = 0.75 ...
  EXPECT_EQ(bounds[0].b_later.b, 0.25);  // ... the only entry either way
  EXPECT_EQ(bounds[0].nearest.a + bounds[0].nearest.b, 1.25);
  EXPECT_EQ(bounds[1].a_later.a - bounds[1].a_later.b, 0.5);    // centres 0, 2: 1 - 0.5 ...
  EXPECT_EQ(bounds[1].b_later.b - bounds[1].b_later.a, 0.8 - 0.75);  // ... and 0.8 - 0.75 the other way
  EXPECT_EQ(bounds[1].nearest.a + bounds[1].nearest.b, 1.5);          // 1 + 0.5 beats 0.75 + 0.8
  EXPECT_EQ(bounds[2].b_later.b - bounds[2].b_later.a, 0.25);         // centres 1, 2: free point 0 only
  problem.eps = 0;
  const auto rigorous_of = [](const std::vector<PointBox>& boxes) {
    return [&boxes]() -> const std::vector<PointBox>& { return boxes; };
  };
  std::vector<PointBox> boxes = {box_around(0, 0, 0), box_around(1, 0, 0.1), box_around(0.9, 0.5, 0.1)};
  EXPECT_FALSE(search::pair_bounds_exclude(problem, bounds, boxes, rigorous_of(boxes)));
  boxes[1] = box_around(0.3, 0, 0.1);  // closer than 0.75 to centre 0
  EXPECT_TRUE(search::pair_bounds_exclude(problem, bounds, boxes, rigorous_of(boxes)));
  boxes[1] = box_around(1, 0, 0.1), boxes[2] = box_around(1.7, 0, 0.1);  // farther than 1.5 from centre 0
  EXPECT_TRUE(search::pair_bounds_exclude(problem, bounds, boxes, rigorous_of(boxes)));
  // Offsets shrink the upper bound (centre 2's emission time 0.3 later: 1.2) and move the lower.
  boxes[2] = box_around(1.25, 0, 0.01, 0.3, 0.3);
  EXPECT_TRUE(search::pair_bounds_exclude(problem, bounds, boxes, rigorous_of(boxes)));
  boxes[2] = box_around(1.15, 0, 0.01, 0.3, 0.3);
  EXPECT_FALSE(search::pair_bounds_exclude(problem, bounds, boxes, rigorous_of(boxes)));
}

// On both TOA sides the pair bounds change no verdict: the same nodes, the same boxes.
TEST(SenderSearch, ToaPairBoundsChangeNoVerdict) {
  const Simulation s = unit_disc(5, 6, 700, true);
  for (const bool senders : {true, false}) {
    SearchOptions options;
    options.eps = 1e-9;
    options.width = 2e-3;
    options.keep_boxes = true;
    options.threads = 1;
    const SearchResult with = senders ? search_senders(s.instance, options) : search_receivers(s.instance, options);
    options.pair_bounds = false;
    const SearchResult without = senders ? search_senders(s.instance, options) : search_receivers(s.instance, options);
    EXPECT_EQ(with.status, without.status) << "senders " << senders;
    EXPECT_EQ(with.nodes, without.nodes) << "senders " << senders;
    EXPECT_TRUE(encloses(with, search_variables_of(s.instance, with, s.truth))) << "senders " << senders;
    ASSERT_EQ(with.boxes.size(), without.boxes.size()) << "senders " << senders;
    for (std::size_t k = 0; k < with.boxes.size(); ++k) {
      EXPECT_EQ(with.boxes[k].lower, without.boxes[k].lower) << "senders " << senders;
      EXPECT_EQ(with.boxes[k].upper, without.boxes[k].upper) << "senders " << senders;
    }
  }
}

// Whether a configuration's receivers (receiver gauge) lie in a receiver-side cluster's hull,
// widened by the width.
bool in_receiver_cluster(const SearchResult& receivers, const Instance& instance, const Configuration& configuration) {
  const Eigen::VectorXd x = search_variables_of(instance, receivers, configuration);
  for (const SearchCluster& cluster : receivers.clusters) {
    if (((cluster.hull.lower.array() - receivers.width) <= x.array()).all() &&
        (x.array() <= (cluster.hull.upper.array() + receivers.width)).all()) {
      return true;
    }
  }
  return false;
}

// Both sides on instances both can solve (TOA, n = 4, 5 with m = 5..8): the receivers found from
// the sender side lie in the receiver side's clusters within the width, and the other way round.
TEST(SenderSearch, BothSidesAgreeOnToa) {
  int k = 0;
  for (int n : {4, 5}) {
    for (int m : {5, 6, 7, 8}) {
      const Simulation s = unit_disc(n, m, 700 + static_cast<std::uint64_t>(k++), true);
      SearchOptions options;
      options.eps = 1e-9;
      options.width = 2e-3;
      options.max_nodes = 2000000;
      const SearchResult senders = search_senders(s.instance, options);
      const SearchResult receivers = search_receivers(s.instance, options);
      ASSERT_NE(senders.status, SearchStatus::kIncomplete) << "n " << n << " m " << m;
      ASSERT_NE(receivers.status, SearchStatus::kIncomplete) << "n " << n << " m " << m;
      EXPECT_EQ(senders.clusters.size(), receivers.clusters.size()) << "n " << n << " m " << m;
      for (const SearchCluster& cluster : senders.clusters) {
        EXPECT_TRUE(in_receiver_cluster(receivers, s.instance, cluster.representative.configuration))
            << "n " << n << " m " << m;
      }
      for (const SearchCluster& cluster : receivers.clusters) {
        const Eigen::VectorXd x = search_variables_of(s.instance, senders, cluster.representative.configuration);
        bool inside = false;
        for (const SearchCluster& other : senders.clusters) {
          inside = inside || (((other.hull.lower.array() - senders.width) <= x.array()).all() &&
                              (x.array() <= (other.hull.upper.array() + senders.width)).all());
        }
        EXPECT_TRUE(inside) << "n " << n << " m " << m;
      }
    }
  }
}

TEST(SenderSearch, ChoosesTheSideWithFewerDimensionsAndSaysWhy) {
  const SideChoice six_three = choose_side(unit_disc(6, 3, 1, false).instance);
  EXPECT_EQ(six_three.side, SearchSide::kSenders);  // 5 against 9
  EXPECT_NE(six_three.reason.find("receivers would search 9"), std::string::npos) << six_three.reason;
  EXPECT_EQ(choose_side(unit_disc(4, 10, 1, false).instance).side, SearchSide::kReceivers);
  EXPECT_EQ(choose_side(unit_disc(6, 4, 1, true).instance).side, SearchSide::kSenders);  // TOA: 5 against 9
  // n = 4, m = 3 (TDOA): 5 dimensions each, and each side's tests see one entry more than their
  // point's unknowns: a tie, kept by the receiver side. Missing entries decide it: two signals
  // heard by 3 receivers leave the receiver side's bands without a constraint (1/3 per signal
  // on average), while receivers still hear 2 signals or more (1/2 on average).
  Instance tie = unit_disc(4, 3, 1, false).instance;
  EXPECT_EQ(choose_side(tie).side, SearchSide::kReceivers);
  EXPECT_NE(choose_side(tie).reason.find("tie"), std::string::npos);
  tie.times(3, 0) = tie.times(3, 1) = std::nan("");
  EXPECT_EQ(choose_side(tie).side, SearchSide::kSenders);
  EXPECT_NE(choose_side(tie).reason.find("2 entries missing"), std::string::npos) << choose_side(tie).reason;
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 0.3;
  const SearchResult result = certified_search(unit_disc(6, 3, 1, false).instance, options);
  EXPECT_EQ(result.side, SearchSide::kSenders);
  EXPECT_FALSE(result.side_reason.empty());
  EXPECT_NE(result.brief_report().find("side senders"), std::string::npos);
}

TEST(SenderSearch, SameResultForEveryThreadCountAndStrategyAgreement) {
  const Simulation s = unit_disc(6, 4, 9, true);
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 1e-3;
  options.keep_boxes = true;
  options.threads = 1;
  const SearchResult one = search_senders(s.instance, options);
  options.threads = 2;
  const SearchResult two = search_senders(s.instance, options);
  ASSERT_EQ(one.boxes.size(), two.boxes.size());
  EXPECT_EQ(one.nodes, two.nodes);
  for (std::size_t k = 0; k < one.boxes.size(); ++k) {
    EXPECT_EQ(one.boxes[k].lower, two.boxes[k].lower);
    EXPECT_EQ(one.boxes[k].upper, two.boxes[k].upper);
  }
  options.strategy = SearchStrategy::kPaper;
  const SearchResult paper = search_senders(s.instance, options);
  EXPECT_EQ(paper.status, one.status);
  EXPECT_EQ(paper.clusters.size(), one.clusters.size());
}

TEST(SenderSearch, UnexplainableDataAreInfeasible) {
  Simulation s = unit_disc(6, 4, 4, true);
  s.instance.times(2, 1) += 0.5;  // one time of flight off by half the disc
  SearchOptions options;
  options.eps = 1e-3;
  options.width = 4e-3;
  const SearchResult result = search_senders(s.instance, options);
  EXPECT_EQ(result.status, SearchStatus::kInfeasible) << result.message;
  EXPECT_EQ(search_receivers(s.instance, options).status, SearchStatus::kInfeasible);
}

TEST(SenderSearch, ValidatesOptions) {
  const Simulation s = unit_disc(6, 2, 1, false);
  SearchOptions options;
  options.eps = 1e-9;
  options.side = SearchSide::kSenders;
  EXPECT_NE(options.validate(s.instance).find("at least 3 signals"), std::string::npos);
  EXPECT_THROW(search_senders(s.instance, options), std::invalid_argument);
}

// --eps auto calls the same search on either side: on jittered TOA data the sender side (5
// dimensions against the receivers' 9) brackets the optimal eps between a proof and a verified
// configuration, whose max residual is below the simulated truth's.
TEST(SenderSearch, EpsAutoBracketsToaData) {
  const Simulation s = unit_disc(6, 4, 3, true, 1e-4);
  BestFitOptions options;
  options.search.side = SearchSide::kSenders;
  options.search.width = 1e-3;
  options.max_searches = 6;
  const BestFitResult fit = fit_eps(s.instance, options);
  ASSERT_TRUE(fit.bracketed) << fit.message;
  EXPECT_EQ(fit.at_hi.side, SearchSide::kSenders);
  EXPECT_LT(fit.eps_lo, fit.eps_hi);
  EXPECT_LT(fit.eps_hi, verify_configuration(s.instance, s.truth, 1).max_residual);
  bool verified = false;
  for (const SearchCluster& cluster : fit.at_hi.clusters) {
    verified = verified || (cluster.representative.verified && cluster.representative.max_residual == fit.eps_hi &&
                            verify_configuration(s.instance, cluster.representative.configuration, fit.eps_hi).pass);
  }
  EXPECT_TRUE(verified);
}

}  // namespace
}  // namespace tdoa
