#include "search/clusters.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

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

}  // namespace

// Boxes are bucketed on a grid whose cells are at least as wide as any box in each coordinate,
// so a box can touch only boxes in its own or an adjacent bucket: 3^d lookups per box instead of
// comparing all pairs. Above kMaxGridDims coordinates a sweep along the widest coordinate is used.
constexpr int kMaxGridDims = 7;

// Hash of a bucket's integer coordinates. Collisions only cost a touching() test, which decides.
std::uint64_t bucket_hash(const std::int64_t* key, int dims) {
  std::uint64_t h = 1469598103934665603ull;
  for (int k = 0; k < dims; ++k) h = (h ^ static_cast<std::uint64_t>(key[k])) * 1099511628211ull;
  return h;
}

void unite(std::vector<int>& parent, int a, int b) {
  const int ra = find(parent, a), rb = find(parent, b);
  if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
}

std::vector<std::vector<int>> connected_boxes(const std::vector<Box>& boxes, double tolerance) {
  const int count = static_cast<int>(boxes.size());
  std::vector<int> parent(static_cast<std::size_t>(count));
  std::iota(parent.begin(), parent.end(), 0);
  if (count == 0) return {};
  const int dims = static_cast<int>(boxes[0].lower.size());
  Eigen::VectorXd cell = Eigen::VectorXd::Zero(dims), origin = boxes[0].lower;
  for (const Box& box : boxes) {
    cell = cell.cwiseMax(box.upper - box.lower);
    origin = origin.cwiseMin(box.lower);
  }
  cell.array() += 2 * tolerance;
  cell = cell.cwiseMax(Eigen::VectorXd::Constant(dims, 1e-300));

  if (dims <= kMaxGridDims) {
    // Buckets, then neighbouring buckets pairwise: a bucket is looked up 3^d / 2 times instead of
    // every box doing so, and a pair of buckets already known to lie in one component is skipped
    // without comparing their boxes (millions of boxes pave a solution set with noisy data).
    struct Bucket {
      std::vector<std::int64_t> key;
      std::vector<int> members;
      int whole = -1;  // a member whose component holds every member, if one does
    };
    std::vector<Bucket> buckets;
    std::unordered_map<std::uint64_t, std::vector<int>> index;  // hash -> buckets with that hash
    std::vector<std::int64_t> key(static_cast<std::size_t>(dims));
    for (int i = 0; i < count; ++i) {
      for (int k = 0; k < dims; ++k) {
        key[static_cast<std::size_t>(k)] =
            static_cast<std::int64_t>(std::floor((boxes[static_cast<std::size_t>(i)].lower(k) - origin(k)) / cell(k)));
      }
      std::vector<int>& slots = index[bucket_hash(key.data(), dims)];
      int found = -1;
      for (const int b : slots) {
        if (buckets[static_cast<std::size_t>(b)].key == key) found = b;
      }
      if (found < 0) {
        found = static_cast<int>(buckets.size());
        buckets.push_back({key, {}, -1});
        slots.push_back(found);
      }
      buckets[static_cast<std::size_t>(found)].members.push_back(i);
    }
    const auto join = [&](const std::vector<int>& a, const std::vector<int>& b, bool same) {
      for (std::size_t p = 0; p < a.size(); ++p) {
        for (std::size_t q = same ? p + 1 : 0; q < b.size(); ++q) {
          if (find(parent, a[p]) != find(parent, b[q]) &&
              touching(boxes[static_cast<std::size_t>(a[p])], boxes[static_cast<std::size_t>(b[q])], tolerance)) {
            unite(parent, a[p], b[q]);
          }
        }
      }
    };
    for (Bucket& bucket : buckets) {
      join(bucket.members, bucket.members, true);
      const int root = find(parent, bucket.members[0]);
      bool whole = true;
      for (const int i : bucket.members) whole = whole && find(parent, i) == root;
      if (whole) bucket.whole = bucket.members[0];
    }
    int offsets = 1;
    for (int k = 0; k < dims; ++k) offsets *= 3;
    std::vector<std::int64_t> probe(static_cast<std::size_t>(dims));
    for (const Bucket& bucket : buckets) {
      // Only offsets whose first non-zero digit is +1: each pair of neighbouring buckets is then
      // visited from exactly one side.
      for (int code = 0; code < offsets; ++code) {
        int rest = code, first = 0;
        for (int k = 0; k < dims; ++k, rest /= 3) {
          const int offset = rest % 3 - 1;
          probe[static_cast<std::size_t>(k)] = bucket.key[static_cast<std::size_t>(k)] + offset;
          if (first == 0) first = offset;
        }
        if (first <= 0) continue;
        const auto it = index.find(bucket_hash(probe.data(), dims));
        if (it == index.end()) continue;
        for (const int b : it->second) {
          const Bucket& other = buckets[static_cast<std::size_t>(b)];
          if (other.key != probe) continue;
          if (bucket.whole >= 0 && other.whole >= 0 && find(parent, bucket.whole) == find(parent, other.whole)) continue;
          join(bucket.members, other.members, false);
        }
      }
    }
  } else {
    // Sweep along the coordinate in which the boxes spread over the most box widths.
    Eigen::VectorXd top = boxes[0].upper;
    for (const Box& box : boxes) top = top.cwiseMax(box.upper);
    Eigen::Index axis = 0;
    ((top - origin).array() / cell.array()).maxCoeff(&axis);
    std::vector<int> order(static_cast<std::size_t>(count));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return boxes[static_cast<std::size_t>(a)].lower(axis) < boxes[static_cast<std::size_t>(b)].lower(axis);
    });
    for (std::size_t p = 0; p < order.size(); ++p) {
      const Box& a = boxes[static_cast<std::size_t>(order[p])];
      for (std::size_t q = p + 1; q < order.size(); ++q) {
        const Box& b = boxes[static_cast<std::size_t>(order[q])];
        if (b.lower(axis) > a.upper(axis) + tolerance) break;
        if (touching(a, b, tolerance)) unite(parent, order[p], order[q]);
      }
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
