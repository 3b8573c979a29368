// The receiver search: the band test against brute force, soundness (the truth is always
// enclosed), statuses, and determinism across strategies and thread counts.
#include "search/band_contractor.h"
#include "search/band_kernel.h"
#include "search/band_smear.h"
#include "search/band_test.h"
#include "search/engine.h"
#include "search/pair_bounds.h"
#include "search/refined_inside.h"
#include "search/search_side.h"
#include "search/test_order.h"
#include "test_support.h"

#include <chrono>
#include <tdoa/best_fit.h>
#include <tdoa/configuration.h>
#include <tdoa/verify.h>
#include <tdoa/refine.h>
#include <tdoa/search.h>
#include <tdoa/instance_io.h>
#include <tdoa/simulate.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

namespace tdoa {
namespace {

using search::BandProblem;
using search::BandTester;
using search::ReceiverBox;
using search::SignalData;
using search::Verdict;
using testing::encloses;

bool verified_explains(const Instance& instance, const Configuration& configuration, double eps) {
  return verify_configuration(instance, configuration, eps).pass;
}

ReceiverBox point_box(double x, double y, double radius = 0) {
  ReceiverBox box;
  box.x_lo = x - radius / std::sqrt(2.0), box.x_hi = x + radius / std::sqrt(2.0);
  box.y_lo = y - radius / std::sqrt(2.0), box.y_hi = y + radius / std::sqrt(2.0);
  box.cx = x, box.cy = y;
  box.radius = search::certified_radius(box.x_lo, box.x_hi, box.y_lo, box.y_hi, x, y);
  return box;
}

SignalData signal_of(const std::vector<double>& times) {
  SignalData signal;
  for (std::size_t i = 0; i < times.size(); ++i) {
    signal.heard.push_back(static_cast<int>(i));
    signal.time.push_back(times[i]);
    signal.range.push_back(times[i]);  // speed 1
  }
  return signal;
}

// The signal of a source at (sx, sy) emitted at time 0 and heard at every box's centre.
SignalData signal_from(const std::vector<ReceiverBox>& boxes, double sx, double sy) {
  std::vector<double> times;
  for (const ReceiverBox& b : boxes) times.push_back(std::hypot(b.cx - sx, b.cy - sy));
  return signal_of(times);
}

// Whether `explains(x, y)` holds at some point of a polar grid (angles x radii) around receiver 1
// within `extent`.
template <class Explains>
bool somewhere_on_polar_grid(double extent, int angles, int radii, Explains explains) {
  for (int a = 0; a < angles; ++a) {
    const double angle = 2 * a * std::numbers::pi / angles;
    for (int r = 0; r <= radii; ++r) {
      const double rho = extent * r / radii;
      if (explains(rho * std::cos(angle), rho * std::sin(angle))) return true;
    }
  }
  return false;
}

// Brute force: is there a source on a fine polar grid around receiver 1 whose implied emission
// times spread by at most 2 * slack? (The band test relaxes to differences with receiver 1 at
// +-2 eps plus the radii, so it must never call such a signal empty.)
bool brute_force_feasible(const std::vector<ReceiverBox>& boxes, const SignalData& signal, double extent,
                          double slack) {
  return somewhere_on_polar_grid(extent, 720, 400, [&](double sx, double sy) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t k = 0; k < signal.heard.size(); ++k) {
      const ReceiverBox& b = boxes[static_cast<std::size_t>(signal.heard[k])];
      const double u = signal.range[k] - std::hypot(b.cx - sx, b.cy - sy);
      lo = std::min(lo, u), hi = std::max(hi, u);
    }
    return hi - lo <= 2 * slack;
  });
}

// Whether the source (sx, sy) admits an emission time for some receiver positions in their boxes
// (the exact per-signal condition, with distances to the boxes themselves), each within `reach`.
bool explains_in_boxes(const std::vector<ReceiverBox>& boxes, const SignalData& signal, double eps, double sx,
                       double sy, double reach = search::kernel::kInfinity) {
  double latest = -1e300, earliest = 1e300;
  for (std::size_t k = 0; k < signal.heard.size(); ++k) {
    const ReceiverBox& b = boxes[static_cast<std::size_t>(signal.heard[k])];
    const double gx = std::max({b.x_lo - sx, sx - b.x_hi, 0.0}), gy = std::max({b.y_lo - sy, sy - b.y_hi, 0.0});
    const double fx = std::max(b.x_hi - sx, sx - b.x_lo), fy = std::max(b.y_hi - sy, sy - b.y_lo);
    if (std::hypot(gx, gy) > reach) return false;
    latest = std::max(latest, signal.range[k] - eps - std::min(std::hypot(fx, fy), reach));
    earliest = std::min(earliest, signal.range[k] + eps - std::hypot(gx, gy));
  }
  return latest <= earliest;
}

// Whether some source on a polar grid explains the signal so.
bool brute_force_feasible_in_boxes(const std::vector<ReceiverBox>& boxes, const SignalData& signal, double extent,
                                   double eps, double reach = search::kernel::kInfinity) {
  return somewhere_on_polar_grid(extent, 360, 300, [&](double sx, double sy) {
    return explains_in_boxes(boxes, signal, eps, sx, sy, reach);
  });
}

// Receiver 1 at the origin and three small boxes at random, with the times of a random source
// (from the boxes' centres), each moved by up to `perturbation`.
struct RandomSignal {
  std::vector<ReceiverBox> boxes;
  std::vector<double> times;
};

RandomSignal random_signal(std::mt19937& engine, double perturbation) {
  std::uniform_real_distribution<double> unit(-1, 1);
  RandomSignal random;
  random.boxes = {point_box(0, 0)};
  for (int i = 1; i < 4; ++i) random.boxes.push_back(point_box(unit(engine), unit(engine), 0.02 * std::abs(unit(engine))));
  const double sx = unit(engine), sy = unit(engine);
  for (const ReceiverBox& b : random.boxes) random.times.push_back(std::hypot(b.cx - sx, b.cy - sy) + perturbation * unit(engine));
  return random;
}

TEST(BandTest, NeverPrunesWhatBruteForceExplains) {
  std::mt19937 engine(7);
  BandProblem problem;
  problem.eps = 1e-3;
  problem.extent = 3;
  BandTester tester(problem);
  int empty = 0, feasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Every other signal perturbed: some stay explainable, some not.
    const RandomSignal random = random_signal(engine, 0.05 * (trial % 2));
    const std::vector<ReceiverBox>& boxes = random.boxes;
    const std::vector<double>& times = random.times;
    const SignalData signal = signal_of(times);
    double witness = 0.5;
    const Verdict verdict = tester.test(signal, boxes, &witness);
    if (verdict == Verdict::kEmpty && tester.certify_last_empty(signal, boxes)) {
      ++empty;
      EXPECT_FALSE(brute_force_feasible(boxes, signal, problem.extent, problem.eps)) << "trial " << trial;
    } else if (verdict == Verdict::kFeasible) {
      ++feasible;
      double x, y;
      ASSERT_TRUE(tester.source_along(signal, boxes, witness, &x, &y));
      // The witness satisfies every band of the relaxation.
      for (std::size_t k = 1; k < boxes.size(); ++k) {
        const double f = std::hypot(boxes[k].cx - x, boxes[k].cy - y) - std::hypot(x, y);
        const double tolerance = 2 * problem.eps + boxes[k].radius;
        EXPECT_LE(std::abs(f - (times[k] - times[0])), tolerance * (1 + 1e-9) + 1e-12) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(empty, 20);     // both outcomes occur
  EXPECT_GT(feasible, 100);
}

// The certificate against exact arithmetic (CORE::Expr, band_exact.h): every proof the intervals
// confirm, exact arithmetic confirms too (it is never weaker), and nothing it confirms is
// explained by a brute-force source.
TEST(BandTest, ExactArithmeticConfirmsEveryIntervalCertificate) {
  std::mt19937 engine(13);
  BandProblem problem;
  problem.eps = 1e-3;
  problem.extent = 3;
  problem.exact_fallback = false;  // the intervals alone
  BandTester tester(problem);
  int confirmed = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const RandomSignal random = random_signal(engine, 0.05);
    const std::vector<ReceiverBox>& boxes = random.boxes;
    const SignalData signal = signal_of(random.times);
    double witness = 0.5;
    if (tester.test(signal, boxes, &witness) != Verdict::kEmpty) continue;
    const bool by_intervals = tester.certify_last_empty(signal, boxes);
    const bool exactly = tester.certify_last_empty_exactly(signal, boxes);
    if (by_intervals) {
      EXPECT_TRUE(exactly) << "trial " << trial;
    }
    if (exactly) {
      ++confirmed;
      EXPECT_FALSE(brute_force_feasible(boxes, signal, problem.extent, problem.eps)) << "trial " << trial;
    }
  }
  EXPECT_GT(confirmed, 20);
}

// At the critical eps: just below the smallest eps at which the double test still finds a source,
// the data are barely unexplainable and every "empty" must be confirmed in intervals and in exact
// arithmetic alike; at and above it nothing is pruned.
TEST(BandTest, TiesAtTheCriticalEps) {
  const std::vector<ReceiverBox> boxes = {point_box(0, 0), point_box(1, 0), point_box(0, 1), point_box(1.1, 0.9)};
  std::vector<double> times;
  for (const ReceiverBox& b : boxes) times.push_back(std::hypot(b.cx - 0.3, b.cy - 2.0) + 0.5);
  times[3] += 0.01;  // no source explains the signal exactly: the critical eps is about 1e-3
  const SignalData signal = signal_of(times);
  auto verdict_at = [&](double eps, bool* intervals, bool* exactly) {
    BandProblem problem;
    problem.eps = eps;
    problem.extent = 10;
    problem.exact_fallback = false;
    BandTester tester(problem);
    double witness = 0.5;
    const Verdict verdict = tester.test(signal, boxes, &witness);
    if (verdict == Verdict::kEmpty) {
      *intervals = tester.certify_last_empty(signal, boxes);
      *exactly = tester.certify_last_empty_exactly(signal, boxes);
    }
    return verdict;
  };
  bool intervals = false, exactly = false;
  double empty = 0, found = 0.01;  // bisection on eps between an empty and a feasible verdict
  ASSERT_EQ(verdict_at(empty + 1e-6, &intervals, &exactly), Verdict::kEmpty);
  ASSERT_EQ(verdict_at(found, &intervals, &exactly), Verdict::kFeasible);
  while (true) {
    const double middle = 0.5 * (empty + found);
    if (middle == empty || middle == found) break;
    (verdict_at(middle, &intervals, &exactly) == Verdict::kEmpty ? empty : found) = middle;
  }
  EXPECT_NEAR(empty, 1.05e-3, 1e-4);
  for (const double gap : {1e-6, 1e-10, 1e-14, 0.0}) {
    intervals = exactly = false;
    ASSERT_EQ(verdict_at(empty * (1 - gap), &intervals, &exactly), Verdict::kEmpty) << gap;
    EXPECT_TRUE(intervals) << gap;
    EXPECT_TRUE(exactly) << gap;
    EXPECT_FALSE(brute_force_feasible(boxes, signal, 10, empty * (1 - gap))) << gap;
  }
  EXPECT_NE(verdict_at(found, &intervals, &exactly), Verdict::kEmpty);
}

// Wide receiver boxes, as near the root of a search: the bands leave long thin sectors, which the
// test splits along their rays as well as across. An empty verdict that is certified must leave
// no source anywhere, whichever way the sectors were cut.
TEST(BandTest, NeverPrunesWhatBruteForceExplainsOnWideBoxes) {
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  BandProblem problem;
  problem.eps = 1e-9;
  problem.extent = 2;
  BandTester tester(problem);
  int empty = 0, feasible = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::vector<ReceiverBox> boxes = {point_box(0, 0)};
    for (int i = 1; i < 4; ++i) {
      boxes.push_back(point_box(unit(engine), unit(engine), 0.05 + 0.3 * std::abs(unit(engine))));
    }
    // Every other source far out, where only the outer end of a long sector can hold it.
    const double angle = std::numbers::pi * unit(engine), reach = trial % 2 ? 1.9 : 1.0 + 0.9 * unit(engine);
    const double sx = reach * std::cos(angle), sy = reach * std::sin(angle);
    std::vector<double> times;
    const double perturbation = 0.7 + 0.5 * unit(engine);
    for (const ReceiverBox& b : boxes) times.push_back(std::hypot(b.cx - sx, b.cy - sy) + perturbation * unit(engine));
    const SignalData signal = signal_of(times);
    double witness = 0.5;
    const Verdict verdict = tester.test(signal, boxes, &witness);
    if (verdict == Verdict::kEmpty && tester.certify_last_empty(signal, boxes)) {
      ++empty;
      EXPECT_FALSE(brute_force_feasible_in_boxes(boxes, signal, problem.extent, problem.eps)) << "trial " << trial;
    } else if (verdict == Verdict::kFeasible) {
      ++feasible;
    }
  }
  EXPECT_GT(empty, 20);  // both outcomes occur
  EXPECT_GT(feasible, 20);
}

