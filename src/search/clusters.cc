#include "search/clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

namespace tdoa::search {
namespace {

int find(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

bool touching(const Box& a, const Box& b, double tolerance) {
  for (Eigen::Index k = 0; k < a.lower.size(); ++k) {
    if (a.lower(k) > b.upper(k) + tolerance || b.lower(k) > a.upper(k) + tolerance) return false;
  }
  return true;
}

// Joins the components of a and b under the smaller root, which keeps the size of the union.
void unite(std::vector<int>& parent, std::vector<int>& size, int a, int b) {
  const int ra = find(parent, a), rb = find(parent, b);
  if (ra == rb) return;
  const auto root = static_cast<std::size_t>(std::min(ra, rb)), joined = static_cast<std::size_t>(std::max(ra, rb));
  parent[joined] = static_cast<int>(root);
  size[root] += size[joined];
}

// Hash of a bucket's integer coordinates. Collisions only cost a comparison of coordinates; the
// final mix spreads the high bits into the low ones, which index the table.
std::uint64_t bucket_hash(const std::int64_t* key, int dims) {
  std::uint64_t h = 1469598103934665603ull;
  for (int k = 0; k < dims; ++k) h = (h ^ static_cast<std::uint64_t>(key[k])) * 1099511628211ull;
  h ^= h >> 32;
  h *= 0x9e3779b97f4a7c15ull;
  return h ^ (h >> 29);
}

}  // namespace

// Boxes are bucketed on a grid whose cells are at least as wide as any box in each coordinate,
// so a box can touch only boxes in its own or an adjacent bucket: 3^d lookups per bucket instead of
// comparing all pairs. Above kMaxGridDims coordinates only the kMaxGridDims in which the boxes
// spread over the most cells are bucketed (a box still touches only boxes in adjacent buckets of
// those); the sweep along one coordinate used before compared most pairs of a cluster that is wide
// in cells, which took seconds per call on 30,000 boxes of the 9-dimensional sender side.
constexpr int kMaxGridDims = 7;

std::vector<std::vector<int>> connected_boxes(const std::vector<Box>& boxes, double tolerance) {
  const int count = static_cast<int>(boxes.size());
  std::vector<int> parent(static_cast<std::size_t>(count));
  std::vector<int> size(static_cast<std::size_t>(count), 1);  // of each component, at its root
  std::iota(parent.begin(), parent.end(), 0);
  if (count == 0) return {};
  const int all_dims = static_cast<int>(boxes[0].lower.size());
  Eigen::VectorXd cell = Eigen::VectorXd::Zero(all_dims), origin = boxes[0].lower, top = boxes[0].upper;
  for (const Box& box : boxes) {
    cell = cell.cwiseMax(box.upper - box.lower);
    origin = origin.cwiseMin(box.lower);
    top = top.cwiseMax(box.upper);
  }
  const Eigen::VectorXd widest = cell;
  cell.array() += 2 * tolerance;
  cell = cell.cwiseMax(Eigen::VectorXd::Constant(all_dims, 1e-300));
  // The bucketed coordinates: all of them, or those spreading over the most cells.
  std::vector<int> axes(static_cast<std::size_t>(all_dims));
  std::iota(axes.begin(), axes.end(), 0);
  if (all_dims > kMaxGridDims) {
    const Eigen::VectorXd spread = ((top - origin).array() / cell.array()).matrix();
    std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return spread(a) > spread(b); });
    axes.resize(kMaxGridDims);
  }
  const int dims = static_cast<int>(axes.size());

