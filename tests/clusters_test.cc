// Grouping solution boxes into clusters, against the all-pairs definition.
#include "search/clusters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace tdoa::search {
namespace {

// Components by comparing every pair: the definition connected_boxes must reproduce.
std::vector<int> all_pairs_components(const std::vector<Box>& boxes, double tolerance) {
  const std::size_t n = boxes.size();
  std::vector<int> label(n);
  std::iota(label.begin(), label.end(), 0);
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = 0; b < n; ++b) {
        bool touch = true;
        for (Eigen::Index k = 0; k < boxes[a].lower.size(); ++k) {
          touch = touch && boxes[a].lower(k) <= boxes[b].upper(k) + tolerance &&
                  boxes[b].lower(k) <= boxes[a].upper(k) + tolerance;
        }
        if (touch && label[b] < label[a]) label[a] = label[b], changed = true;
      }
    }
  }
  return label;
}

// Boxes of widths spread over several orders of magnitude (as narrowing leaves them), many of
// them crowded into few grid buckets, in `dims` dimensions.
std::vector<Box> random_boxes(std::mt19937_64& random, int count, int dims) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Box> boxes;
  for (int i = 0; i < count; ++i) {
    Box box{Eigen::VectorXd(dims), Eigen::VectorXd(dims)};
    const double size = 0.05 * std::pow(10.0, -4 * unit(random));
    const bool crowded = unit(random) < 0.5;
    for (int k = 0; k < dims; ++k) {
      const double centre = crowded ? 0.5 + 0.02 * unit(random) : unit(random);
      const double half = size * (0.2 + unit(random));
      box.lower(k) = centre - half, box.upper(k) = centre + half;
    }
    boxes.push_back(box);
  }
  return boxes;
}

TEST(ConnectedBoxes, MatchesAllPairsOnCrowdedBoxesOfManySizes) {
  std::mt19937_64 random(3);
  // 9 and 12: only seven coordinates are bucketed; a tolerance of 0.1, wider than every box, puts
  // most boxes in few buckets and lets whole buckets join (the in-bucket shortcut).
  for (const int dims : {1, 2, 5, 9, 12}) {
    for (const double tolerance : {0.0, 1e-3, 2e-2, 0.1}) {
      const std::vector<Box> boxes = random_boxes(random, 400, dims);
      const std::vector<std::vector<int>> groups = connected_boxes(boxes, tolerance);
      const std::vector<int> label = all_pairs_components(boxes, tolerance);
      std::vector<int> seen(boxes.size(), 0);
      std::size_t previous = boxes.size();
      for (const std::vector<int>& group : groups) {
        ASSERT_FALSE(group.empty());
        EXPECT_LE(group.size(), previous) << "largest first";
        previous = group.size();
        EXPECT_TRUE(std::is_sorted(group.begin(), group.end()));
        for (const int i : group) {
          ++seen[static_cast<std::size_t>(i)];
          EXPECT_EQ(label[static_cast<std::size_t>(i)], label[static_cast<std::size_t>(group[0])])
              << "dims " << dims << " tolerance " << tolerance;
        }
      }
      // Every box in exactly one group, and as many groups as components.
      EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
      std::vector<int> distinct = label;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      EXPECT_EQ(groups.size(), distinct.size()) << "dims " << dims << " tolerance " << tolerance;
    }
  }
}

TEST(ConnectedBoxes, TouchingWithinTheToleranceOnlyInEveryCoordinate) {
  const auto box = [](double x0, double x1, double y0, double y1) {
    Box b{Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
    return b;
  };
  // A chain joined by gaps of 0.5e-3 (within 1e-3), and a box 2e-3 away in y only.
  const std::vector<Box> boxes = {box(0, 1, 0, 1), box(1.0005, 2, 0, 1), box(2.0005, 3, 0.5, 1.5),
                                  box(0, 1, 1.002, 2)};
  const std::vector<std::vector<int>> groups = connected_boxes(boxes, 1e-3);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(groups[1], (std::vector<int>{3}));
  EXPECT_TRUE(connected_boxes({}, 1e-3).empty());
}

// A 5-dimensional lattice of boxes whose gaps equal the tolerance exactly (dyadic, so no rounding)
// is one cluster; with gaps one step wider, every box is alone. The gaps sit on bucket faces,
// where skipping neighbours whose faces no box reaches must not lose a pair.
TEST(ConnectedBoxes, LatticeWithGapsAtTheToleranceExactly) {
  const double width = 0.25, gap = 0.125;
  for (const double extra : {0.0, 1.0 / 1024}) {
    std::vector<Box> boxes;
    for (int code = 0; code < 243; ++code) {
      Box box{Eigen::VectorXd(5), Eigen::VectorXd(5)};
      for (int k = 0, rest = code; k < 5; ++k, rest /= 3) {
        box.lower(k) = (rest % 3) * (width + gap + extra) - 1.0;
        box.upper(k) = box.lower(k) + width;
      }
      boxes.push_back(box);
    }
    const std::vector<std::vector<int>> groups = connected_boxes(boxes, gap);
    EXPECT_EQ(groups.size(), extra == 0 ? 1u : 243u) << "extra " << extra;
  }
}

}  // namespace
}  // namespace tdoa::search