// With a diameter, sources lie within it of every receiver. What the test then prunes, no source
// within the diameter of every receiver box explains (brute force), and exact arithmetic confirms
// the intervals' certificate; many of those signals (every other one comes from a source beyond
// the diameter of some receiver) are feasible without the diameter. A feasible verdict's source
// lies within the diameter.
TEST(BandTest, DiameterPrunesOnlyWhatNoSourceWithinItExplains) {
  std::mt19937 engine(17);
  std::uniform_real_distribution<double> unit(-1, 1);
  BandProblem problem;
  problem.eps = 1e-3;
  problem.extent = 2.5;
  problem.diameter = 1.4;
  problem.exact_fallback = false;
  BandProblem unbounded = problem;
  unbounded.diameter = search::kernel::kInfinity;
  BandTester tester(problem), without(unbounded);
  int empty = 0, only_by_diameter = 0, feasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<ReceiverBox> boxes = {point_box(0, 0)};
    for (int i = 1; i < 4; ++i) {
      boxes.push_back(point_box(0.6 * unit(engine), 0.6 * unit(engine), 0.001 + 0.02 * std::abs(unit(engine))));
    }
    const double angle = std::numbers::pi * unit(engine), distance = trial % 2 ? 1.5 + 0.5 * std::abs(unit(engine))
                                                                                : 0.8 * std::abs(unit(engine));
    const double sx = distance * std::cos(angle), sy = distance * std::sin(angle);
    std::vector<double> times;
    for (const ReceiverBox& b : boxes) times.push_back(std::hypot(b.cx - sx, b.cy - sy) + 0.002 * unit(engine));
    const SignalData signal = signal_of(times);
    double witness = 0.5, unbounded_witness = 0.5;
    const Verdict verdict = tester.test(signal, boxes, &witness);
    if (verdict == Verdict::kEmpty && tester.certify_last_empty(signal, boxes)) {
      ++empty;
      EXPECT_TRUE(tester.certify_last_empty_exactly(signal, boxes)) << "trial " << trial;
      EXPECT_FALSE(brute_force_feasible_in_boxes(boxes, signal, problem.extent, problem.eps, problem.diameter))
          << "trial " << trial;
      if (without.test(signal, boxes, &unbounded_witness) == Verdict::kFeasible) ++only_by_diameter;
    } else if (verdict == Verdict::kFeasible) {
      ++feasible;
      double point[2] = {std::nan(""), std::nan("")};
      witness = 0.5;
      ASSERT_EQ(tester.test(signal, boxes, &witness, point), Verdict::kFeasible);
      EXPECT_TRUE(explains_in_boxes(boxes, signal, problem.eps, point[0], point[1], problem.diameter))
          << "trial " << trial;
    }
  }
  EXPECT_GT(empty, 40);  // both outcomes occur, and the diameter decides most of the far ones
  EXPECT_GT(only_by_diameter, 40);
  EXPECT_GT(feasible, 100);
}

// A source inherited from the parent cell that misses the child's tolerance is mended by a few
// Newton steps: the test returns a source near it that explains the signal (checked here
// independently) without searching directions, so the inherited direction stays as it was.
TEST(BandTest, MendsAnInheritedSourceThatMissesNarrowly) {
  std::mt19937 engine(5);
  std::uniform_real_distribution<double> unit(-1, 1);
  BandProblem problem;
  problem.eps = 1e-9;
  problem.extent = 3;
  BandTester tester(problem);
  int missed = 0, mended = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<ReceiverBox> boxes = {point_box(0, 0, 0.004)};
    for (int i = 1; i < 4; ++i) boxes.push_back(point_box(unit(engine), unit(engine), 0.004));
    const double sx = unit(engine), sy = unit(engine);
    const SignalData signal = signal_from(boxes, sx, sy);
    auto explains = [&](double x, double y) { return explains_in_boxes(boxes, signal, problem.eps, x, y); };
    const double angle = std::numbers::pi * unit(engine);
    double point[2] = {sx + 0.01 * std::cos(angle), sy + 0.01 * std::sin(angle)};
    if (explains(point[0], point[1])) continue;
    ++missed;
    const double start[2] = {point[0], point[1]};
    // The inherited direction points away from the source, so a search of directions would move it.
    double witness = sx > 0 ? 4.5 : 0.5;
    const double inherited = witness;
    ASSERT_EQ(tester.test(signal, boxes, &witness, point), Verdict::kFeasible) << "trial " << trial;
    EXPECT_TRUE(explains(point[0], point[1])) << "trial " << trial;
    if (witness == inherited && std::hypot(point[0] - start[0], point[1] - start[1]) < 0.05) ++mended;
  }
  EXPECT_GT(missed, 100);
  EXPECT_GT(mended, missed * 3 / 4) << mended << " of " << missed;
}

// The source a cell inherits is kept exactly where it still explains the signal in the child's
// boxes (the exact condition, checked two receivers at a time), for 3 to 7 receivers (an odd
// count leaves one to a scalar step) and with a reach; where it does not, the source the test
// puts in its place explains the signal (mended, or found by the search of directions).
TEST(BandTest, KeepsAnInheritedSourceExactlyWhereItExplainsTheSignal) {
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (const double reach : {search::kernel::kInfinity, 1.6}) {
    BandProblem problem;
    problem.eps = 1e-9;
    problem.extent = 3;
    problem.diameter = reach;
    BandTester tester(problem);
    int kept = 0, replaced = 0;
    for (int trial = 0; trial < 1000; ++trial) {
      const int receivers = 3 + trial % 5;
      std::vector<ReceiverBox> boxes = {point_box(0, 0)};
      for (int i = 1; i < receivers; ++i) boxes.push_back(point_box(unit(engine), unit(engine), 0.03 * std::abs(unit(engine))));
      const double sx = unit(engine), sy = unit(engine);
      std::vector<double> times;
      for (const ReceiverBox& b : boxes) times.push_back(std::hypot(b.cx - sx, b.cy - sy) + 0.01 * unit(engine));
      const SignalData signal = signal_of(times);
      const double angle = std::numbers::pi * unit(engine), offset = 0.05 * std::abs(unit(engine));
      double point[2] = {sx + offset * std::cos(angle), sy + offset * std::sin(angle)};
      const double start[2] = {point[0], point[1]};
      // Leave out points within rounding of the condition's edge, where hypot and the test's roots may disagree.
      const bool explains = explains_in_boxes(boxes, signal, problem.eps, point[0], point[1], reach);
      bool near_edge = false;
      for (const double nudge : {-1e-9, 1e-9}) {
        near_edge |= explains_in_boxes(boxes, signal, problem.eps + nudge, point[0], point[1], reach) != explains;
      }
      if (near_edge) continue;
      double witness = 0.5;
      const Verdict verdict = tester.test(signal, boxes, &witness, point);
      if (explains) {
        ASSERT_EQ(verdict, Verdict::kFeasible) << "trial " << trial;
        EXPECT_EQ(point[0], start[0]) << "trial " << trial;
        EXPECT_EQ(point[1], start[1]) << "trial " << trial;
        ++kept;
      } else if (verdict == Verdict::kFeasible) {
        EXPECT_TRUE(point[0] != start[0] || point[1] != start[1]) << "trial " << trial;
        EXPECT_TRUE(explains_in_boxes(boxes, signal, problem.eps, point[0], point[1], reach)) << "trial " << trial;
        ++replaced;
      }
    }
    EXPECT_GT(kept, 60) << "reach " << reach;
    EXPECT_GT(replaced, 200) << "reach " << reach;
  }
}

// The centre source is the source that explains the signal exactly when the receivers sit at
// their boxes' centres: whatever the emission time, which receiver is the focus, and how many
// receivers (4 to 6) heard it; fewer than four do not fix it. And a test whose inherited source
// and direction both miss finds a source that explains the signal in the boxes.
// Receiver 1 at the origin and three boxes of radius 1e-3 around it.
std::vector<ReceiverBox> four_small_boxes() {
  return {point_box(0, 0), point_box(1, 0, 1e-3), point_box(0.2, 0.9, 1e-3), point_box(0.8, 0.7, 1e-3)};
}

TEST(BandTest, CentreSourceExplainsTheCentresExactly) {
  std::mt19937 engine(23);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 4 + trial % 3;
    std::vector<ReceiverBox> boxes;
    for (int i = 0; i < n; ++i) boxes.push_back(point_box(unit(engine), unit(engine), 0.01 * std::abs(unit(engine))));
    const double sx = 1.5 * unit(engine), sy = 1.5 * unit(engine), emission = 10 * unit(engine);
    SignalData signal;
    for (int k = 0; k < n; ++k) {
      const int i = (k + trial) % n;  // the focus is receiver trial % n
      signal.heard.push_back(i);
      const ReceiverBox& b = boxes[static_cast<std::size_t>(i)];
      signal.range.push_back(emission + std::hypot(b.cx - sx, b.cy - sy));
      signal.time.push_back(signal.range.back());
    }
    double x = std::nan(""), y = std::nan("");
    ASSERT_TRUE(search::centre_source(signal, boxes, &x, &y)) << "trial " << trial;
    EXPECT_NEAR(x, sx, 1e-7) << "trial " << trial;
    EXPECT_NEAR(y, sy, 1e-7) << "trial " << trial;
    SignalData three = signal;
    three.heard.resize(3), three.range.resize(3), three.time.resize(3);
    EXPECT_FALSE(search::centre_source(three, boxes, &x, &y));
  }

  BandProblem problem;
  problem.eps = 1e-9;
  problem.extent = 3;
  BandTester tester(problem);
  const std::vector<ReceiverBox> boxes = four_small_boxes();
  const SignalData signal = signal_of({std::hypot(0.4, -1.1), std::hypot(0.6, 1.1), std::hypot(0.2, 2.0),
                                       std::hypot(0.4, 1.8)});  // a source at (0.4, -1.1)
  double witness = 2.5;  // a direction into the upper half plane, far from the source
  double point[2] = {-2, 1.5};
  ASSERT_EQ(tester.test(signal, boxes, &witness, point), Verdict::kFeasible);
  EXPECT_TRUE(explains_in_boxes(boxes, signal, problem.eps, point[0], point[1], problem.diameter));
  EXPECT_NEAR(point[0], 0.4, 1e-2);
  EXPECT_NEAR(point[1], -1.1, 1e-2);
}

// Whether a source region (in its own frame, band_test.h) holds the point (x, y).
bool region_holds(const search::SourceRegion& region, double x, double y) {
  const double alpha = x * region.a + y * region.b, beta = y * region.a - x * region.b;
  return region.box.x_lo <= alpha && alpha <= region.box.x_hi && region.box.y_lo <= beta && beta <= region.box.y_hi;
}

// A source region computed within a known enclosure searches only the directions and distances
// that reach it, and keeps the enclosure's frame: it still holds the source wherever the
// enclosure does, in every direction from the focus (also across t = 0, below and to the right of
// it), whether the enclosure is axis-aligned or turned, and an enclosure on the far side leaves
// nothing.
TEST(BandTest, SourceRegionWithinAKnownEnclosure) {
  BandProblem problem;
  problem.eps = 1e-6;
  problem.extent = 4;
  BandTester tester(problem);
  const std::vector<ReceiverBox> boxes = four_small_boxes();
  int found = 0;
  for (int k = 0; k < 64; ++k) {
    const double angle = 2 * std::numbers::pi * (k + 0.5) / 64;
    const double sx = 1.7 * std::cos(angle), sy = 1.7 * std::sin(angle);
    const SignalData signal = signal_from(boxes, sx, sy);
    search::SourceRegion region;
    if (tester.source_region(signal, boxes, &region) != search::RegionVerdict::kFound) continue;
    ++found;
    EXPECT_TRUE(region_holds(region, sx, sy)) << "k " << k;
    for (const double turn : {0.0, 0.3}) {
      const double a = std::cos(turn), b = std::sin(turn);
      for (const double half : {0.5, 0.05, 1e-3}) {
        const double alpha = sx * a + sy * b, beta = sy * a - sx * b;
        const search::SourceRegion within{a, b, {alpha - half, alpha + half, beta - half, beta + half}};
        search::SourceRegion narrow;
        ASSERT_EQ(tester.source_region(signal, boxes, &narrow, &within), search::RegionVerdict::kFound) << "k " << k;
        EXPECT_EQ(narrow.a, a);
        EXPECT_EQ(narrow.b, b);
        EXPECT_TRUE(region_holds(narrow, sx, sy)) << "k " << k << " half " << half << " turn " << turn;
      }
    }
    const search::SourceRegion opposite{1, 0, {-sx - 0.05, -sx + 0.05, -sy - 0.05, -sy + 0.05}};
    search::SourceRegion none;
    EXPECT_NE(tester.source_region(signal, boxes, &none, &opposite), search::RegionVerdict::kFound) << "k " << k;
  }
  EXPECT_GE(found, 48);
}

// A source that the receivers localize poorly (far from a compact array, in wide receiver boxes)
// has a sliver of feasible positions. The region's own frame follows the sliver: it holds every
// point of a fine grid that explains the signal (brute force), is several times thinner across
// than along, and its axis-aligned hull (region_hull) holds the region's corners.
TEST(BandTest, SourceRegionFollowsTheSliver) {
  BandProblem problem;
  problem.eps = 1e-9;
  problem.extent = 4;
  BandTester tester(problem);
  // The focus (receiver 1) amid the others, so that the slivers run along the cones from it.
  const std::vector<ReceiverBox> boxes = {point_box(0, 0), point_box(0.3, 0, 1e-3), point_box(-0.15, 0.26, 1e-3),
                                          point_box(-0.15, -0.26, 1e-3)};
  int found = 0, slivers = 0;
  for (int k = 0; k < 8; ++k) {
    const double angle = 2 * std::numbers::pi * (k + 0.3) / 8;
    const double sx = 1.6 * std::cos(angle), sy = 1.6 * std::sin(angle);
    const SignalData signal = signal_from(boxes, sx, sy);
    search::SourceRegion region;
    const search::RegionVerdict verdict = tester.source_region(signal, boxes, &region);
    ASSERT_NE(verdict, search::RegionVerdict::kEmpty) << "k " << k;
    if (verdict == search::RegionVerdict::kTooWide) continue;  // more than 32 cones as fine as the boxes
    ++found;
    EXPECT_NEAR(std::hypot(region.a, region.b), 1, 1e-12);
    const double along = region.box.x_hi - region.box.x_lo, across = region.box.y_hi - region.box.y_lo;
    slivers += along > 4 * across;
    const search::PlaneBox hull = search::region_hull(region);
    for (const double alpha : {region.box.x_lo, region.box.x_hi}) {
      for (const double beta : {region.box.y_lo, region.box.y_hi}) {
        const double length2 = region.a * region.a + region.b * region.b;
        const double x = (alpha * region.a - beta * region.b) / length2, y = (alpha * region.b + beta * region.a) / length2;
        EXPECT_TRUE(hull.x_lo <= x && x <= hull.x_hi && hull.y_lo <= y && y <= hull.y_hi) << "k " << k;
      }
    }
    int explaining = 0;
    for (int i = 0; i <= 200; ++i) {
      for (int j = 0; j <= 200; ++j) {
        const double x = hull.x_lo - 0.1 + (hull.x_hi - hull.x_lo + 0.2) * i / 200;
        const double y = hull.y_lo - 0.1 + (hull.y_hi - hull.y_lo + 0.2) * j / 200;
        if (!explains_in_boxes(boxes, signal, problem.eps, x, y)) continue;
        ++explaining;
        EXPECT_TRUE(region_holds(region, x, y)) << "k " << k << " at " << x << ", " << y;
      }
    }
    EXPECT_GT(explaining, 0) << "k " << k;
  }
  EXPECT_GE(found, 6);
  EXPECT_EQ(slivers, found);
}