  // Buckets, then neighbouring buckets pairwise: a bucket is looked up 3^d / 2 times instead of
  // every box doing so, and a pair of buckets already known to lie in one component is skipped
  // without comparing their boxes (millions of boxes pave a solution set with noisy data).
  struct Bucket {
    std::vector<int> members;
    int whole = -1;  // a member whose component holds every member, if one does
  };
  std::vector<Bucket> buckets;
  // Buckets' integer coordinates, `dims` per bucket in one array, and an open-addressing hash
  // table over them (slot: bucket index or -1; a power of two at least twice the boxes, probed
  // linearly): a million boxes make as many buckets, each looked up 3^d / 2 times, and vectors
  // per bucket, per hash or a node-based map cost most of the time.
  std::vector<std::int64_t> keys;
  std::size_t slots = 16;
  while (slots < 2 * static_cast<std::size_t>(count)) slots *= 2;
  std::vector<int> table(slots, -1);
  const std::size_t mask = slots - 1;
  // The slot holding the bucket with this key, or the empty slot where it would go.
  const auto slot_of = [&](const std::int64_t* key, std::uint64_t hash) {
    for (std::size_t at = static_cast<std::size_t>(hash) & mask;; at = (at + 1) & mask) {
      const int b = table[at];
      if (b < 0 || std::equal(key, key + dims, keys.data() + static_cast<std::ptrdiff_t>(b) * dims)) return at;
    }
  };
  const auto lookup = [&](const std::int64_t* key, std::uint64_t hash) { return table[slot_of(key, hash)]; };
  std::vector<std::int64_t> key(static_cast<std::size_t>(dims));
  for (int i = 0; i < count; ++i) {
    for (int k = 0; k < dims; ++k) {
      const int axis = axes[static_cast<std::size_t>(k)];
      key[static_cast<std::size_t>(k)] = static_cast<std::int64_t>(
          std::floor((boxes[static_cast<std::size_t>(i)].lower(axis) - origin(axis)) / cell(axis)));
    }
    const std::size_t at = slot_of(key.data(), bucket_hash(key.data(), dims));
    int found = table[at];
    if (found < 0) {
      found = table[at] = static_cast<int>(buckets.size());
      buckets.emplace_back();
      keys.insert(keys.end(), key.begin(), key.end());
    }
    buckets[static_cast<std::size_t>(found)].members.push_back(i);
  }
  // Each bucket's hull, `all_dims` lower and upper ends per bucket: only the boxes of a bucket
  // that touch a neighbour's hull can touch its boxes (with a tolerance as wide as the boxes, most
  // neighbouring buckets of a wide cluster share few touching pairs, and the scans of every pair
  // of their boxes took most of the time).
  const std::size_t stride = static_cast<std::size_t>(all_dims);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> hull_lo(buckets.size() * stride, kInfinity), hull_hi(buckets.size() * stride, -kInfinity);
  for (std::size_t b = 0; b < buckets.size(); ++b) {
    double* lo = hull_lo.data() + b * stride;
    double* hi = hull_hi.data() + b * stride;
    for (const int i : buckets[b].members) {
      const Box& box = boxes[static_cast<std::size_t>(i)];
      for (int k = 0; k < all_dims; ++k) lo[k] = std::min(lo[k], box.lower(k)), hi[k] = std::max(hi[k], box.upper(k));
    }
  }
  const auto touches_hull = [&](const Box& box, std::size_t b) {
    const double* lo = hull_lo.data() + b * stride;
    const double* hi = hull_hi.data() + b * stride;
    for (int k = 0; k < all_dims; ++k) {
      if (box.lower(k) > hi[k] + tolerance || lo[k] > box.upper(k) + tolerance) return false;
    }
    return true;
  };
  // `whole`: both buckets already lie in one component each, so the first touching pair joins
  // them completely and the rest need not be compared.
  const auto join = [&](const std::vector<int>& a, const std::vector<int>& b, bool whole) {
    for (std::size_t p = 0; p < a.size(); ++p) {
      for (std::size_t q = 0; q < b.size(); ++q) {
        if (find(parent, a[p]) != find(parent, b[q]) &&
            touching(boxes[static_cast<std::size_t>(a[p])], boxes[static_cast<std::size_t>(b[q])], tolerance)) {
          unite(parent, size, a[p], b[q]);
          if (whole) return;
        }
      }
    }
  };
  // Within a bucket: each box against the later ones, until one component holds them all
  // (components lie within a bucket at this stage, so their sizes tell): with a tolerance as wide
  // as the boxes the first few boxes usually join the whole bucket, which then needs no more pairs.
  for (Bucket& bucket : buckets) {
    const std::vector<int>& a = bucket.members;
    const auto whole = [&] {
      return size[static_cast<std::size_t>(find(parent, a[0]))] == static_cast<int>(a.size());
    };
    for (std::size_t p = 0; p < a.size() && !whole(); ++p) {
      const Box& box = boxes[static_cast<std::size_t>(a[p])];
      for (std::size_t q = p + 1; q < a.size(); ++q) {
        if (find(parent, a[p]) != find(parent, a[q]) && touching(box, boxes[static_cast<std::size_t>(a[q])], tolerance)) {
          unite(parent, size, a[p], a[q]);
        }
      }
    }
    if (whole()) bucket.whole = a[0];
  }
  // Only offsets whose first non-zero digit is +1: each pair of neighbouring buckets is then
  // visited from exactly one side.
  std::vector<int> offsets;  // dims digits in -1, 0, 1 per neighbour
  int codes = 1;
  for (int k = 0; k < dims; ++k) codes *= 3;
  for (int code = 0; code < codes; ++code) {
    int rest = code, first = 0;
    for (int k = 0; k < dims; ++k, rest /= 3) {
      offsets.push_back(rest % 3 - 1);
      if (first == 0) first = rest % 3 - 1;
    }
    if (first <= 0) offsets.resize(offsets.size() - static_cast<std::size_t>(dims));
  }
  std::vector<std::int64_t> probe(static_cast<std::size_t>(dims));
  std::vector<int> near_here, near_there;  // the members that touch the other bucket's hull
  // Which faces of a bucket its boxes can reach across: a box of the bucket above starts at or
  // beyond the face, one of the bucket below ends before the face plus the widest box, so a
  // neighbour in a direction none of the boxes reaches need not be looked up (half the lookups
  // or more in a dense paving, each a cache miss). The slack covers the rounding of the keys.
  std::vector<char> reach_up(static_cast<std::size_t>(dims)), reach_down(static_cast<std::size_t>(dims));
  for (std::size_t b = 0; b < buckets.size(); ++b) {
    const Bucket& bucket = buckets[b];
    const std::int64_t* own_key = keys.data() + b * static_cast<std::size_t>(dims);
    for (int k = 0; k < dims; ++k) {
      const int axis = axes[static_cast<std::size_t>(k)];
      const double face = origin(axis) + static_cast<double>(own_key[k]) * cell(axis);
      const double slack = 1e-9 * cell(axis) + 1e-12 * std::abs(face);
      reach_up[static_cast<std::size_t>(k)] = hull_hi[b * stride + static_cast<std::size_t>(axis)] + tolerance >=
                                              face + cell(axis) - slack;
      reach_down[static_cast<std::size_t>(k)] = hull_lo[b * stride + static_cast<std::size_t>(axis)] - tolerance <=
                                                face + widest(axis) + slack;
    }
    for (std::size_t o = 0; o < offsets.size(); o += static_cast<std::size_t>(dims)) {
      bool reachable = true;
      for (int k = 0; k < dims && reachable; ++k) {
        const int digit = offsets[o + static_cast<std::size_t>(k)];
        reachable = digit == 0 || (digit > 0 ? reach_up : reach_down)[static_cast<std::size_t>(k)];
      }
      if (!reachable) continue;
      for (int k = 0; k < dims; ++k) {
        probe[static_cast<std::size_t>(k)] = keys[b * static_cast<std::size_t>(dims) + static_cast<std::size_t>(k)] +
                                             offsets[o + static_cast<std::size_t>(k)];
      }
      const int found = lookup(probe.data(), bucket_hash(probe.data(), dims));
      if (found < 0) continue;
      const Bucket& other = buckets[static_cast<std::size_t>(found)];
      const bool both_whole = bucket.whole >= 0 && other.whole >= 0;
      if (both_whole && find(parent, bucket.whole) == find(parent, other.whole)) continue;
      near_here.clear(), near_there.clear();
      for (const int i : bucket.members) {
        if (touches_hull(boxes[static_cast<std::size_t>(i)], static_cast<std::size_t>(found))) near_here.push_back(i);
      }
      if (near_here.empty()) continue;
      for (const int i : other.members) {
        if (touches_hull(boxes[static_cast<std::size_t>(i)], b)) near_there.push_back(i);
      }
      join(near_here, near_there, both_whole);
    }
  }
  std::vector<std::vector<int>> groups;
  std::vector<int> group_of(static_cast<std::size_t>(count), -1);
  for (int i = 0; i < count; ++i) {
    const int root = find(parent, i);
    if (group_of[static_cast<std::size_t>(root)] < 0) {
      group_of[static_cast<std::size_t>(root)] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(group_of[static_cast<std::size_t>(root)])].push_back(i);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() > b.size(); });
  return groups;
}

}  // namespace tdoa::search
