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

void unite(std::vector<int>& parent, int a, int b) {
  const int ra = find(parent, a), rb = find(parent, b);
  if (ra != rb) parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
}

// Hash of a bucket's integer coordinates. Collisions only cost a comparison of coordinates.
std::uint64_t bucket_hash(const std::int64_t* key, int dims) {
  std::uint64_t h = 1469598103934665603ull;
  for (int k = 0; k < dims; ++k) h = (h ^ static_cast<std::uint64_t>(key[k])) * 1099511628211ull;
  return h;
}

}  // namespace

// Boxes are bucketed on a grid whose cells are at least as wide as any box in each coordinate,
// so a box can touch only boxes in its own or an adjacent bucket: 3^d lookups per bucket instead of
// comparing all pairs. Above kMaxGridDims coordinates a sweep along the widest coordinate is used.
constexpr int kMaxGridDims = 7;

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
      std::vector<int> members;
      int whole = -1;  // a member whose component holds every member, if one does
    };
    std::vector<Bucket> buckets;
    // Buckets' integer coordinates, `dims` per bucket in one array, and a hash index over them with
    // chains for collisions (a million boxes: vectors per bucket and per hash cost most of the time).
    std::vector<std::int64_t> keys;
    std::vector<int> chain;  // the next bucket with the same hash, or -1
    std::unordered_map<std::uint64_t, int> index;  // hash -> first bucket with it
    index.reserve(static_cast<std::size_t>(count));
    const auto lookup = [&](const std::int64_t* key, std::uint64_t hash) {
      const auto it = index.find(hash);
      for (int b = it == index.end() ? -1 : it->second; b >= 0; b = chain[static_cast<std::size_t>(b)]) {
        if (std::equal(key, key + dims, keys.data() + static_cast<std::ptrdiff_t>(b) * dims)) return b;
      }
      return -1;
    };
    std::vector<std::int64_t> key(static_cast<std::size_t>(dims));
    for (int i = 0; i < count; ++i) {
      for (int k = 0; k < dims; ++k) {
        key[static_cast<std::size_t>(k)] =
            static_cast<std::int64_t>(std::floor((boxes[static_cast<std::size_t>(i)].lower(k) - origin(k)) / cell(k)));
      }
      const std::uint64_t hash = bucket_hash(key.data(), dims);
      int found = lookup(key.data(), hash);
      if (found < 0) {
        found = static_cast<int>(buckets.size());
        buckets.emplace_back();
        keys.insert(keys.end(), key.begin(), key.end());
        const auto [it, inserted] = index.emplace(hash, found);
        chain.push_back(inserted ? -1 : it->second);
        it->second = found;
      }
      buckets[static_cast<std::size_t>(found)].members.push_back(i);
    }
    // `whole`: both buckets already lie in one component each, so the first touching pair joins
    // them completely and the rest need not be compared.
    const auto join = [&](const std::vector<int>& a, const std::vector<int>& b, bool same, bool whole) {
      for (std::size_t p = 0; p < a.size(); ++p) {
        for (std::size_t q = same ? p + 1 : 0; q < b.size(); ++q) {
          if (find(parent, a[p]) != find(parent, b[q]) &&
              touching(boxes[static_cast<std::size_t>(a[p])], boxes[static_cast<std::size_t>(b[q])], tolerance)) {
            unite(parent, a[p], b[q]);
            if (whole) return;
          }
        }
      }
    };
    for (Bucket& bucket : buckets) {
      join(bucket.members, bucket.members, true, false);
      const int root = find(parent, bucket.members[0]);
      bool whole = true;
      for (const int i : bucket.members) whole = whole && find(parent, i) == root;
      if (whole) bucket.whole = bucket.members[0];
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
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      const Bucket& bucket = buckets[b];
      for (std::size_t o = 0; o < offsets.size(); o += static_cast<std::size_t>(dims)) {
        for (int k = 0; k < dims; ++k) {
          probe[static_cast<std::size_t>(k)] = keys[b * static_cast<std::size_t>(dims) + static_cast<std::size_t>(k)] +
                                               offsets[o + static_cast<std::size_t>(k)];
        }
        const int found = lookup(probe.data(), bucket_hash(probe.data(), dims));
        if (found < 0) continue;
        const Bucket& other = buckets[static_cast<std::size_t>(found)];
        const bool both_whole = bucket.whole >= 0 && other.whole >= 0;
        if (both_whole && find(parent, bucket.whole) == find(parent, other.whole)) continue;
        join(bucket.members, other.members, false, both_whole);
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