// A sector's range along a direction (how a source region's box is bounded in its frame) holds
// every sampled point of the sector and is no wider than the samples' range by more than their
// spacing: for the eight initial cones, pieces of them, the one ending at t = 8, and directions
// at, near and between the cones' ends, where the arc's extreme lies inside the cone.
TEST(BandTest, SectorRangeAlongADirection) {
  std::mt19937 engine(41);
  std::uniform_real_distribution<double> unit(0, 1);
  int inside = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int side = trial % 8;
    double t0 = side, t1 = side + 1.0;
    if (trial >= 8) t0 = side + 0.7 * unit(engine), t1 = t0 + (side + 1 - t0) * (0.05 + 0.95 * unit(engine));
    double p0x, p0y, p1x, p1y, pmx, pmy;
    search::kernel::square_point(t0, &p0x, &p0y);
    search::kernel::square_point(t1, &p1x, &p1y);
    search::kernel::square_point(0.5 * (t0 + t1), &pmx, &pmy);
    const double cx = 2 * unit(engine) - 1, cy = 2 * unit(engine) - 1;
    const double rho_lo = 0.5 * unit(engine), rho_hi = rho_lo + 2 * unit(engine);
    const double turn = 2 * std::numbers::pi * unit(engine);
    const std::vector<std::pair<double, double>> directions = {
        {std::cos(turn), std::sin(turn)}, {p0x, p0y}, {p1x, p1y}, {pmx, pmy}, {-pmx, -pmy},
        {p0x + 1e-9 * p1x, p0y + 1e-9 * p1y}, {1.3 * pmx - 0.2 * pmy, 0.2 * pmx + 1.3 * pmy}};
    for (const auto& [wx, wy] : directions) {
      double lo, hi;
      search::sector_range(cx, cy, t0, t1, rho_lo, rho_hi, wx, wy, &lo, &hi);
      double least = 1e300, most = -1e300;
      for (int a = 0; a <= 2000; ++a) {
        const double t = t0 + (t1 - t0) * a / 2000;
        double ex, ey;
        search::kernel::square_point(t, &ex, &ey);
        const double norm = std::hypot(ex, ey);
        for (const double rho : {rho_lo, rho_hi}) {
          const double value = (cx + rho * ex / norm) * wx + (cy + rho * ey / norm) * wy;
          least = std::min(least, value), most = std::max(most, value);
        }
      }
      // The samples are rounded doubles; the range encloses the exact values.
      const double rounding = 1e-13;
      EXPECT_LE(lo, least + rounding) << "trial " << trial;
      EXPECT_GE(hi, most - rounding) << "trial " << trial;
      const double spacing = 1e-6 * rho_hi * std::hypot(wx, wy);  // (pi / 8000)^2 / 2 and rounding
      EXPECT_LE(hi - lo, most - least + spacing) << "trial " << trial;
      inside += lo <= least + rounding && most - rounding <= hi;
    }
  }
  EXPECT_EQ(inside, 400 * 7);
}

// A receiver box is pruned for lying beyond the extent only when certainly beyond: a box whose
// nearest point is exactly at the extent, or closer by less than the rounding, is kept.
TEST(BandTest, OutsideTheExtentOnlyWhenCertain) {
  auto box = [](double x_lo, double x_hi, double y_lo, double y_hi) {
    ReceiverBox b;
    b.x_lo = x_lo, b.x_hi = x_hi, b.y_lo = y_lo, b.y_hi = y_hi;
    return b;
  };
  EXPECT_FALSE(certainly_outside_extent(box(-0.5, 0.5, -0.5, 0.5), 1));    // holds the origin
  EXPECT_FALSE(certainly_outside_extent(box(1.0, 2.0, -0.5, 0.5), 1));     // touches at (1, 0)
  EXPECT_FALSE(certainly_outside_extent(box(-2.0, -1.0, 0.0, 0.5), 1));    // touches at (-1, 0)
  EXPECT_FALSE(certainly_outside_extent(box(0.6, 1.0, 0.8, 1.0), 1));      // corner at distance 1 up to rounding: kept
  EXPECT_FALSE(certainly_outside_extent(box(std::nextafter(1.0, 2.0), 2.0, 0.0, 0.0), 1 + 1e-15));
  EXPECT_TRUE(certainly_outside_extent(box(1.0 + 1e-12, 2.0, 0.0, 0.0), 1));
  EXPECT_TRUE(certainly_outside_extent(box(0.8, 1.0, -1.0, -0.7), 1));     // 0.64 + 0.49 > 1
  EXPECT_TRUE(certainly_outside_extent(box(-3.0, -2.0, 2.0, 3.0), 2));
}

// Two boxes are pruned as closer than a range difference between them only when certainly so: a
// tie (the boxes' farthest points exactly that far apart) is kept, in any unit; the later time
// comes first, and offsets (the centres' emission times on a ring side) shift the bound.
TEST(PairBounds, TooCloseOnlyWhenCertain) {
  auto box = [](double x_lo, double x_hi, double y_lo, double y_hi) { return search::PlaneBox{x_lo, x_hi, y_lo, y_hi}; };
  BandProblem problem;  // speed 1, seconds
  const search::PlaneBox origin = box(0, 0, 0, 0);
  EXPECT_FALSE(search::certainly_too_close(problem, origin, box(0.5, 0.5, 0, 0), 0.5, 0));  // exactly 0.5: kept
  EXPECT_FALSE(search::certainly_too_close(problem, box(0.5, 0.5, 0, 0), origin, 0.5, 0));
  EXPECT_FALSE(search::certainly_too_close(problem, origin, box(0.1, 0.1, 0, 0), 0, 0.5));  // the earlier first: no bound
  EXPECT_TRUE(search::certainly_too_close(problem, origin, box(std::nextafter(0.5, 0.0), 0.5 - 1e-16, 0, 0), 0.5, 0));
  EXPECT_TRUE(search::certainly_too_close(problem, origin, box(0.2, 0.3, -0.3, 0.3), 0.75, 0.25));  // corners 0.42 away
  EXPECT_FALSE(search::certainly_too_close(problem, origin, box(0.2, 0.3, -0.4, 0.4), 0.75, 0.25));  // 0.3^2 + 0.4^2 = 0.5^2
  EXPECT_FALSE(search::certainly_too_close(problem, box(-0.1, 0, 0, 0), box(0, 0.4, 0, 0), 0.5, 0));  // 0.5 across both
  // Offsets: 0.5 - w_a_hi + w_b_lo.
  EXPECT_FALSE(search::certainly_too_close(problem, origin, box(0.3, 0.3, 0, 0), 0.5, 0, 0.25, 0.05));  // 0.3: kept
  EXPECT_TRUE(search::certainly_too_close(problem, origin, box(0.29, 0.29, 0, 0), 0.5, 0, 0.25, 0.05));
  // The tolerance of both entries: 0.5 - 2 eps.
  problem.eps = 0.01;
  EXPECT_FALSE(search::certainly_too_close(problem, origin, box(0.48, 0.48, 0, 0), 0.5, 0));
  EXPECT_TRUE(search::certainly_too_close(problem, origin, box(0.479, 0.479, 0, 0), 0.5, 0));
  // Milliseconds at 343 m/s: 1 ms is 0.343 m, which no double is; 0.343 +- 1e-15 is decided, 0.343 kept.
  problem.eps = 0;
  problem.speed = 343, problem.time_unit = TimeUnit::kMilliseconds;
  EXPECT_TRUE(search::certainly_too_close(problem, origin, box(0.343 - 1e-15, 0.343 - 1e-15, 0, 0), 1, 0));
  EXPECT_FALSE(search::certainly_too_close(problem, origin, box(0.343 + 1e-15, 0.343 + 1e-15, 0, 0), 1, 0));
}

// Each pair's bounds come from the signals both heard whose times differ most either way, never
// from one that either missed (no upper bound: the emission times are unknown); the truth
// satisfies every bound, and boxes around it are never excluded, while moving two receivers
// towards each other below their bound is.
TEST(PairBounds, TheTruthSatisfiesThemAndPairsTooCloseAreExcluded) {
  SimulationOptions options;
  options.signals = 12;
  options.seed = 7;
  const Simulation simulation = simulate(options);
  Instance instance = simulation.instance;
  const double eps = 1e-9;
  // Receiver 1 misses the signal whose times at receivers 0 and 1 differ most.
  int widest = 0;
  for (int j = 0; j < instance.num_signals(); ++j) {
    if (std::abs(instance.times(0, j) - instance.times(1, j)) > std::abs(instance.times(0, widest) - instance.times(1, widest))) widest = j;
  }
  const double removed = std::abs(instance.times(0, widest) - instance.times(1, widest));
  instance.times(1, widest) = std::nan("");
  const std::vector<search::PairBound> bounds = search::make_pair_bounds(instance);
  ASSERT_EQ(bounds.size(), 6u);
  const Eigen::MatrixXd& m = simulation.truth.receivers;
  for (const search::PairBound& bound : bounds) {
    double a_later = -1e300, b_later = -1e300;
    for (int j = 0; j < instance.num_signals(); ++j) {
      if (!instance.heard(bound.a, j) || !instance.heard(bound.b, j)) continue;
      a_later = std::max(a_later, instance.times(bound.a, j) - instance.times(bound.b, j));
      b_later = std::max(b_later, instance.times(bound.b, j) - instance.times(bound.a, j));
    }
    EXPECT_EQ(bound.a_later.a - bound.a_later.b, a_later) << bound.a << ", " << bound.b;
    EXPECT_EQ(bound.b_later.b - bound.b_later.a, b_later) << bound.a << ", " << bound.b;
    EXPECT_TRUE(std::isnan(bound.nearest.a));
    const double distance = (m.col(bound.a) - m.col(bound.b)).norm();
    EXPECT_LE(std::max(a_later, b_later) - 2 * eps, distance);  // exact data: the truth meets them
    if (bound.a == 0 && bound.b == 1) {
      EXPECT_LT(std::max(a_later, b_later), removed);
    }
  }
  BandProblem problem;
  problem.eps = eps;
  std::vector<ReceiverBox> boxes;
  for (int i = 0; i < instance.num_receivers(); ++i) boxes.push_back(point_box(m(0, i), m(1, i), 1e-3));
  EXPECT_FALSE(search::pair_bounds_exclude(problem, bounds, boxes));
  // Receiver 3 moved onto receiver 2, closer than their bound (some signal's times differ).
  const search::PairBound* pair23 = nullptr;
  for (const search::PairBound& bound : bounds) {
    if (bound.a == 2 && bound.b == 3) pair23 = &bound;
  }
  ASSERT_NE(pair23, nullptr);
  const double apart =
      std::max(pair23->a_later.a - pair23->a_later.b, pair23->b_later.b - pair23->b_later.a) - 2 * eps;
  ASSERT_GT(apart, 0.01);
  boxes[3] = point_box(m(0, 2) + 0.5 * apart, m(1, 2), 1e-3);
  EXPECT_TRUE(search::pair_bounds_exclude(problem, {*pair23}, boxes));  // that pair's bound alone
  EXPECT_TRUE(search::pair_bounds_exclude(problem, bounds, boxes));
  EXPECT_FALSE(search::pair_bounds_exclude(problem, {}, boxes));
}

// Two receiver boxes are pruned as farther apart than the diameter only when certainly so.
TEST(BandTest, ApartOnlyWhenCertain) {
  auto box = [](double x_lo, double x_hi, double y_lo, double y_hi) {
    ReceiverBox b;
    b.x_lo = x_lo, b.x_hi = x_hi, b.y_lo = y_lo, b.y_hi = y_hi;
    return b;
  };
  const ReceiverBox unit = box(0, 1, 0, 1);
  EXPECT_FALSE(search::certainly_apart(unit, box(0.5, 3, 0.5, 3), 0.1));     // overlapping
  EXPECT_FALSE(search::certainly_apart(unit, box(2, 3, 0, 1), 1));           // 1 apart: may be exactly D
  EXPECT_FALSE(search::certainly_apart(box(2, 3, 0, 1), unit, 1));
  EXPECT_FALSE(search::certainly_apart(unit, box(1.6, 2, 1.8, 2), 1));       // 0.36 + 0.64 = 1 up to rounding
  EXPECT_TRUE(search::certainly_apart(unit, box(2 + 1e-12, 3, 0, 1), 1));
  EXPECT_TRUE(search::certainly_apart(unit, box(1.7, 2, 1.8, 2), 1));        // 0.49 + 0.64 > 1
  EXPECT_TRUE(search::certainly_apart(box(-3, -2, -3, -2), unit, 2.8));      // 2 sqrt(2) > 2.8
  EXPECT_FALSE(search::certainly_apart(box(-3, -2, -3, -2), unit, 2.9));
}

