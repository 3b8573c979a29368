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
  const Eigen::VectorXd spread = ((top - origin).array() / cell.array()).matrix();
  std::vector<int> axes(static_cast<std::size_t>(all_dims));
  std::iota(axes.begin(), axes.end(), 0);
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return spread(a) > spread(b); });
  // Within a bucket and between two, boxes are compared by a sweep along one coordinate: the
  // unbucketed one the boxes spread over most, else the bucketed one with the most cells. A bucket
  // can hold hundreds of boxes spread along the coordinates left out of the grid (a stopped
  // 9-dimensional search: 1.7 million boxes in 10,062 buckets, where comparing every pair of a
  // bucket took 3.9 s).
  const int sweep_axis = all_dims > kMaxGridDims ? axes[kMaxGridDims] : axes[0];
  if (all_dims > kMaxGridDims) axes.resize(kMaxGridDims);
  const int dims = static_cast<int>(axes.size());

  // Buckets, then neighbouring buckets pairwise: a bucket is looked up 3^d / 2 times instead of
  // every box doing so, and a pair of buckets already known to lie in one component is skipped
  // without comparing their boxes (millions of boxes pave a solution set with noisy data).
  // Buckets' integer coordinates, `dims` per bucket in one array, and an open-addressing hash
  // table over them (slot: bucket index or -1; a power of two at least twice the boxes, probed
  // linearly): a million boxes make as many buckets, each looked up 3^d / 2 times, and vectors
  // per bucket, per hash or a node-based map cost most of the time.
  std::vector<std::int64_t> keys;
  std::size_t slots = 16;
  while (slots < 2 * static_cast<std::size_t>(count)) slots *= 2;
  std::vector<int> table(slots, -1);
  std::size_t mask = slots - 1;
  // The slot holding the bucket with this key, or the empty slot where it would go.
  const auto slot_of = [&](const std::int64_t* key, std::uint64_t hash) {
    for (std::size_t at = static_cast<std::size_t>(hash) & mask;; at = (at + 1) & mask) {
      const int b = table[at];
      if (b < 0 || std::equal(key, key + dims, keys.data() + static_cast<std::ptrdiff_t>(b) * dims)) return at;
    }
  };
  const auto lookup = [&](const std::int64_t* key, std::uint64_t hash) { return table[slot_of(key, hash)]; };
  std::vector<int> bucket_of(static_cast<std::size_t>(count));
  std::vector<int> bucket_size;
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
      found = table[at] = static_cast<int>(bucket_size.size());
      bucket_size.push_back(0);
      keys.insert(keys.end(), key.begin(), key.end());
    }
    bucket_of[static_cast<std::size_t>(i)] = found;
    ++bucket_size[static_cast<std::size_t>(found)];
  }
  const std::size_t num_buckets = bucket_size.size();
  // The table again, sized for the buckets rather than the boxes: its lookups below are what the
  // grouping waits on, and a table that fits the caches (14 boxes a bucket in a jittered paving,
  // hundreds in 9 dimensions) answers them several times faster.
  std::size_t fitted = 16;
  while (fitted < 2 * num_buckets) fitted *= 2;
  if (fitted < slots) {
    slots = fitted;
    mask = slots - 1;
    table.assign(slots, -1);
    for (std::size_t b = 0; b < num_buckets; ++b) {
      const std::int64_t* own = keys.data() + b * static_cast<std::size_t>(dims);
      table[slot_of(own, bucket_hash(own, dims))] = static_cast<int>(b);
    }
  }

  // The boxes in bucket order, each bucket's sorted by its lower end along the sweep axis, their
  // coordinates in one array (lower ends, then upper ends, per box): a bucket's boxes lie together
  // in memory, and so do their union-find entries, which are by position in this order.
  std::vector<std::size_t> first(num_buckets + 1, 0);  // bucket b holds positions [first[b], first[b + 1])
  for (std::size_t b = 0; b < num_buckets; ++b) first[b + 1] = first[b] + static_cast<std::size_t>(bucket_size[b]);
  std::vector<int> original(static_cast<std::size_t>(count));  // box index at each position
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (int i = 0; i < count; ++i) original[fill[static_cast<std::size_t>(bucket_of[static_cast<std::size_t>(i)])]++] = i;
  }
  for (std::size_t b = 0; b < num_buckets; ++b) {
    std::sort(original.begin() + static_cast<std::ptrdiff_t>(first[b]), original.begin() + static_cast<std::ptrdiff_t>(first[b + 1]),
              [&](int x, int y) {
                const double a = boxes[static_cast<std::size_t>(x)].lower(sweep_axis);
                const double c = boxes[static_cast<std::size_t>(y)].lower(sweep_axis);
                return a < c || (a == c && x < y);
              });
  }
  const std::size_t stride = 2 * static_cast<std::size_t>(all_dims);
  std::vector<double> flat(static_cast<std::size_t>(count) * stride);
  for (std::size_t at = 0; at < original.size(); ++at) {
    const Box& box = boxes[static_cast<std::size_t>(original[at])];
    std::copy(box.lower.data(), box.lower.data() + all_dims, flat.data() + at * stride);
    std::copy(box.upper.data(), box.upper.data() + all_dims, flat.data() + at * stride + static_cast<std::size_t>(all_dims));
  }
  const auto lower_of = [&](std::size_t at) { return flat.data() + at * stride; };
  const auto upper_of = [&](std::size_t at) { return flat.data() + at * stride + static_cast<std::size_t>(all_dims); };
  const auto start_of = [&](std::size_t at) { return lower_of(at)[sweep_axis]; };
  const auto end_of = [&](std::size_t at) { return upper_of(at)[sweep_axis]; };
  const auto touching_at = [&](std::size_t a, std::size_t b) {
    const double *alo = lower_of(a), *ahi = upper_of(a), *blo = lower_of(b), *bhi = upper_of(b);
    for (int k = 0; k < all_dims; ++k) {
      if (alo[k] > bhi[k] + tolerance || blo[k] > ahi[k] + tolerance) return false;
    }
    return true;
  };
  std::vector<int> parent(static_cast<std::size_t>(count));
  std::vector<int> size(static_cast<std::size_t>(count), 1);  // of each component, at its root
  std::iota(parent.begin(), parent.end(), 0);
  const auto try_pair = [&](std::size_t a, std::size_t b) {
    const int ia = static_cast<int>(a), ib = static_cast<int>(b);
    if (find(parent, ia) == find(parent, ib) || !touching_at(a, b)) return false;
    unite(parent, size, ia, ib);
    return true;
  };

  // Each bucket's hull, `all_dims` lower and upper ends per bucket: only the boxes of a bucket
  // that touch a neighbour's hull can touch its boxes (with a tolerance as wide as the boxes, most
  // neighbouring buckets of a wide cluster share few touching pairs, and the scans of every pair
  // of their boxes took most of the time).
  const std::size_t hull_stride = static_cast<std::size_t>(all_dims);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> hull_lo(num_buckets * hull_stride, kInfinity), hull_hi(num_buckets * hull_stride, -kInfinity);
  for (std::size_t b = 0; b < num_buckets; ++b) {
    double* lo = hull_lo.data() + b * hull_stride;
    double* hi = hull_hi.data() + b * hull_stride;
    for (std::size_t at = first[b]; at < first[b + 1]; ++at) {
      for (int k = 0; k < all_dims; ++k) lo[k] = std::min(lo[k], lower_of(at)[k]), hi[k] = std::max(hi[k], upper_of(at)[k]);
    }
  }
  const auto touches_hull = [&](std::size_t at, std::size_t b) {
    const double* lo = hull_lo.data() + b * hull_stride;
    const double* hi = hull_hi.data() + b * hull_stride;
    const double *box_lo = lower_of(at), *box_hi = upper_of(at);
    for (int k = 0; k < all_dims; ++k) {
      if (box_lo[k] > hi[k] + tolerance || lo[k] > box_hi[k] + tolerance) return false;
    }
    return true;
  };
  // Every touching pair of a box of `a` and one of `b` (positions, each list sorted by the lower
  // ends along the sweep axis): each box is compared with the other list's boxes that start between
  // its own start and its end plus the tolerance. `whole`: both buckets already lie in one
  // component each, so the first touching pair joins them completely and the rest need not be
  // compared.
  const auto join = [&](const std::vector<std::size_t>& a, const std::vector<std::size_t>& b, bool whole) {
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
      const bool a_first = start_of(a[i]) <= start_of(b[j]);
      const std::size_t box = a_first ? a[i] : b[j];
      const std::vector<std::size_t>& other = a_first ? b : a;
      const double reach = end_of(box) + tolerance;
      for (std::size_t k = a_first ? j : i; k < other.size() && start_of(other[k]) <= reach; ++k) {
        if (try_pair(box, other[k]) && whole) return;
      }
      ++(a_first ? i : j);
    }
  };
  // Within a bucket: each box against the later ones that start before it ends (plus the
  // tolerance), until one component holds them all (components lie within a bucket at this stage,
  // so their sizes tell): with a tolerance as wide as the boxes the first few boxes usually join
  // the whole bucket, which then needs no more pairs. `whole`: a member whose component holds
  // every member, if one does.
  std::vector<int> whole(num_buckets, -1);
  for (std::size_t b = 0; b < num_buckets; ++b) {
    const std::size_t begin = first[b], end = first[b + 1];
    const auto is_whole = [&] {
      return size[static_cast<std::size_t>(find(parent, static_cast<int>(begin)))] == static_cast<int>(end - begin);
    };
    for (std::size_t p = begin; p < end && !is_whole(); ++p) {
      const double reach = end_of(p) + tolerance;
      for (std::size_t q = p + 1; q < end && start_of(q) <= reach; ++q) try_pair(p, q);
    }
    if (is_whole()) whole[b] = static_cast<int>(begin);
  }
  // Only offsets whose first non-zero digit is +1: each pair of neighbouring buckets is then
  // visited from exactly one side.
  std::vector<int> offsets;  // dims digits in -1, 0, 1 per neighbour
  int codes = 1;
  for (int k = 0; k < dims; ++k) codes *= 3;
  for (int code = 0; code < codes; ++code) {
    int rest = code, first_digit = 0;
    for (int k = 0; k < dims; ++k, rest /= 3) {
      offsets.push_back(rest % 3 - 1);
      if (first_digit == 0) first_digit = rest % 3 - 1;
    }
    if (first_digit <= 0) offsets.resize(offsets.size() - static_cast<std::size_t>(dims));
  }
  std::vector<std::int64_t> probe(static_cast<std::size_t>(dims));
  std::vector<std::size_t> near_here, near_there;  // the members that touch the other bucket's hull
  // Which faces of a bucket its boxes can reach across: a box of the bucket above starts at or
  // beyond the face, one of the bucket below ends before the face plus the widest box, so a
  // neighbour in a direction none of the boxes reaches need not be looked up (half the lookups
  // or more in a dense paving, each a cache miss). The slack covers the rounding of the keys.
  std::vector<char> reach_up(static_cast<std::size_t>(dims)), reach_down(static_cast<std::size_t>(dims));
  for (std::size_t b = 0; b < num_buckets; ++b) {
    const std::int64_t* own_key = keys.data() + b * static_cast<std::size_t>(dims);
    for (int k = 0; k < dims; ++k) {
      const int axis = axes[static_cast<std::size_t>(k)];
      const double face = origin(axis) + static_cast<double>(own_key[k]) * cell(axis);
      const double slack = 1e-9 * cell(axis) + 1e-12 * std::abs(face);
      reach_up[static_cast<std::size_t>(k)] = hull_hi[b * hull_stride + static_cast<std::size_t>(axis)] + tolerance >=
                                              face + cell(axis) - slack;
      reach_down[static_cast<std::size_t>(k)] = hull_lo[b * hull_stride + static_cast<std::size_t>(axis)] - tolerance <=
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
        probe[static_cast<std::size_t>(k)] = own_key[k] + offsets[o + static_cast<std::size_t>(k)];
      }
      const int found = lookup(probe.data(), bucket_hash(probe.data(), dims));
      if (found < 0) continue;
      const auto other = static_cast<std::size_t>(found);
      const bool both_whole = whole[b] >= 0 && whole[other] >= 0;
      if (both_whole && find(parent, whole[b]) == find(parent, whole[other])) continue;
      near_here.clear(), near_there.clear();
      for (std::size_t at = first[b]; at < first[b + 1]; ++at) {
        if (touches_hull(at, other)) near_here.push_back(at);
      }
      if (near_here.empty()) continue;
      for (std::size_t at = first[other]; at < first[other + 1]; ++at) {
        if (touches_hull(at, b)) near_there.push_back(at);
      }
      join(near_here, near_there, both_whole);
    }
  }
  // Groups of original indices, in the order of their smallest index, then largest first.
  std::vector<int> position(static_cast<std::size_t>(count));
  for (std::size_t at = 0; at < original.size(); ++at) position[static_cast<std::size_t>(original[at])] = static_cast<int>(at);
  std::vector<std::vector<int>> groups;
  std::vector<int> group_of(static_cast<std::size_t>(count), -1);
  for (int i = 0; i < count; ++i) {
    const auto root = static_cast<std::size_t>(find(parent, position[static_cast<std::size_t>(i)]));
    if (group_of[root] < 0) {
      group_of[root] = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(group_of[root])].push_back(i);
  }
  std::stable_sort(groups.begin(), groups.end(),
                   [](const std::vector<int>& a, const std::vector<int>& b) { return a.size() > b.size(); });
  return groups;
}

}  // namespace tdoa::search
