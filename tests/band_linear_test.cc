// The linear relaxation of one signal over a box of sources (src/search/band_linear.h): it never
// certifies a box empty that holds a source explaining the signal (brute force on a grid), and it
// certifies thin gaps that the box test of all receivers (band_kernel.h) cannot.
// Compiled with -frounding-math: it evaluates the certificate in interval arithmetic.
#include "search/band_linear.h"
#include "search/interval.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace tdoa::search {
namespace {

using kernel::DoubleOps;
using kernel::Member;

Member<double> member(double cx, double cy, double half, double range, double tau) {
  const double radius = std::nextafter(half * std::sqrt(2.0), std::numeric_limits<double>::infinity());
  return {cx, cy, cx - half, cx + half, cy - half, cy + half, range, tau, radius};
}

struct SourceBox {
  double x_lo, x_hi, y_lo, y_hi;
};

// Double precision says empty, and the interval re-check of its three half-planes agrees.
bool certified_empty(const std::vector<Member<double>>& members, const SourceBox& b) {
  const int k = static_cast<int>(members.size());
  kernel::LinearPiece<DoubleOps, double> guess;
  kernel::linear_relaxation<DoubleOps, double>(members.data(), k, b.x_lo, b.x_hi, b.y_lo, b.y_hi, &guess);
  kernel::Farkas farkas;
  if (!kernel::clip_is_empty(guess, &farkas)) return false;
  CGAL::Protect_FPU_rounding<true> protect;
  std::vector<Member<Interval>> enclosed;
  for (const Member<double>& m : members) {
    enclosed.push_back({Interval(m.cx), Interval(m.cy), Interval(m.x_lo), Interval(m.x_hi), Interval(m.y_lo),
                        Interval(m.y_hi), Interval(m.d), Interval(m.tau), Interval(m.radius)});
  }
  kernel::LinearPiece<IntervalOps, Interval> piece;
  kernel::linear_relaxation<IntervalOps, Interval>(enclosed.data(), k, b.x_lo, b.x_hi, b.y_lo, b.y_hi, &piece);
  const bool excluded = kernel::farkas_excludes(piece, farkas);
  // The certificate's shortcut, which builds only the three half-planes named, decides alike.
  const bool shortcut =
      kernel::linear_excludes<IntervalOps, Interval>(enclosed, k, b.x_lo, b.x_hi, b.y_lo, b.y_hi, farkas);
  EXPECT_EQ(shortcut, excluded);
  return excluded;
}

// The exact condition at one source: some emission fits every receiver somewhere in its box.
bool explains(const std::vector<Member<double>>& members, double x, double y) {
  double latest = -std::numeric_limits<double>::infinity(), earliest = -latest;
  for (const Member<double>& m : members) {
    const double gx = std::max({m.x_lo - x, x - m.x_hi, 0.0}), gy = std::max({m.y_lo - y, y - m.y_hi, 0.0});
    const double fx = std::max(m.x_hi - x, x - m.x_lo), fy = std::max(m.y_hi - y, y - m.y_lo);
    latest = std::max(latest, m.d - m.tau - std::hypot(fx, fy));
    earliest = std::min(earliest, m.d + m.tau - std::hypot(gx, gy));
  }
  return latest <= earliest;
}

bool brute_force_explains(const std::vector<Member<double>>& members, const SourceBox& b) {
  constexpr int kSteps = 120;
  for (int i = 0; i <= kSteps; ++i) {
    for (int j = 0; j <= kSteps; ++j) {
      if (explains(members, b.x_lo + (b.x_hi - b.x_lo) * i / kSteps, b.y_lo + (b.y_hi - b.y_lo) * j / kSteps)) {
        return true;
      }
    }
  }
  return false;
}

// The box test of band_kernel.h on the same box of sources.
bool box_test_empty(const std::vector<Member<double>>& members, const SourceBox& b) {
  return kernel::spread_is_empty<DoubleOps, double>(members, static_cast<int>(members.size()), b.x_lo, b.x_hi,
                                                    b.y_lo, b.y_hi);
}

TEST(LinearRelaxation, NeverCertifiesAnExplainableBoxEmptyAndSeesThinGaps) {
  std::mt19937 engine(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  const double tau = 1e-9;
  int certified = 0, thin_gaps = 0, explainable = 0;
  for (int trial = 0; trial < 600; ++trial) {
    // Receiver 1 at the origin (a point), three more in small boxes; a box of sources around a
    // source S about a unit away.
    std::vector<std::array<double, 3>> receivers = {{0, 0, 0}};
    for (int i = 1; i < 4; ++i) receivers.push_back({unit(engine), unit(engine), 0.01 * std::abs(unit(engine))});
    const double sx = 1.5 * unit(engine), sy = 1.5 * unit(engine);
    const double half = 0.002 + 0.03 * std::abs(unit(engine));
    const SourceBox box{sx - half * (1 + unit(engine)) / 2, sx + half * (1 + unit(engine)) / 2,
                        sy - half * (1 + unit(engine)) / 2, sy + half * (1 + unit(engine)) / 2};
    // Ranges from S and receiver positions inside their boxes; odd trials move one range a
    // little, which often leaves a thin gap.
    const double emission = unit(engine);
    std::vector<Member<double>> members;
    for (std::size_t i = 0; i < receivers.size(); ++i) {
      const auto& [cx, cy, h] = receivers[i];
      const double mx = cx + h * unit(engine), my = cy + h * unit(engine);
      double range = emission + std::hypot(mx - sx, my - sy);
      if (trial % 2 == 1 && i == 1 + static_cast<std::size_t>(trial) % 3) range += 0.01 * unit(engine);
      members.push_back(member(cx, cy, h, range, tau));
    }
    const bool empty = certified_empty(members, box);
    const bool seen = brute_force_explains(members, box);
    if (trial % 2 == 0) {
      ASSERT_TRUE(seen) << "trial " << trial;  // S itself explains it
    }
    if (seen) {
      ++explainable;
      EXPECT_FALSE(empty) << "trial " << trial << ": a source in the box explains the signal";
    }
    if (empty) {
      ++certified;
      if (!box_test_empty(members, box)) ++thin_gaps;
    }
  }
  EXPECT_GT(explainable, 300);
  EXPECT_GT(certified, 40);
  EXPECT_GT(thin_gaps, 20);  // decided only by the relaxation
}

// plane_pair inverts the order in which linear_relaxation lays out the pairs' half-planes.
TEST(LinearRelaxation, PlanePairNamesTheReceiversOfEachHalfPlane) {
  for (int k = 2; k <= kernel::kMaxLinearMembers; ++k) {
    int plane = 4;
    for (int i = 0; i < k; ++i) {
      for (int l = 0; l < k; ++l) {
        if (i == l) continue;
        int pi = -1, pl = -1;
        kernel::plane_pair(plane++, k, &pi, &pl);
        EXPECT_EQ(pi, i) << "k " << k;
        EXPECT_EQ(pl, l) << "k " << k;
      }
    }
  }
}

// A half-plane that alone leaves nothing of the box is combined with the two sides facing it,
// whatever its orientation, and that combination excludes the box in intervals too.
TEST(LinearRelaxation, OneHalfPlaneAloneExcludesTheBox) {
  CGAL::Protect_FPU_rounding<true> protect;
  for (const double ax : {-0.6, 0.0, 0.8}) {
    for (const double ay : {-0.7, 0.0, 0.5}) {
      if (ax == 0 && ay == 0) continue;
      for (const double gap : {1e-9, 0.3}) {
        kernel::LinearPiece<DoubleOps, double> piece;
        piece.s0x = 1, piece.s0y = 2, piece.hx = 0.5, piece.hy = 0.25;
        piece.planes[0] = {0, -1, 0.25}, piece.planes[1] = {1, 0, 0.5};
        piece.planes[2] = {0, 1, 0.25}, piece.planes[3] = {-1, 0, 0.5};
        piece.planes[4] = {1, 1, 10};  // leaves the whole box
        // a . delta <= b with b below the least value of a . delta over the box by `gap`.
        piece.planes[5] = {ax, ay, -(std::abs(ax) * 0.5 + std::abs(ay) * 0.25) - gap};
        piece.count = 6;
        kernel::Farkas farkas;
        ASSERT_TRUE(kernel::clip_is_empty(piece, &farkas)) << ax << " " << ay << " " << gap;
        EXPECT_EQ(farkas.c, 5);
        kernel::LinearPiece<IntervalOps, Interval> enclosed;
        enclosed.hx = Interval(piece.hx), enclosed.hy = Interval(piece.hy);
        for (int c = 0; c < piece.count; ++c) {
          const kernel::HalfPlane<double>& h = piece.planes[c];
          enclosed.planes[c] = {Interval(h.ax), Interval(h.ay), Interval(h.b)};
        }
        EXPECT_TRUE(kernel::farkas_excludes(enclosed, farkas)) << ax << " " << ay << " " << gap;
      }
    }
  }
}

// A combination naming half-planes that do not exist certifies nothing.
TEST(LinearRelaxation, ExcludesNothingWithHalfPlanesOutOfRange) {
  CGAL::Protect_FPU_rounding<true> protect;
  const std::vector<Member<Interval>> members(3, {Interval(0), Interval(0), Interval(0), Interval(0), Interval(0),
                                                  Interval(0), Interval(0), Interval(0), Interval(0)});
  for (const kernel::Farkas& f : {kernel::Farkas{3, 0, 1, 1, 1}, kernel::Farkas{10, 0, 1, 1, 1},
                                  kernel::Farkas{4, -1, 1, 1, 1}, kernel::Farkas{4, 0, 10, 1, 1}}) {
    const bool excluded = kernel::linear_excludes<IntervalOps, Interval>(members, 3, 1, 2, 1, 2, f);
    EXPECT_FALSE(excluded);
  }
}

// upward_sqrt, the certificates' square root: it encloses the exact root of every end, however
// close to a double the root is, and is as tight as CGAL's (which switches the rounding mode) or
// one double below it at the lower end. Checked exactly under directed rounding: L^2 <= x holds
// exactly iff the rounded-up L * L is at most x, and U^2 >= x iff the rounded-down U * U is at
// least x.
TEST(UpwardSqrt, EnclosesTheExactRootOfEveryEnd) {  // and upward_sqrt2, two at once
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> mantissa(1, 2);
  std::uniform_int_distribution<int> exponent(-1070, 1020);
  std::vector<double> values = {0.0, 1.0, 2.0, 4.0, 0.25, 9.0, 1e-320, std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max()};
  for (int i = 0; i < 20000; ++i) values.push_back(std::ldexp(mantissa(random), exponent(random)));
  for (int i = 1; i < 2000; ++i) values.push_back(static_cast<double>(i) * i);  // perfect squares
  CGAL::Protect_FPU_rounding<true> protect;
  for (const double x : values) {
    const Interval root = upward_sqrt(Interval(x));
    const double lower = root.inf(), upper = root.sup();
    EXPECT_LE(lower * lower, x) << x;       // rounded up: the exact square is at most x
    EXPECT_GE(-((-upper) * upper), x) << x;  // rounded down: the exact square is at least x
    const Interval reference = CGAL::sqrt(Interval(x));
    EXPECT_EQ(upper, reference.sup()) << x;
    EXPECT_TRUE(lower == reference.inf() || lower == std::nextafter(reference.inf(), 0.0)) << x;
    // The packed pair gives the same ends as one at a time.
    Interval first, second;
    upward_sqrt2(Interval(x), Interval(0.5 * x, x), &first, &second);
    EXPECT_EQ(first.inf(), lower) << x;
    EXPECT_EQ(first.sup(), upper) << x;
    EXPECT_EQ(second.inf(), upward_sqrt(Interval(0.5 * x)).inf()) << x;
    EXPECT_EQ(second.sup(), upper) << x;
  }
  // An interval of several doubles, and one reaching below zero.
  const Interval wide = upward_sqrt(Interval(2.0, 3.0));
  EXPECT_LE(wide.inf() * wide.inf(), 2.0);
  EXPECT_GE(-((-wide.sup()) * wide.sup()), 3.0);
  EXPECT_EQ(upward_sqrt(Interval(-1.0, 4.0)).inf(), 0.0);
}

// The spread test of a box of sources in double precision takes two receivers at a time from a
// pointer to members (band_kernel.h); from any other container it goes receiver by receiver and
// stops at the first that decides. Both must agree everywhere, for odd and even counts, with and
// without a reach (the packed one is what the search uses, the other what it certifies with).
TEST(SpreadTest, PackedAndReceiverByReceiverAgree) {
  std::mt19937 engine(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  int empty = 0, kept = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int k = 2 + trial % 5;
    const double sx = unit(engine), sy = unit(engine);
    std::vector<Member<double>> members;
    for (int i = 0; i < k; ++i) {
      const double cx = unit(engine), cy = unit(engine), half = 0.05 * std::abs(unit(engine));
      const double range = std::hypot(cx - sx, cy - sy) + 0.1 * unit(engine);
      members.push_back(member(cx, cy, half, range, 1e-3));
      if (trial % 3 == 0) members.back().reach = 1.2;
    }
    const double half = 0.2 * std::abs(unit(engine));
    const double x_lo = sx - half, x_hi = sx + half, y_lo = sy - 0.5 * half, y_hi = sy + half;
    const Member<double>* pointer = members.data();
    const bool packed = kernel::spread_is_empty<DoubleOps, double>(pointer, k, x_lo, x_hi, y_lo, y_hi);
    const bool one_by_one = kernel::spread_is_empty<DoubleOps, double>(members, k, x_lo, x_hi, y_lo, y_hi);
    ASSERT_EQ(packed, one_by_one) << "trial " << trial;
    (packed ? empty : kept) += 1;
  }
  EXPECT_GT(empty, 500);
  EXPECT_GT(kept, 500);
}

}  // namespace
}  // namespace tdoa::search