TEST(BandTest, DegenerateCases) {
  BandProblem problem;
  problem.eps = 1e-3;
  problem.extent = 10;
  BandTester tester(problem);
  const std::vector<ReceiverBox> coincident = {point_box(0, 0), point_box(0, 0), point_box(1, 0)};
  double witness = 0.5;
  // Coincident receivers: the difference must be within the tolerance 2 eps.
  EXPECT_NE(tester.test(signal_of({1.0, 1.0015, 1.5}), coincident, &witness), Verdict::kEmpty);
  witness = 0.5;
  ASSERT_EQ(tester.test(signal_of({1.0, 1.01, 1.5}), coincident, &witness), Verdict::kEmpty);
  EXPECT_TRUE(tester.certify_last_empty(signal_of({1.0, 1.01, 1.5}), coincident));

  const std::vector<ReceiverBox> pair = {point_box(0, 0), point_box(1, 0), point_box(0, 1)};
  // |dt| > |M_k - M_1| + tolerance: impossible.
  witness = 0.5;
  ASSERT_EQ(tester.test(signal_of({0, 1.01, 0.5}), pair, &witness), Verdict::kEmpty);
  EXPECT_TRUE(tester.certify_last_empty(signal_of({0, 1.01, 0.5}), pair));
  // A difference exactly |M_k - M_1| (source on the ray beyond M_1): possible, a straight-line band.
  witness = 0.5;
  EXPECT_NE(tester.test(signal_of({0.5, 1.5, 0.5 + std::sqrt(1.25) - 0.5}), pair, &witness), Verdict::kEmpty);
  // The same with the bound exactly at the tolerance edge.
  witness = 0.5;
  EXPECT_NE(tester.test(signal_of({0.5, 1.5 + 2e-3, std::sqrt(1.25)}), pair, &witness), Verdict::kEmpty);
  // Bands clipped to the extent: a source that would have to be far away is excluded.
  BandProblem near = problem;
  near.extent = 0.2;
  BandTester clipped(near);
  witness = 0.5;
  // Source at (-5, 0): times 5, 6, sqrt(26).
  EXPECT_NE(tester.test(signal_of({5, 6, std::sqrt(26.0)}), pair, &witness), Verdict::kEmpty);
  witness = 0.5;
  ASSERT_EQ(clipped.test(signal_of({5, 6, std::sqrt(26.0)}), pair, &witness), Verdict::kEmpty);
  EXPECT_TRUE(clipped.certify_last_empty(signal_of({5, 6, std::sqrt(26.0)}), pair));
}

// The truth, in the gauge frame, as search coordinates (x2, x3, y3, x4, y4, ...).
Eigen::VectorXd truth_coordinates(const Configuration& truth) {
  return search_coordinates(to_gauge_frame(truth).receivers);
}

// The truth in the coordinates of `result`'s boxes (the gauge of the receiver order it searched).
Eigen::VectorXd truth_coordinates(const Instance& instance, const SearchResult& result, const Configuration& truth) {
  return search_variables_of(instance, result, truth);
}

int env_int(const char* name, int fallback) {
  const char* value = std::getenv(name);
  return value ? std::atoi(value) : fallback;
}

// Soundness: the true configuration lies in a reported box, exact and jittered, n = 4 and 5.
// TDOA_SOUNDNESS_INSTANCES scales the number of instances (default 16, CI-sized) and
// TDOA_SOUNDNESS_SECONDS the time each search may take (default 5).
TEST(ReceiverSearch, AlwaysEnclosesTheTruth) {
  const int count = env_int("TDOA_SOUNDNESS_INSTANCES", 16);
  int finished = 0;
  for (int k = 0; k < count; ++k) {
    SimulationOptions options;
    options.receivers = 4 + (k % 8 == 7 ? 1 : 0);
    options.signals = options.receivers == 4 ? 10 + 5 * (k % 5) : 12;
    options.seed = 1000 + static_cast<std::uint64_t>(k);
    const bool jitter = k % 2 == 1;
    if (jitter) options.uniform_noise = 5e-4;
    const Simulation s = simulate(options);
    SearchOptions search;
    search.eps = jitter ? 1e-3 : 1e-9;
    search.width = jitter ? 4e-3 : 1e-3;
    search.keep_boxes = true;
    search.max_seconds = env_int("TDOA_SOUNDNESS_SECONDS", 5);
    const SearchResult result = search_receivers(s.instance, search);
    finished += result.status != SearchStatus::kIncomplete ? 1 : 0;
    EXPECT_TRUE(encloses(result, truth_coordinates(s.instance, result, s.truth))) << "instance " << k << " seed " << options.seed;
  }
  EXPECT_GE(finished, count / 2);  // most searches finish; the check must not be vacuous
}

// The receiver boxes of a cell in gauge coordinates (receiver 1 at the origin, 2 on the x-axis).
std::vector<ReceiverBox> cell_boxes(const std::vector<double>& lo, const std::vector<double>& hi, int n) {
  std::vector<ReceiverBox> boxes(static_cast<std::size_t>(n));
  for (int i = 1; i < n; ++i) {
    ReceiverBox& b = boxes[static_cast<std::size_t>(i)];
    const auto x = static_cast<std::size_t>(search::gauge_x_index(i));
    b.x_lo = lo[x], b.x_hi = hi[x];
    if (const int y = search::gauge_y_index(i); y >= 0) b.y_lo = lo[static_cast<std::size_t>(y)], b.y_hi = hi[static_cast<std::size_t>(y)];
    b.cx = 0.5 * (b.x_lo + b.x_hi), b.cy = 0.5 * (b.y_lo + b.y_hi);
    b.radius = search::certified_radius(b.x_lo, b.x_hi, b.y_lo, b.y_hi, b.cx, b.cy);
  }
  return boxes;
}

struct NarrowingCase {
  BandProblem problem;
  std::vector<SignalData> signals;
  Eigen::VectorXd truth;
  Eigen::MatrixXd sources;  // the true sources in the gauge frame (2 x m)
};

// The unit-disc setup with times jittered uniformly within +-5e-4.
Simulation jittered_unit_disc(int signals, std::uint64_t seed) {
  SimulationOptions options;
  options.signals = signals;
  options.seed = seed;
  options.uniform_noise = 5e-4;
  return simulate(options);
}

NarrowingCase narrowing_case(std::uint64_t seed, double noise, int receivers = 4) {
  SimulationOptions options;
  options.receivers = receivers;
  options.signals = 20;
  options.seed = seed;
  options.uniform_noise = noise;
  const Simulation s = simulate(options);
  NarrowingCase c;
  c.problem.eps = noise > 0 ? 2 * noise : 1e-9;
  c.problem.extent = 2;
  for (int j = 0; j < s.instance.num_signals(); ++j) {
    std::vector<double> times;
    for (int i = 0; i < s.instance.num_receivers(); ++i) times.push_back(s.instance.times(i, j));
    c.signals.push_back(signal_of(times));
  }
  c.truth = truth_coordinates(s.truth);
  c.sources = to_gauge_frame(s.truth).sources;
  return c;
}

// Narrows the cell: source regions by the cones, then interval Newton steps while they gain.
// With `holds_truth` (the cell holds the true receivers), every region must hold its true source
// after each step.
search::Narrowing narrow(const NarrowingCase& c, std::vector<double>* lo, std::vector<double>* hi,
                         bool holds_truth = false) {
  BandTester tester(c.problem);
  std::vector<search::SourceRegion> regions(c.signals.size());
  const int n = static_cast<int>(lo->size() + 3) / 2;
  const std::vector<ReceiverBox> boxes = cell_boxes(*lo, *hi, n);
  for (std::size_t j = 0; j < c.signals.size(); ++j) {
    const search::RegionVerdict verdict = tester.source_region(c.signals[j], boxes, &regions[j]);
    if (verdict == search::RegionVerdict::kEmpty) return search::Narrowing::kEmpty;
    if (verdict == search::RegionVerdict::kTooWide) regions[j].box.x_lo = std::nan("");
  }
  auto check_sources = [&](int round) {
    if (!holds_truth) return;
    for (std::size_t j = 0; j < regions.size(); ++j) {
      const auto col = static_cast<Eigen::Index>(j);
      if (std::isnan(regions[j].box.x_lo)) continue;
      EXPECT_TRUE(region_holds(regions[j], c.sources(0, col), c.sources(1, col))) << "signal " << j << " round " << round;
    }
  };
  check_sources(-1);
  search::Narrowing outcome = search::Narrowing::kSame;
  for (int round = 0; round < 8; ++round) {
    const search::Narrowing step = search::narrow_cell(c.problem, c.signals, n, lo, hi, &regions);
    if (step == search::Narrowing::kEmpty) return step;
    check_sources(round);
    if (step == search::Narrowing::kSame) break;
    outcome = step;
  }
  return outcome;
}

// The interval Newton narrowing never loses the truth, on cells of many sizes placed anywhere
// around it, exact and jittered; on exact data it shrinks small cells to (nearly) a point, and a
// cell near the truth but not holding it is emptied.
TEST(Narrowing, KeepsTheTruthAndShrinksCellsAroundIt) {
  std::mt19937_64 random(17);
  std::uniform_real_distribution<double> unit(-1, 1);
  int checked = 0;
  for (const double noise : {0.0, 5e-4}) {
    for (const std::uint64_t seed : {20000u, 20002u, 20003u}) {
      const NarrowingCase c = narrowing_case(seed, noise);
      for (const double radius : {3e-2, 1e-2, 3e-3, 1e-3, 1e-4}) {
        for (int trial = 0; trial < 4; ++trial) {
          std::vector<double> lo(5), hi(5);
          for (std::size_t k = 0; k < 5; ++k) {
            const double centre = c.truth(static_cast<Eigen::Index>(k)) + 0.9 * radius * unit(random);
            lo[k] = centre - radius, hi[k] = centre + radius;
          }
          const search::Narrowing outcome = narrow(c, &lo, &hi, /*holds_truth=*/true);
          ASSERT_NE(outcome, search::Narrowing::kEmpty) << "seed " << seed << " radius " << radius;
          for (std::size_t k = 0; k < 5; ++k) {
            EXPECT_LE(lo[k], c.truth(static_cast<Eigen::Index>(k))) << "seed " << seed << " radius " << radius;
            EXPECT_GE(hi[k], c.truth(static_cast<Eigen::Index>(k))) << "seed " << seed << " radius " << radius;
          }
          // Newton's basin depends on the conditioning: seed 20002 has three receivers close to one
          // line, so it converges only from smaller cells (radius 1e-3). From radius 3e-3 the
          // others converge only with
          // the source regions in frames along their slivers (with axis-aligned regions none of
          // the three did, the second-order terms of the regions' long sides too wide).
          if (noise == 0 && (radius <= 1e-3 || (radius <= 3e-3 && seed != 20002))) {
            for (std::size_t k = 0; k < 5; ++k) EXPECT_LT(hi[k] - lo[k], 1e-6) << "seed " << seed << " radius " << radius;
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 120);

  // Exact data: a cell of radius 1e-4 whose nearest point is 2e-4 from the truth is empty.
  const NarrowingCase c = narrowing_case(20000, 0);
  std::vector<double> lo(5), hi(5);
  for (std::size_t k = 0; k < 5; ++k) {
    lo[k] = c.truth(static_cast<Eigen::Index>(k)) - 1e-4, hi[k] = c.truth(static_cast<Eigen::Index>(k)) + 1e-4;
  }
  lo[2] += 3e-4, hi[2] += 3e-4;
  EXPECT_EQ(narrow(c, &lo, &hi), search::Narrowing::kEmpty);
}

// The same with 6 and 10 receivers: every signal then gives 3 and 7 conditions on the receivers
// (left null vectors of a 6 x 3 and 10 x 3 matrix), and the 17 coordinates of n = 10 take the
// preconditioner's path for more than 16 unknowns.
TEST(Narrowing, KeepsTheTruthWithManyReceivers) {
  std::mt19937_64 random(29);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (const int n : {6, 10}) {
    const std::size_t d = static_cast<std::size_t>(2 * n - 3);
    for (const double noise : {0.0, 5e-4}) {
      const NarrowingCase c = narrowing_case(20001, noise, n);
      for (const double radius : {1e-2, 1e-3, 1e-4}) {
        for (int trial = 0; trial < 3; ++trial) {
          std::vector<double> lo(d), hi(d);
          for (std::size_t k = 0; k < d; ++k) {
            const double centre = c.truth(static_cast<Eigen::Index>(k)) + 0.9 * radius * unit(random);
            lo[k] = centre - radius, hi[k] = centre + radius;
          }
          ASSERT_NE(narrow(c, &lo, &hi, /*holds_truth=*/true), search::Narrowing::kEmpty) << "n " << n << " radius " << radius;
          double widest = 0;
          for (std::size_t k = 0; k < d; ++k) {
            EXPECT_LE(lo[k], c.truth(static_cast<Eigen::Index>(k))) << "n " << n << " radius " << radius;
            EXPECT_GE(hi[k], c.truth(static_cast<Eigen::Index>(k))) << "n " << n << " radius " << radius;
            widest = std::max(widest, hi[k] - lo[k]);
          }
          if (noise == 0 && radius <= 1e-4) {
            EXPECT_LT(widest, 1e-6) << "n " << n;
          }
        }
      }
    }
  }
}

// At the best fit's own eps (a local L-infinity optimum of jittered data, where six signals are
// each explained only by a sliver of sources), narrowing keeps that configuration in every cell
// around it; a hundredth below it, a small cell around it is proven empty by the receivers'
// conditions together, which no signal alone excludes there (the test of each signal keeps it).
TEST(Narrowing, ProvesCellsEmptyJustBelowTheBestFit) {
  const Simulation s = jittered_unit_disc(20, 20001);
  Configuration best = s.truth;
  const MinimaxSummary fit = refine_max_residual(s.instance, &best);
  ASSERT_LT(fit.final_max, 0.7 * fit.initial_max);
  const Eigen::VectorXd optimum = truth_coordinates(best);
  NarrowingCase c = narrowing_case(20001, 5e-4);

  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  c.problem.eps = fit.final_max * (1 + 1e-9);
  for (const double radius : {1e-3, 1e-4, 1e-5, 1e-6}) {
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<double> lo(5), hi(5);
      for (std::size_t k = 0; k < 5; ++k) {
        const double centre = optimum(static_cast<Eigen::Index>(k)) + 0.9 * radius * unit(random);
        lo[k] = centre - radius, hi[k] = centre + radius;
      }
      ASSERT_NE(narrow(c, &lo, &hi), search::Narrowing::kEmpty) << "radius " << radius;
      for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_LE(lo[k], optimum(static_cast<Eigen::Index>(k))) << "radius " << radius;
        EXPECT_GE(hi[k], optimum(static_cast<Eigen::Index>(k))) << "radius " << radius;
      }
    }
  }

  c.problem.eps = 0.99 * fit.final_max;
  std::vector<double> lo(5), hi(5);
  for (std::size_t k = 0; k < 5; ++k) {
    lo[k] = optimum(static_cast<Eigen::Index>(k)) - 1e-5, hi[k] = optimum(static_cast<Eigen::Index>(k)) + 1e-5;
  }
  BandTester tester(c.problem);
  const std::vector<ReceiverBox> boxes = cell_boxes(lo, hi, 4);
  for (const SignalData& signal : c.signals) {
    double witness = 0.5;
    EXPECT_EQ(tester.test(signal, boxes, &witness), Verdict::kFeasible);
  }
  EXPECT_EQ(narrow(c, &lo, &hi), search::Narrowing::kEmpty);
}

// The unit-disc setup with 20 signals and exact times, and a search of it at `width`.
Simulation twenty_signals(std::uint64_t seed) {
  SimulationOptions options;
  options.signals = 20;
  options.seed = seed;
  return simulate(options);
}

// The jittered protocol's search: eps 1e-3 (the jitter is within 5e-4), width 1e-3.
SearchOptions jittered_search() {
  SearchOptions search;
  search.eps = 1e-3;
  search.width = 1e-3;
  return search;
}

SearchOptions exact_search(double width) {
  SearchOptions search;
  search.eps = 1e-9;
  search.width = width;
  search.extent = 2;
  return search;
}

// With narrowing, exact data are certified at a fine width in fewer nodes than bisection alone
// needs with the same cell test.
TEST(ReceiverSearch, NarrowingCertifiesFineWidthsInFewNodes) {
  const Simulation s = twenty_signals(20000);
  SearchOptions search = exact_search(1e-7);
  search.max_nodes = 60000;
  search.keep_boxes = true;
  const SearchResult narrowed = search_receivers(s.instance, search);
  ASSERT_EQ(narrowed.status, SearchStatus::kUnique) << narrowed.brief_report();
  EXPECT_TRUE(encloses(narrowed, truth_coordinates(s.instance, narrowed, s.truth)));
  EXPECT_TRUE(narrowed.clusters[0].representative.verified);
  EXPECT_LE((narrowed.clusters[0].hull.upper - narrowed.clusters[0].hull.lower).maxCoeff(), 2e-7);
  search.narrow = false;
  const SearchResult bisected = search_receivers(s.instance, search);
  EXPECT_LT(narrowed.nodes, bisected.nodes) << bisected.brief_report();
}

// The pair bounds discard the cells the bands would discard too (and the few the bands leave
// undecided): with them the search visits no more nodes, keeps no box it would not keep without
// them and still encloses the truth, on exact and jittered data; on these instances the bands
// decide every cell, so nodes and boxes are the same.
TEST(ReceiverSearch, PairBoundsChangeNoVerdict) {
  for (const double noise : {0.0, 5e-4}) {
    SimulationOptions options;
    options.signals = 10;
    options.seed = 10011;
    options.uniform_noise = noise;
    const Simulation s = simulate(options);
    SearchOptions search = exact_search(1e-2);
    search.eps = noise > 0 ? 1e-3 : 1e-9;
    search.keep_boxes = true;
    search.threads = 1;
    const SearchResult with = search_receivers(s.instance, search);
    search.pair_bounds = false;
    const SearchResult without = search_receivers(s.instance, search);
    EXPECT_EQ(with.status, without.status) << with.brief_report() << without.brief_report();
    EXPECT_EQ(with.nodes, without.nodes) << "noise " << noise;
    EXPECT_EQ(with.clusters.size(), without.clusters.size()) << "noise " << noise;
    EXPECT_TRUE(encloses(with, truth_coordinates(s.instance, with, s.truth))) << "noise " << noise;
    EXPECT_EQ(with.boxes.size(), without.boxes.size()) << "noise " << noise;
    for (const Box& box : with.boxes) {
      bool found = false;
      for (const Box& other : without.boxes) found = found || (box.lower == other.lower && box.upper == other.upper);
      EXPECT_TRUE(found) << "noise " << noise;
    }
  }
}

TEST(ReceiverSearch, VerifiedRepresentativesKeepTheirSourcesWithinTheExtent) {
  // Refinement from a box of this cluster once pushed a source to 3e14, where every distance is
  // rounded to 1/16 and the residuals cancelled: it was reported as verified.
  const Simulation s = twenty_signals(20000);
  SearchOptions search = exact_search(1e-7);
  search.narrow = false;
  const SearchResult r = search_receivers(s.instance, search);
  ASSERT_FALSE(r.clusters.empty()) << r.brief_report();
  for (const SearchCluster& cluster : r.clusters) {
    const Configuration& c = cluster.representative.configuration;
    EXPECT_LE(c.sources.colwise().norm().maxCoeff(), 2 * (1 + 1e-9) + r.width);
    if (cluster.representative.verified) {
      EXPECT_TRUE(verify_configuration(s.instance, c, r.eps).pass);
    }
  }
}

TEST(ReceiverSearch, GapsBelowTheWidthDoNotSplitASolution) {
  // Narrowed boxes around one solution need not touch; at this width (2^(1/2 - 15)) this instance
  // once gave two clusters with the same verified representative, reported as AMBIGUOUS.
  const Simulation s = twenty_signals(1);
  SearchOptions search = exact_search(std::pow(2.0, 0.5 - 15));
  for (const SearchStrategy strategy : {SearchStrategy::kDefault, SearchStrategy::kPaper}) {
    search.strategy = strategy;
    const SearchResult r = search_receivers(s.instance, search);
    ASSERT_EQ(r.status, SearchStatus::kUnique) << r.brief_report();
    EXPECT_TRUE(r.clusters[0].representative.verified);
  }
}

// The paper strategy's node counts on a fixed instance do not change: at 1 and 2 threads, with or
// without the setup's diameter (Algorithm 1 knows none), and as docs/bench/precision.csv
// recorded them for delta = 8 (width 2^(1/2 - 8)) on this instance.
TEST(ReceiverSearch, PaperStrategyNodeCountsAreStable) {
  Simulation s = twenty_signals(1);
  SearchOptions search = exact_search(std::sqrt(2.0) / 256);
  search.extent.reset();
  search.strategy = SearchStrategy::kPaper;
  search.threads = 1;
  const SearchResult one = search_receivers(s.instance, search);
  search.threads = 2;
  const SearchResult two = search_receivers(s.instance, search);
  s.instance.diameter.reset();
  const SearchResult without = search_receivers(s.instance, search);
  EXPECT_EQ(one.nodes, 28001);
  EXPECT_EQ(two.nodes, one.nodes);
  EXPECT_EQ(without.nodes, one.nodes);
  EXPECT_EQ(one.status, SearchStatus::kUnique);
}

// The protocol's instance with m signals, run `run` (4 receivers in the unit disc, exact times;
// `jitter`: times jittered uniformly within it).
Simulation protocol_instance(int m, int run, double jitter = 0) {
  SimulationOptions options;
  options.signals = m;
  options.seed = static_cast<std::uint64_t>(m) * 1000 + static_cast<std::uint64_t>(run);
  if (jitter > 0) options.uniform_noise = jitter;
  return simulate(options);
}

// At width 1e-3 this instance, in its own receiver order and with narrowing that backs off, leaves
// four clusters beside the solution that no box of that width excludes and whose representatives
// fail; searched again at finer widths they vanish. (Narrowing persistently, as kAuto does on
// these data, the search leaves none.)
TEST(ReceiverSearch, UnverifiedClustersAreSearchedAgainAndExcluded) {
  const Simulation s = protocol_instance(5, 4);
  SearchOptions search = exact_search(1e-3);
  search.keep_boxes = true;
  search.reorder = false;
  search.resolve = false;
  search.narrowing = NarrowingPersistence::kBackingOff;
  const SearchResult coarse = search_receivers(s.instance, search);
  ASSERT_EQ(coarse.status, SearchStatus::kAmbiguous) << coarse.brief_report();
  int unverified = 0;
  for (const SearchCluster& cluster : coarse.clusters) unverified += cluster.representative.verified ? 0 : 1;
  EXPECT_GE(unverified, 2);

  search.resolve = true;
  const SearchResult resolved = search_receivers(s.instance, search);
  ASSERT_EQ(resolved.status, SearchStatus::kUnique) << resolved.brief_report();
  EXPECT_TRUE(resolved.clusters[0].representative.verified);
  EXPECT_TRUE(encloses(resolved, truth_coordinates(s.instance, resolved, s.truth)));
  EXPECT_GT(resolved.nodes, coarse.nodes);
  EXPECT_NE(resolved.message.find("excluded"), std::string::npos) << resolved.message;
  // The boxes are the cluster's, every one within the width asked for.
  ASSERT_EQ(static_cast<std::int64_t>(resolved.boxes.size()), resolved.clusters[0].boxes);
  ASSERT_EQ(resolved.clusters[0].representative.boxes.size(), resolved.boxes.size());
  for (const Box& box : resolved.boxes) EXPECT_LE(0.5 * (box.upper - box.lower).maxCoeff(), 1e-3);

  // The paper's Algorithm 1 reports what it finds as it is.
  search.strategy = SearchStrategy::kPaper;
  const SearchResult paper = search_receivers(s.instance, search);
  EXPECT_EQ(paper.message.find("searched again"), std::string::npos) << paper.message;
}

// Least squares from a cluster's most central box can settle in a local minimum: on run 27 of m = 25
// one source sits at a second fit 0.04 from the true one (max residual 1.4e-5 s), on run 85 of m = 20
// and run 66 of m = 10 several do and the receivers end 3e-3 off. Re-fitting outlying sources and
// refining from further boxes of the cluster verifies each representative without a re-search.
TEST(ReceiverSearch, RepresentativesOfExactDataVerifyWithoutSearchingAgain) {
  for (const auto& [m, run] : {std::pair{25, 27}, std::pair{20, 85}, std::pair{10, 66}}) {
    const Simulation s = protocol_instance(m, run);
    SearchOptions search = exact_search(1e-3);
    search.resolve = false;
    const SearchResult result = search_receivers(s.instance, search);
    ASSERT_EQ(result.status, SearchStatus::kUnique) << m << " " << run << ": " << result.brief_report();
    const Solution& representative = result.clusters[0].representative;
    EXPECT_TRUE(representative.verified) << m << " " << run << ": " << representative.max_residual;
    EXPECT_LT(representative.max_residual, 1e-9);
    EXPECT_TRUE(verify_configuration(s.instance, representative.configuration, 1e-9).pass);
  }
}

// On these jittered data least squares pushes a poorly localized source beyond the extent (2.05
// from the receiver at the search's origin, extent 2), where the search never looked; kept within
// it, the fit verifies at eps (max residual below 5e-4) without a re-search.
TEST(ReceiverSearch, JitteredRepresentativesAreFittedWithinTheExtent) {
  const Simulation s = protocol_instance(25, 0, 5e-4);
  SearchOptions search = jittered_search();
  search.resolve = false;
  const SearchResult result = search_receivers(s.instance, search);
  ASSERT_EQ(result.status, SearchStatus::kUnique) << result.brief_report();
  const Solution& representative = result.clusters[0].representative;
  EXPECT_TRUE(representative.verified) << representative.max_residual;
  EXPECT_TRUE(verify_configuration(s.instance, representative.configuration, 1e-3).pass);
}

// A declared diameter is part of what the search assumes: a configuration with a source farther
// than the diameter from a receiver explains the data only outside the searched scene, so no
// representative may be verified there. One source is moved to 1.9 from receiver 1 (within the
// extent 2) straight away from the receiver farthest from it, whose distance then exceeds the
// diameter 2; the default strategy,
// which prunes by the diameter, and the paper strategy, which does not (its cluster at the truth
// stays), must both leave it unverified.
TEST(ReceiverSearch, NoRepresentativeIsVerifiedBeyondTheDiameter) {
  SimulationOptions options;
  options.signals = 8;
  options.seed = 3;
  Simulation s = simulate(options);
  Configuration& truth = s.truth;
  const Eigen::Vector2d r1 = truth.receivers.col(0);
  Eigen::Index farthest = 1;
  for (Eigen::Index i = 2; i < truth.receivers.cols(); ++i) {
    if ((truth.receivers.col(i) - r1).norm() > (truth.receivers.col(farthest) - r1).norm()) farthest = i;
  }
  const Eigen::Vector2d away = (r1 - truth.receivers.col(farthest)).normalized();
  truth.sources.col(0) = r1 + 1.9 * away;
  ASSERT_GT((truth.sources.col(0) - truth.receivers.col(farthest)).norm(), 2.2);
  const double c = s.instance.speed_per_time_unit();
  for (Eigen::Index i = 0; i < truth.receivers.cols(); ++i) {
    s.instance.times(i, 0) = truth.emission_times(0) + (truth.receivers.col(i) - truth.sources.col(0)).norm() / c;
  }
  s.instance.diameter = 2;
  s.instance.extent = 2;
  ASSERT_TRUE(verify_configuration(s.instance, truth, 1e-9).pass);
  for (const SearchStrategy strategy : {SearchStrategy::kDefault, SearchStrategy::kPaper}) {
    SearchOptions search;
    search.eps = 1e-9;
    search.width = 2e-2;
    search.strategy = strategy;
    search.keep_boxes = true;
    const SearchResult r = search_receivers(s.instance, search);
    const char* name = strategy == SearchStrategy::kPaper ? "paper: " : "default: ";
    for (const SearchCluster& cluster : r.clusters) {
      const Solution& representative = cluster.representative;
      EXPECT_FALSE(representative.verified) << name << r.brief_report();
      // One that explains the data says why it is not verified.
      if (representative.max_residual <= r.eps) {
        EXPECT_NE(representative.note.find("diameter"), std::string::npos) << name << representative.note;
      }
    }
    // The default strategy prunes by the diameter (what it keeps hugs the diameter's boundary
    // beside the truth, where the residuals fall towards zero but stay above eps); the paper
    // strategy keeps the truth, which explains the data: only the diameter rules it out.
    if (strategy == SearchStrategy::kPaper) {
      EXPECT_TRUE(encloses(r, search_variables_of(s.instance, r, truth))) << r.brief_report();
    }
  }
}

// A search its time limit stops refines the largest cluster's representative and, once a twentieth
// of the limit beyond it has passed, gives the others a quick fit, checked like any other and said
// to be unrefined (a hundred clusters' fits took a second beyond a limit of two).
TEST(ReceiverSearch, AStoppedSearchGivesLateClustersQuickRepresentatives) {
  const Simulation s = protocol_instance(40, 13, 5e-4);
  SearchOptions search = jittered_search();
  search.max_seconds = 0.3;
  const SearchResult result = search_receivers(s.instance, search);
  ASSERT_EQ(result.status, SearchStatus::kIncomplete) << result.brief_report();
  ASSERT_FALSE(result.clusters.empty());
  EXPECT_TRUE(result.clusters[0].representative.note.empty());
  int unrefined = 0;
  for (const SearchCluster& cluster : result.clusters) {
    const Solution& representative = cluster.representative;
    if (!representative.note.empty()) {
      ++unrefined;
      EXPECT_NE(representative.note.find("not refined"), std::string::npos) << representative.note;
    }
    EXPECT_EQ(representative.configuration.num_sources(), 40);
    EXPECT_EQ(representative.verified, verify_configuration(s.instance, representative.configuration, 1e-3).pass);
  }
  if (result.clusters.size() >= 5) {
    EXPECT_GE(unrefined, 1) << result.clusters.size() << " clusters";
  }
  if (unrefined > 0) {
    EXPECT_NE(result.message.find("not refined"), std::string::npos) << result.message;
  }
}

// A cell's conditions are tested in move-to-front order of the last one that pruned a cell; the
// order survives while the count stays.
TEST(TestOrder, MovesTheLastPrunerToTheFront) {
  search::TestOrder order;
  order.reset(4);
  const auto listed = [&order] {
    std::vector<std::size_t> now;
    for (std::size_t k = 0; k < order.size(); ++k) now.push_back(order[k]);
    return now;
  };
  EXPECT_EQ(listed(), (std::vector<std::size_t>{0, 1, 2, 3}));
  order.pruned_by(2);
  EXPECT_EQ(listed(), (std::vector<std::size_t>{2, 0, 1, 3}));
  order.pruned_by(3);
  EXPECT_EQ(listed(), (std::vector<std::size_t>{3, 2, 0, 1}));
  order.pruned_by(0);
  EXPECT_EQ(listed(), (std::vector<std::size_t>{3, 2, 0, 1}));
  order.reset(4);
  EXPECT_EQ(listed(), (std::vector<std::size_t>{3, 2, 0, 1}));
  order.reset(3);
  EXPECT_EQ(listed(), (std::vector<std::size_t>{0, 1, 2}));
}

// The receiver side re-fits a source that sits at a wrong fit (here moved across the disc) from
// starts over the extent, and leaves the sources that fit alone.
TEST(ReceiverSearch, ReseedMovesAnOutlyingSourceBack) {
  const Simulation s = protocol_instance(20, 3);
  const std::unique_ptr<search::Side> side = search::make_band_receiver_side(s.instance, 1e-9, 2);
  const Configuration truth = to_gauge_frame(s.truth);
  Configuration moved = truth;
  moved.sources.col(4) = -truth.sources.col(4);
  ASSERT_GT((moved.sources.col(4) - truth.sources.col(4)).norm(), 0.1);
  ASSERT_TRUE(side->reseed(&moved));
  EXPECT_LT((moved.sources.col(4) - truth.sources.col(4)).norm(), 1e-6);
  EXPECT_LT(std::abs(moved.emission_times(4) - truth.emission_times(4)), 1e-6);
  for (int j = 0; j < truth.sources.cols(); ++j) {
    if (j != 4) {
      EXPECT_TRUE(moved.sources.col(j) == truth.sources.col(j)) << j;
    }
  }
  EXPECT_FALSE(side->reseed(&moved));  // nothing stands out any more
}

// Distinct verified solutions are a real ambiguity: searching again leaves them all. This exactly
// determined instance has three; narrowing persistently (kAuto's choice here) separates them, and
// backing off leaves two clusters, one of which holds two of them.
TEST(ReceiverSearch, VerifiedClustersAreKeptWhenSearchingAgain) {
  const Simulation s = protocol_instance(5, 1);
  SearchOptions search = exact_search(1e-3);
  search.keep_boxes = true;
  const SearchResult r = search_receivers(s.instance, search);
  ASSERT_EQ(r.status, SearchStatus::kAmbiguous) << r.brief_report();
  ASSERT_TRUE(r.narrowed_persistently) << r.brief_report();
  ASSERT_EQ(r.clusters.size(), 3u) << r.brief_report();
  // Unverified clusters beside them were searched again and excluded; the three stayed.
  EXPECT_NE(r.message.find("searched again"), std::string::npos) << r.message;
  for (const SearchCluster& cluster : r.clusters) {
    EXPECT_TRUE(cluster.representative.verified);
    EXPECT_TRUE(verify_configuration(s.instance, cluster.representative.configuration, r.eps).pass);
  }
  EXPECT_TRUE(encloses(r, truth_coordinates(s.instance, r, s.truth)));

  search.narrowing = NarrowingPersistence::kBackingOff;
  const SearchResult backing_off = search_receivers(s.instance, search);
  ASSERT_EQ(backing_off.status, SearchStatus::kAmbiguous) << backing_off.brief_report();
  EXPECT_EQ(backing_off.clusters.size(), 2u) << backing_off.brief_report();
  for (const SearchCluster& cluster : r.clusters) {  // each solution is in its paving too
    EXPECT_TRUE(encloses(backing_off, truth_coordinates(s.instance, backing_off, cluster.representative.configuration)));
  }
}

// NarrowingPersistence::kAuto persists on nearly exact data that barely determine the receivers
// or are asked for a fine width, and backs off otherwise; asked for, either is what the search
// does.
TEST(Narrowing, AutoPersistsOnNearlyExactDataThatBarelyDetermineTheReceivers) {
  SimulationOptions five_by_four;  // n = 5, m = 4: one entry more than unknowns
  five_by_four.receivers = 5;
  five_by_four.signals = 4;
  five_by_four.seed = 2;
  struct Case {
    Simulation s;
    double eps, width;
    bool persists;
    int freedom;
    const char* why;
  };
  const Case cases[] = {  // extent 2 (the setup's diameter)
      {protocol_instance(5, 3), 1e-9, 1e-3, true, 0, "0 degrees of freedom"},  // n = 4, m = 5
      {protocol_instance(5, 3), 1e-4, 1e-3, false, 0, ""},  // c eps a tenth of the width: noisy enough
      {jittered_unit_disc(5, 5003), 1e-3, 1e-3, false, 0, ""},
      {protocol_instance(6, 3), 1e-9, 1e-3, true, -1, "-1 degrees of freedom"},
      {protocol_instance(7, 3), 1e-9, 1e-3, false, -2, ""},
      {protocol_instance(20, 3), 1e-9, 1e-3, false, -15, ""},
      {protocol_instance(20, 3), 1e-9, 5e-4, false, -15, ""},  // 1/4000 of the extent
      {protocol_instance(20, 3), 1e-9, 2e-4, true, -15, "width of at most 1/5000 of the extent"},
      {jittered_unit_disc(20, 20003), 1e-3, 2e-4, false, -15, ""},
      {simulate(five_by_four), 1e-9, 1e-3, true, -1, "-1 degrees of freedom"},
  };
  for (const Case& c : cases) {
    SearchOptions search;
    search.eps = c.eps;
    search.width = c.width;
    search.threads = 1;
    search.max_nodes = 3000;
    const SearchResult chosen = search_receivers(c.s.instance, search);
    EXPECT_EQ(chosen.degrees_of_freedom, c.freedom);
    EXPECT_EQ(chosen.narrowed_persistently, c.persists) << chosen.brief_report();
    EXPECT_EQ(chosen.narrowing_reason.empty(), !c.persists) << chosen.narrowing_reason;
    EXPECT_NE(chosen.narrowing_reason.find(c.why), std::string::npos) << chosen.narrowing_reason;
    EXPECT_EQ(chosen.brief_report().find("narrowing every small cell") != std::string::npos, c.persists);
    EXPECT_TRUE(chosen.narrowed);
    EXPECT_EQ(chosen.to_result(c.s.instance).stats.narrowing, c.persists ? "persistent" : "backing-off");
    // The same search as asking for that persistence (one thread: the same nodes, to the limit).
    search.narrowing = c.persists ? NarrowingPersistence::kPersistent : NarrowingPersistence::kBackingOff;
    const SearchResult asked = search_receivers(c.s.instance, search);
    EXPECT_EQ(asked.narrowed_persistently, c.persists);
    EXPECT_TRUE(asked.narrowing_reason.empty());
    EXPECT_EQ(asked.nodes, chosen.nodes);
    EXPECT_EQ(asked.open.size(), chosen.open.size());
    // Asked for the other, it persists or not as told.
    search.narrowing = c.persists ? NarrowingPersistence::kBackingOff : NarrowingPersistence::kPersistent;
    EXPECT_EQ(search_receivers(c.s.instance, search).narrowed_persistently, !c.persists);
  }
  // Only the default strategy with narrowing narrows at all.
  SearchOptions search = exact_search(1e-3);
  search.max_nodes = 3000;
  const Simulation five = protocol_instance(5, 3);
  search.narrow = false;
  const SearchResult bisecting = search_receivers(five.instance, search);
  EXPECT_FALSE(bisecting.narrowed || bisecting.narrowed_persistently);
  EXPECT_TRUE(bisecting.to_result(five.instance).stats.narrowing.empty());
  search.narrow = true;
  search.strategy = SearchStrategy::kPaper;
  const SearchResult paper = search_receivers(five.instance, search);
  EXPECT_FALSE(paper.narrowed || paper.narrowed_persistently);
  EXPECT_TRUE(paper.to_result(five.instance).stats.narrowing.empty());
}

// On exactly determined data, narrowing persistently tells solutions apart that backing off
// leaves in one cluster (which would read UNIQUE): this instance has four, each verified.
TEST(Narrowing, PersistingSeparatesTheSolutionsOfExactlyDeterminedData) {
  const Simulation s = protocol_instance(5, 3);
  SearchOptions search = exact_search(2e-3);
  search.extent.reset();  // the setup's diameter, and the receiver order it allows
  search.threads = 1;
  search.keep_boxes = true;
  const SearchResult persisting = search_receivers(s.instance, search);
  ASSERT_TRUE(persisting.narrowed_persistently);
  ASSERT_EQ(persisting.status, SearchStatus::kAmbiguous) << persisting.brief_report();
  ASSERT_EQ(persisting.clusters.size(), 4u) << persisting.brief_report();
  for (const SearchCluster& cluster : persisting.clusters) {
    EXPECT_TRUE(verify_configuration(s.instance, cluster.representative.configuration, persisting.eps).pass);
  }
  // Four different configurations: their receivers differ by far more than the width.
  for (std::size_t a = 0; a < persisting.clusters.size(); ++a) {
    for (std::size_t b = a + 1; b < persisting.clusters.size(); ++b) {
      const Configuration& p = persisting.clusters[a].representative.configuration;
      const Configuration& q = persisting.clusters[b].representative.configuration;
      EXPECT_GT((p.receivers - q.receivers).cwiseAbs().maxCoeff(), 0.02);
    }
  }
  EXPECT_TRUE(encloses(persisting, truth_coordinates(s.instance, persisting, s.truth)));

  search.narrowing = NarrowingPersistence::kBackingOff;
  const SearchResult backing_off = search_receivers(s.instance, search);
  ASSERT_EQ(backing_off.status, SearchStatus::kUnique) << backing_off.brief_report();
  for (const SearchCluster& cluster : persisting.clusters) {
    EXPECT_TRUE(encloses(backing_off, truth_coordinates(s.instance, backing_off, cluster.representative.configuration)));
  }
}

TEST(ReceiverSearch, IllConditionedReceiversStillEnclosed) {
  SimulationOptions options;
  options.signals = 20;
  options.seed = 3;
  Simulation s = simulate(options);
  // Move receiver 4 within 0.02 of receiver 2 and recompute the times.
  s.truth.receivers.col(3) = s.truth.receivers.col(1) + Eigen::Vector2d(0.012, -0.01);
  for (int j = 0; j < s.instance.num_signals(); ++j) {
    for (int i = 0; i < s.instance.num_receivers(); ++i) {
      s.instance.times(i, j) = s.truth.emission_times(j) + (s.truth.receivers.col(i) - s.truth.sources.col(j)).norm();
    }
  }
  SearchOptions search;
  search.eps = 1e-9;
  search.width = 2e-3;
  search.keep_boxes = true;
  search.max_seconds = 5;
  const SearchResult result = search_receivers(s.instance, search);
  EXPECT_TRUE(encloses(result, truth_coordinates(s.instance, result, s.truth)));
}

TEST(ReceiverSearch, UniqueAndVerifiedOnTheBundledExample) {
  const Instance instance = read_instance(std::string(TDOA_DATA_DIR) + "/unit-disc.csv");
  SearchOptions options;
  options.width = 1e-3;
  const SearchResult result = search_receivers(instance, options);
  ASSERT_EQ(result.status, SearchStatus::kUnique) << result.brief_report();
  EXPECT_TRUE(result.clusters[0].representative.verified);
  EXPECT_LE(result.clusters[0].representative.max_residual, 1e-9);
}

// The smear of one signal from an SVD: for each three-receiver base (the first three heard) plus
// one more receiver, |v_i u_i| / sum |v| on receiver i's coordinates, with v the left null vector
// of the Jacobian rows (-u_i, 1).
std::vector<double> smear_by_svd(const std::vector<ReceiverBox>& boxes, const std::vector<int>& heard, double sx,
                                 double sy, std::size_t dims) {
  std::vector<double> expected(dims, 0.0);
  for (std::size_t extra = 3; extra < heard.size(); ++extra) {
    const int members[4] = {heard[0], heard[1], heard[2], heard[extra]};
    Eigen::Matrix<double, 4, 3> jacobian;
    Eigen::Matrix<double, 2, 4> unit;
    for (int i = 0; i < 4; ++i) {
      const ReceiverBox& b = boxes[static_cast<std::size_t>(members[i])];
      const Eigen::Vector2d u = Eigen::Vector2d(b.cx - sx, b.cy - sy).normalized();
      unit.col(i) = u;
      jacobian.row(i) << -u.x(), -u.y(), 1;
    }
    const Eigen::Vector4d v = Eigen::JacobiSVD<Eigen::MatrixXd>(jacobian, Eigen::ComputeFullU).matrixU().col(3);
    EXPECT_LT((v.transpose() * jacobian).norm(), 1e-12);
    for (int i = 0; i < 4; ++i) {
      const double weight = std::abs(v(i)) / v.cwiseAbs().sum();
      if (const int x = search::gauge_x_index(members[i]); x >= 0) expected[static_cast<std::size_t>(x)] += weight * std::abs(unit(0, i));
      if (const int y = search::gauge_y_index(members[i]); y >= 0) expected[static_cast<std::size_t>(y)] += weight * std::abs(unit(1, i));
    }
  }
  return expected;
}

// The closed-form smear (3 x 3 cofactors) against an SVD's null vectors, for signals heard by all
// of 4 or 5 receivers and by 4 of 5 (receiver 2 missing: its coordinate gets nothing).
TEST(Smear, IsTheEliminatedConditionsGradient) {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> coordinate(-1, 1);
  const std::vector<std::vector<int>> cases = {{0, 1, 2, 3}, {0, 1, 2, 3, 4}, {0, 2, 3, 4}};
  for (int trial = 0; trial < 60; ++trial) {
    const std::vector<int>& heard = cases[static_cast<std::size_t>(trial % 3)];
    const int n = heard.back() + 1;
    const std::size_t dims = static_cast<std::size_t>(2 * n - 3);
    std::vector<double> lo(dims), hi(dims);
    for (std::size_t k = 0; k < dims; ++k) lo[k] = hi[k] = coordinate(random);
    const std::vector<ReceiverBox> boxes = cell_boxes(lo, hi, n);
    const double sx = coordinate(random), sy = coordinate(random);
    SignalData signal;
    for (const int i : heard) signal.heard.push_back(i), signal.time.push_back(0), signal.range.push_back(0);
    std::vector<double> smear(dims, 0.0);
    search::add_smear(signal, boxes, sx, sy, &smear);
    const std::vector<double> expected = smear_by_svd(boxes, heard, sx, sy, dims);
    for (std::size_t k = 0; k < dims; ++k) EXPECT_NEAR(smear[k], expected[k], 1e-9) << "trial " << trial << " coordinate " << k;
    if (heard[1] == 2) {
      EXPECT_EQ(smear[0], 0.0);  // x2: receiver 2 did not hear it
    }
  }
  // Three receivers leave no condition once source and emission are eliminated.
  std::vector<double> smear(5, 0.0);
  SignalData three = signal_of({0, 0, 0});
  search::add_smear(three, cell_boxes(std::vector<double>(5, 0.3), std::vector<double>(5, 0.4), 4), 1, 1, &smear);
  EXPECT_EQ(smear, std::vector<double>(5, 0.0));
}

// A test of cells that keeps all of them and asks to bisect coordinate 1 first.
class SplitSecondCoordinate : public search::CellTest {
 public:
  explicit SplitSecondCoordinate(std::vector<search::Cell>* seen) : seen_(seen) {}
  bool may_hold_solution(search::Cell& cell, std::int64_t*) override {
    seen_->push_back(cell);
    return true;
  }
  int split_axis(const search::Cell&) override { return 1; }

 private:
  std::vector<search::Cell>* seen_;
};

// The engine bisects where the side asks while that coordinate is wider than the target, and the
// widest coordinate otherwise: the paving is the same, the order of splits is the side's.
TEST(Engine, TakesTheSidesSplitWhileItIsAboveTheWidth) {
  search::Cell root;
  root.lo = {0, 0};
  root.hi = {4, 1};
  std::vector<search::Cell> seen;
  const SearchOptions options;
  const search::Exploration result = search::explore(
      root, [&seen] { return std::make_unique<SplitSecondCoordinate>(&seen); }, options, 0.25, 1,
      std::chrono::steady_clock::now());
  ASSERT_EQ(result.leaves.size(), 16u);  // 0.5 x 0.5 each: radius 0.25
  bool first_split_second = false;
  for (const search::Cell& cell : seen) {
    EXPECT_GE(cell.hi[1] - cell.lo[1], 0.5) << "coordinate 1 split below the width";
    if (cell.lo[0] == 0 && cell.hi[0] == 4 && cell.hi[1] - cell.lo[1] == 0.5) first_split_second = true;
  }
  EXPECT_TRUE(first_split_second);  // widest-first would never make a 4 x 0.5 cell
  EXPECT_EQ(result.nodes, 31);  // 16 leaves, 15 splits
}

// Smear bisection certifies the same solution as bisecting the widest coordinate, in a quarter fewer
// nodes at least.
TEST(ReceiverSearch, SmearBisectionNeedsFewerNodes) {
  const Simulation s = twenty_signals(20000);
  SearchOptions search = exact_search(1e-3);
  search.keep_boxes = true;
  const SearchResult smear = search_receivers(s.instance, search);
  search.smear = false;
  const SearchResult widest = search_receivers(s.instance, search);
  ASSERT_EQ(smear.status, SearchStatus::kUnique) << smear.brief_report();
  ASSERT_EQ(widest.status, SearchStatus::kUnique) << widest.brief_report();
  EXPECT_TRUE(encloses(smear, truth_coordinates(s.instance, smear, s.truth)));
  EXPECT_TRUE(encloses(widest, truth_coordinates(s.instance, widest, s.truth)));
  const Box& a = smear.clusters[0].hull;
  const Box& b = widest.clusters[0].hull;
  EXPECT_TRUE((a.lower.array() <= b.upper.array()).all() && (b.lower.array() <= a.upper.array()).all());
  EXPECT_LT(4 * smear.nodes, 3 * widest.nodes) << smear.nodes << " against " << widest.nodes;  // 2,209 and 7,125
}

TEST(ReceiverSearch, CountsTheMostOpenCells) {
  const Instance instance = read_instance(std::string(TDOA_DATA_DIR) + "/unit-disc.csv");
  SearchOptions options;
  options.width = 1e-3;
  options.threads = 1;
  const SearchResult depth_first = search_receivers(instance, options);
  // One thread, depth-first: the siblings pending along the path, at most two per level.
  EXPECT_GE(depth_first.max_open, 2);
  EXPECT_LE(depth_first.max_open, 2 * 64);
  EXPECT_LT(depth_first.max_open, depth_first.nodes);
  options.strategy = SearchStrategy::kPaper;
  const SearchResult breadth_first = search_receivers(instance, options);
  // A whole level: the root's 2^5 children at least.
  EXPECT_GE(breadth_first.max_open, 32);
  EXPECT_LT(breadth_first.max_open, breadth_first.nodes);
}

// The progress reports (what `tdoa solve` prints on a terminal): nodes and time only grow, the
// cells still to test are counted (depth-first: the siblings pending along the paths;
// breadth-first: what the level has left), and no report comes after the search's own count.
TEST(ReceiverSearch, ReportsProgress) {
  const Instance instance = read_instance(std::string(TDOA_DATA_DIR) + "/unit-disc.csv");
  for (const SearchStrategy strategy : {SearchStrategy::kDefault, SearchStrategy::kPaper}) {
    std::vector<SearchProgress> reports;
    SearchOptions options;
    options.width = 1e-3;
    options.threads = 1;
    options.strategy = strategy;
    options.progress_interval = 0;  // every check of the limits
    options.progress = [&reports](const SearchProgress& p) { reports.push_back(p); };
    const SearchResult result = search_receivers(instance, options);
    ASSERT_GE(reports.size(), 10u);
    for (std::size_t k = 0; k < reports.size(); ++k) {
      EXPECT_GT(reports[k].nodes, 0);
      EXPECT_LE(reports[k].nodes, result.nodes);
      EXPECT_GE(reports[k].open_cells, 1);
      EXPECT_LE(reports[k].open_cells, result.max_open);
      EXPECT_GT(reports[k].smallest_width, 0);
      if (k == 0) continue;
      EXPECT_GE(reports[k].nodes, reports[k - 1].nodes);
      EXPECT_GE(reports[k].seconds, reports[k - 1].seconds);
      EXPECT_LE(reports[k].smallest_width, reports[k - 1].smallest_width);
    }
  }
}

// Absolute clock readings: each signal's times 1.7e9 s and more. The search works on times relative
// to each signal's first arrival, so it needs no more nodes than on the same data near zero, finds
// the same cluster, and reports emission times on the original clock that verify.
TEST(ReceiverSearch, AbsoluteClockReadingsGiveTheSameCluster) {
  const Simulation s = simulate({});
  Instance clocked = s.instance;
  Configuration truth = s.truth;
  for (int j = 0; j < clocked.num_signals(); ++j) {
    const double reading = 1.7e9 + 37.25 * j;
    clocked.times.col(j).array() += reading;
    truth.emission_times(j) += reading;
  }
  SearchOptions options;
  options.eps = 1e-6;
  options.width = 1e-3;
  options.keep_boxes = true;
  const SearchResult near_zero = search_receivers(s.instance, options);
  const SearchResult result = search_receivers(clocked, options);
  ASSERT_EQ(near_zero.status, SearchStatus::kUnique);
  ASSERT_EQ(result.status, SearchStatus::kUnique);
  EXPECT_LE(result.nodes, near_zero.nodes * 11 / 10);
  EXPECT_TRUE(encloses(result.boxes, truth_coordinates(clocked, result, truth)));
  EXPECT_LT((result.clusters[0].hull.lower - near_zero.clusters[0].hull.lower).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((result.clusters[0].hull.upper - near_zero.clusters[0].hull.upper).cwiseAbs().maxCoeff(), 2e-3);
  const Solution& representative = result.clusters[0].representative;
  EXPECT_TRUE(representative.verified) << representative.max_residual;
  EXPECT_TRUE(verify_configuration(clocked, representative.configuration, 1e-6).pass);
  EXPECT_GT(representative.configuration.emission_times.minCoeff(), 1.6e9);
}

TEST(ReceiverSearch, UnderDeterminedIsNeverUnique) {
  SimulationOptions options;
  options.signals = 4;
  options.seed = 11;
  const Simulation s = simulate(options);
  SearchOptions search;
  search.eps = 1e-9;
  search.width = 0.02;
  search.max_seconds = 30;
  const SearchResult result = search_receivers(s.instance, search);
  EXPECT_EQ(result.degrees_of_freedom, 1);
  EXPECT_NE(result.status, SearchStatus::kUnique) << result.brief_report();
}

TEST(ReceiverSearch, UnexplainableDataAreInfeasible) {
  SimulationOptions options;
  options.signals = 12;
  options.seed = 5;
  Simulation s = simulate(options);
  // Signal 3 now claims receiver 2 heard it 0.5 later than geometry allows together with the rest.
  s.instance.times(1, 3) += 0.5;
  SearchOptions search;
  search.eps = 1e-3;
  search.width = 1e-2;
  search.max_seconds = 60;
  const SearchResult result = search_receivers(s.instance, search);
  EXPECT_EQ(result.status, SearchStatus::kInfeasible) << result.brief_report();
  EXPECT_TRUE(result.clusters.empty());
}

TEST(ReceiverSearch, SameResultForEveryThreadCount) {
  SimulationOptions options;
  options.signals = 15;
  options.seed = 8;
  options.uniform_noise = 2e-4;
  const Simulation s = simulate(options);
  SearchOptions search;
  search.eps = 5e-4;
  search.width = 2e-3;
  search.keep_boxes = true;
  search.threads = 1;
  const SearchResult one = search_receivers(s.instance, search);
  search.threads = 2;
  const SearchResult two = search_receivers(s.instance, search);
  search.threads = 3;
  const SearchResult three = search_receivers(s.instance, search);
  EXPECT_EQ(one.status, two.status);
  EXPECT_EQ(one.nodes, two.nodes);
  EXPECT_EQ(one.nodes, three.nodes);
  ASSERT_EQ(one.boxes.size(), two.boxes.size());
  ASSERT_EQ(one.boxes.size(), three.boxes.size());
  for (std::size_t k = 0; k < one.boxes.size(); ++k) {
    EXPECT_EQ(one.boxes[k].lower, two.boxes[k].lower);
    EXPECT_EQ(one.boxes[k].upper, three.boxes[k].upper);
  }
  ASSERT_EQ(one.clusters.size(), two.clusters.size());
  EXPECT_EQ(one.clusters[0].hull.lower, two.clusters[0].hull.lower);
}

TEST(ReceiverSearch, NodeLimitGivesIncompleteWithOpenCells) {
  const Instance instance = read_instance(std::string(TDOA_DATA_DIR) + "/unit-disc.csv");
  SearchOptions options;
  options.width = 1e-3;
  options.max_nodes = 2000;
  const SearchResult result = search_receivers(instance, options);
  EXPECT_EQ(result.status, SearchStatus::kIncomplete);
  EXPECT_FALSE(result.open.empty());
  // The message names the limit that stopped it.
  EXPECT_EQ(result.message.rfind("stopped by the node limit (2000 nodes)", 0), 0u) << result.message;
  std::atomic<bool> cancel{true};
  options.max_nodes = 0;
  options.cancel = &cancel;
  const SearchResult cancelled = search_receivers(instance, options);
  EXPECT_EQ(cancelled.status, SearchStatus::kIncomplete);
  EXPECT_EQ(cancelled.message.rfind("stopped on request", 0), 0u) << cancelled.message;
  options.cancel = nullptr;
  options.max_seconds = 1e-6;  // the first check of the limits stops it
  const SearchResult timed = search_receivers(instance, options);
  EXPECT_EQ(timed.status, SearchStatus::kIncomplete);
  EXPECT_EQ(timed.message.rfind("stopped by the time limit (1e-06 s)", 0), 0u) << timed.message;
}

// A stopped search whose clusters do not verify (or which has none yet) offers the best fit it
// found in its smallest open cells, checked like a representative; stopped where the depth-first
// search works near the truth, that fit is the solution.
TEST(ReceiverSearch, StoppedSearchOffersTheBestConfigurationSoFar) {
  SimulationOptions simulation;
  simulation.signals = 20;
  simulation.seed = 20002;
  const Simulation s = simulate(simulation);
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 1e-3;
  options.threads = 1;  // node limits then stop at the same node
  const SearchResult full = search_receivers(s.instance, options);
  ASSERT_EQ(full.status, SearchStatus::kUnique);
  EXPECT_FALSE(full.best_so_far);  // only stopped searches offer one
  bool found_truth = false;
  for (const double share : {0.1, 0.5, 0.6, 0.7, 0.8}) {
    options.max_nodes = static_cast<std::int64_t>(share * static_cast<double>(full.nodes));
    const SearchResult result = search_receivers(s.instance, options);
    ASSERT_EQ(result.status, SearchStatus::kIncomplete) << share;
    bool cluster_verified = false;
    for (const SearchCluster& cluster : result.clusters) cluster_verified |= cluster.representative.verified;
    if (cluster_verified) {
      EXPECT_FALSE(result.best_so_far) << share;
      continue;
    }
    if (result.clusters.empty()) {
      ASSERT_TRUE(result.best_so_far) << share;
    }
    if (!result.best_so_far) continue;
    const Solution& best = *result.best_so_far;
    const VerifyReport report = verify_configuration(s.instance, best.configuration, 1e-9);
    EXPECT_EQ(best.verified, report.pass) << share;
    EXPECT_DOUBLE_EQ(best.max_residual, report.max_residual) << share;
    for (const SearchCluster& cluster : result.clusters) {
      EXPECT_LT(best.max_residual, cluster.representative.max_residual) << share;
    }
    ASSERT_TRUE(best.box) << share;
    bool from_open = false;
    for (const Box& cell : result.open) from_open |= cell.lower == best.box->lower && cell.upper == best.box->upper;
    EXPECT_TRUE(from_open) << share;
    EXPECT_FALSE(best.note.empty());
    // The result file lists it after the clusters' representatives.
    const Result file = result.to_result(s.instance);
    ASSERT_EQ(file.solutions.size(), result.clusters.size() + 1);
    EXPECT_EQ(file.solutions.back().note, best.note);
    if (best.verified) {
      const Eigen::VectorXd x = search_variables_of(s.instance, result, best.configuration);
      EXPECT_LT((x - truth_coordinates(s.instance, result, s.truth)).cwiseAbs().maxCoeff(), 1e-6) << share;
      found_truth = true;
    }
  }
  EXPECT_TRUE(found_truth);
}

// A stopped breadth-first search reports what is undecided coarsely (a cell whose children were
// not all tested, as one box), and still covers the truth: with solution boxes and open cells
// together.
TEST(ReceiverSearch, StoppedPaperStrategyReportsFewOpenCellsThatCoverTheTruth) {
  SimulationOptions simulation;
  simulation.signals = 5;
  simulation.seed = 5097;
  const Simulation s = simulate(simulation);
  for (const std::int64_t limit : {5000, 40000, 150000}) {
    SearchOptions options;
    options.eps = 1e-9;
    options.width = 1e-3;
    options.strategy = SearchStrategy::kPaper;
    options.max_nodes = limit;
    options.keep_boxes = true;
    const SearchResult result = search_receivers(s.instance, options);
    ASSERT_EQ(result.status, SearchStatus::kIncomplete) << limit;
    EXPECT_FALSE(result.open.empty());
    // Listing each stopped cell's 2^5 children instead would give more open boxes than nodes.
    EXPECT_LE(static_cast<std::int64_t>(result.open.size()), result.nodes) << limit;
    EXPECT_TRUE(encloses(result, truth_coordinates(s.instance, result, s.truth))) << limit;
  }
}

// The memory limit counts what a breadth-first level holds: each cell to be split with its
// per-signal memory (at m = 20, without the narrowing's slots, about 750 bytes, where a bare box of
// 5 coordinates takes 144). A limit of 2 MB stops the paper strategy once a level holds about
// 2,800 such cells, and what it leaves still covers the truth.
TEST(ReceiverSearch, PaperStrategyStopsAtTheMemoryItsCellsHold) {
  const Simulation s = twenty_signals(20085);
  SearchOptions options;
  options.eps = 1e-9;
  options.width = 1e-3;
  options.strategy = SearchStrategy::kPaper;
  options.keep_boxes = true;
  options.max_nodes = 200000;
  options.max_memory = 2 << 20;
  const SearchResult result = search_receivers(s.instance, options);
  ASSERT_EQ(result.status, SearchStatus::kIncomplete);
  // (865 nodes here; counting bare boxes of 144 bytes, it ran to 4,417.)
  EXPECT_LT(result.nodes, 2000) << result.brief_report();
  EXPECT_TRUE(encloses(result, truth_coordinates(s.instance, result, s.truth)));
  options.max_memory = 64 << 20;  // room for about 90,000 cells: the search goes further
  const SearchResult roomier = search_receivers(s.instance, options);
  EXPECT_GT(roomier.nodes, result.nodes) << roomier.brief_report();
}

TEST(ReceiverSearch, ValidatesOptions) {
  const Instance instance = read_instance(std::string(TDOA_DATA_DIR) + "/room.csv");  // 3-D
  EXPECT_NE(SearchOptions{}.validate(instance).find("plane"), std::string::npos);
  EXPECT_THROW(search_receivers(instance, {}), std::invalid_argument);
}

}  // namespace
}  // namespace tdoa

namespace tdoa {
namespace {

// eps auto: whatever it reports is backed. On exact data the way up ends at once with a
// representative verified at rounding level; the way down must not claim more than it proved.
TEST(BestFit, ReportsOnlyWhatItProved) {
  SimulationOptions options;
  options.signals = 20;
  options.seed = 1;  // data/unit-disc.csv: a quick search
  const Simulation s = simulate(options);
  BestFitOptions fit_options;
  fit_options.search.max_seconds = 5;
  fit_options.max_searches = 4;
  const BestFitResult fit = fit_eps(s.instance, fit_options);
  ASSERT_GT(fit.eps_hi, 0) << fit.message;
  EXPECT_LE(fit.eps_hi, 1e-12);
  bool verified = false;
  for (const SearchCluster& cluster : fit.at_hi.clusters) {
    verified = verified || (cluster.representative.verified &&
                            verified_explains(s.instance, cluster.representative.configuration, fit.eps_hi));
  }
  EXPECT_TRUE(verified);
  if (fit.bracketed) {
    EXPECT_LT(fit.eps_lo, fit.eps_hi);
  } else {
    EXPECT_FALSE(fit.message.empty());
  }
  EXPECT_LE(fit.searches, 4);
}

// eps auto on jittered data: the way up verifies the minimax fit, whose max residual is well
// below the least-squares fit's, and the way down proves eps below it infeasible, with boxes
// finer than the width the user gave. (Before 2026-12-18 the first probe that neither excluded
// nor verified ended it, at a relative gap of 0.75 on this seed.)
TEST(BestFit, BracketsTheOptimumOfJitteredData) {
  SimulationOptions options;
  options.signals = 20;
  options.seed = 20001;
  options.uniform_noise = 5e-4;
  const Simulation s = simulate(options);
  Configuration least_squares = to_gauge_frame(s.truth);
  refine_configuration(s.instance, &least_squares);
  const double least_squares_max = verify_configuration(s.instance, least_squares, 1).max_residual;
  BestFitOptions fit_options;
  fit_options.search.width = 1e-3;
  fit_options.max_searches = 4;  // up, a quarter of eps_hi, then two bisections
  const BestFitResult fit = fit_eps(s.instance, fit_options);
  ASSERT_TRUE(fit.bracketed) << fit.message;
  EXPECT_EQ(fit.searches, 4);
  EXPECT_LT(fit.eps_hi, 0.8 * least_squares_max);
  EXPECT_LT(fit.eps_lo, fit.eps_hi);
  EXPECT_LT((fit.eps_hi - fit.eps_lo) / fit.eps_hi, 0.3) << fit.message;
  bool verified = false;
  for (const SearchCluster& cluster : fit.at_hi.clusters) {
    verified = verified || (cluster.representative.verified && cluster.representative.max_residual == fit.eps_hi &&
                            verified_explains(s.instance, cluster.representative.configuration, fit.eps_hi));
  }
  EXPECT_TRUE(verified);
}

// Just below the best fit, narrowing every small cell (as fit_eps's probes do) proves the data
// unexplainable in a few thousand nodes; backing off where a round gains nothing (the default,
// which saves time where solutions are) leaves the proof unfinished many times later.
// A probe of fit_eps at `share` of eps_hi, held to 40,000 nodes: boxes a quarter of its
// distance to eps_hi, one thread, narrowing persistently.
SearchOptions probe_below(double eps_hi, double share) {
  SearchOptions search;
  search.eps = share * eps_hi;
  search.width = 0.25 * (eps_hi - *search.eps);
  search.threads = 1;
  search.max_nodes = 40000;
  search.narrowing = NarrowingPersistence::kPersistent;
  return search;
}

TEST(BestFit, PersistentNarrowingProvesJustBelowTheOptimum) {
  const Simulation s = jittered_unit_disc(8, 8001);
  Configuration best = s.truth;
  const double eps_hi = refine_max_residual(s.instance, &best).final_max;
  ASSERT_TRUE(verify_configuration(s.instance, best, eps_hi * (1 + 1e-9)).pass);
  SearchOptions search = probe_below(eps_hi, 0.99);
  const SearchResult persistent = search_receivers(s.instance, search);
  EXPECT_EQ(persistent.status, SearchStatus::kInfeasible) << persistent.brief_report();
  search.narrowing = NarrowingPersistence::kBackingOff;
  const SearchResult backing_off = search_receivers(s.instance, search);
  EXPECT_EQ(backing_off.status, SearchStatus::kIncomplete) << backing_off.brief_report();
}

// The joint check of the narrowing iterates while its weights approach a separation: just below
// the optimum the separation creeps up to 1 over a hundred rounds or more. On the m = 20 instance
// of seed 20006 the probe at 0.998 of eps_hi is proven in about 9,400 nodes; with the joint
// check stopped at 40 rounds, as before, it took 191,000.
TEST(BestFit, JointCheckIteratesWhileItApproachesASeparation) {
  const Simulation s = jittered_unit_disc(20, 20006);
  // eps_hi as fit_eps finds it: the representative of a search at the simulated noise's eps,
  // refined for its largest residual (from the truth that refinement ends at another, higher,
  // local optimum).
  SearchOptions search;
  search.width = 1e-3;
  search.threads = 1;
  const SearchResult found = search_receivers(s.instance, search);
  ASSERT_EQ(found.clusters.size(), 1u) << found.brief_report();
  Configuration best = found.clusters[0].representative.configuration;
  const double eps_hi = refine_max_residual(s.instance, &best).final_max;
  ASSERT_TRUE(verify_configuration(s.instance, best, eps_hi * (1 + 1e-9)).pass);
  const SearchResult result = search_receivers(s.instance, probe_below(eps_hi, 0.998));
  EXPECT_EQ(result.status, SearchStatus::kInfeasible) << result.brief_report();
}

// fit_eps's probes narrow persistently: with each search held to 40,000 nodes they bracket the
// m = 8 instance above to a relative gap of 0.005 (the probe at 0.99 of eps_hi alone takes
// about 185,000 nodes when narrowing backs off).
TEST(BestFit, ProbesNarrowPersistently) {
  const Simulation s = jittered_unit_disc(8, 8001);
  BestFitOptions fit_options;
  fit_options.search.width = 1e-3;
  fit_options.search.threads = 1;
  fit_options.search.max_nodes = 40000;
  fit_options.relative_gap = 0.005;
  const BestFitResult fit = fit_eps(s.instance, fit_options);
  EXPECT_TRUE(fit.closed) << fit.message;
  EXPECT_LE((fit.eps_hi - fit.eps_lo) / fit.eps_hi, 0.005) << fit.message;
}

// max_seconds bounds the whole bracketing, not each search: with a gap it cannot close (1e-9)
// and searches enough for a minute or more of ever finer probes, a 1 s budget ends it within a
// few seconds, with the bracket proven so far and the reason. (Applied per search, as before
// 2026-12-18, up to 40 searches of up to 1 s each would run.)
TEST(BestFit, TimeLimitBoundsTheWholeBracketing) {
  SimulationOptions options;
  options.signals = 20;
  options.seed = 20001;
  options.uniform_noise = 5e-4;
  const Simulation s = simulate(options);
  BestFitOptions fit_options;
  fit_options.search.width = 1e-3;
  fit_options.search.max_seconds = 1;
  fit_options.relative_gap = 1e-9;
  const auto started = std::chrono::steady_clock::now();
  const BestFitResult fit = fit_eps(s.instance, fit_options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_LT(seconds, 10.0);
  EXPECT_FALSE(fit.closed);
  EXPECT_LT(fit.searches, fit_options.max_searches);
  // What it proved so far holds (how far it got within 1 s depends on the machine: a sanitized
  // build may not finish the first search): an eps_hi is that of a verified configuration (a
  // representative, or a stopped search's best so far).
  if (fit.eps_hi > 0) {
    std::vector<Configuration> found;
    for (const SearchCluster& cluster : fit.at_hi.clusters) found.push_back(cluster.representative.configuration);
    if (fit.at_hi.best_so_far) found.push_back(fit.at_hi.best_so_far->configuration);
    bool verified = false;
    for (const Configuration& c : found) verified = verified || verify_configuration(s.instance, c, fit.eps_hi).pass;
    EXPECT_TRUE(verified) << fit.message;
  }
  EXPECT_TRUE(fit.message.find("stopped by a limit") != std::string::npos ||
              fit.message.find("time limit") != std::string::npos)
      << fit.message;
}

}  // namespace
}  // namespace tdoa
