#include "search/ring_test.h"

#include "search/ring_kernel.h"

#include <algorithm>
#include <cmath>

namespace tdoa::search {
namespace {

constexpr int kMaxDepth = 40;        // quadrants below 2^-40 of the bound: give up, keep the box
constexpr int kMaxQuads = 1 << 18;   // quadrants per test: give up, keep the box
constexpr int kMendSteps = 5;        // Newton steps that try to mend an inherited point

// Whether the point (x, y) satisfies every ring for some centre in its box: the distances from a
// point to a box fill [nearest, farthest].
bool point_fits(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes, const double* lo,
                const double* hi, double x, double y) {
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const PointBox& p = boxes[static_cast<std::size_t>(rings[k].point)];
    const double gx = std::max({p.x_lo - x, x - p.x_hi, 0.0}), gy = std::max({p.y_lo - y, y - p.y_hi, 0.0});
    if (gx * gx + gy * gy > hi[k] * hi[k] || hi[k] < 0) return false;
    if (lo[k] <= 0) continue;
    const double fx = std::max(p.x_hi - x, x - p.x_lo), fy = std::max(p.y_hi - y, y - p.y_lo);
    if (fx * fx + fy * fy < lo[k] * lo[k]) return false;
  }
  return true;
}

// The largest violation of a ring at (x, y) (at most 0: the point satisfies them all), its
// gradient in (x, y), and the room on the ring's other side: a distance to a box that exceeds the
// ring's outer radius can fall by up to `room` more before the farthest point of the box falls
// inside the inner one (and likewise outwards).
double ring_gap(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes, const double* lo,
                const double* hi, double x, double y, double* gx, double* gy, double* room) {
  double worst = -kernel::kInfinity;
  *gx = *gy = *room = 0;
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const PointBox& p = boxes[static_cast<std::size_t>(rings[k].point)];
    double nx, ny, fx, fy;
    kernel::box_offsets(p.x_lo, p.x_hi, p.y_lo, p.y_hi, x, y, &nx, &ny, &fx, &fy);
    const double near = std::sqrt(nx * nx + ny * ny), far = std::sqrt(fx * fx + fy * fy);
    if (near - hi[k] > worst) {
      worst = near - hi[k];
      *gx = near > 0 ? nx / near : 0, *gy = near > 0 ? ny / near : 0;
      *room = far - lo[k];
    }
    if (lo[k] - far > worst) {
      worst = lo[k] - far;
      *gx = far > 0 ? -fx / far : 0, *gy = far > 0 ? -fy / far : 0;
      *room = hi[k] - near;
    }
  }
  return worst;
}

// Up to kMendSteps Newton steps on ring_gap from (x, y), each aimed at the middle between the
// violated side of the worst ring and its other side (rings can be thinner than the miss, so a
// fixed overshoot would cross them); true, with (x, y) there, once every ring is satisfied.
bool mend(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes, const double* lo, const double* hi,
          double* x, double* y) {
  for (int step = 0; step < kMendSteps; ++step) {
    double gx, gy, room;
    const double gap = ring_gap(rings, boxes, lo, hi, *x, *y, &gx, &gy, &room);
    const double norm2 = gx * gx + gy * gy;
    if (!(gap > 0) || !(norm2 > 1e-12)) return false;
    const double scale = std::max(gap, 0.5 * (gap + room)) / norm2;
    *x -= scale * gx, *y -= scale * gy;
    if (point_fits(rings, boxes, lo, hi, *x, *y)) return true;
  }
  return false;
}

}  // namespace

Verdict RingTester::test(const std::vector<Ring>& rings, const std::vector<PointBox>& boxes, double* wx,
                         double* wy) {
  const double c = problem_.speed_per_unit;
  const double tau = c * problem_.eps;
  lo_.resize(rings.size());
  hi_.resize(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    const Ring& ring = rings[k];
    if (ring.extent) {
      lo_[k] = 0, hi_[k] = ring.radius;
      continue;
    }
    const PointBox& p = boxes[static_cast<std::size_t>(ring.point)];
    const double d = c * ring.time;
    lo_[k] = d - tau - p.w_hi;
    hi_[k] = d + tau - p.w_lo;
  }
  quadrants_ = 0;
  if (std::isfinite(*wx) && std::isfinite(*wy)) {
    if (point_fits(rings, boxes, lo_.data(), hi_.data(), *wx, *wy)) return Verdict::kFeasible;
    double x = *wx, y = *wy;
    if (mend(rings, boxes, lo_.data(), hi_.data(), &x, &y)) {
      *wx = x, *wy = y;
      return Verdict::kFeasible;
    }
  }

  const double b = problem_.bound;
  stack_.assign(1, Quad{-b, b, -b, b, 0});
  empty_leaves_.clear();
  int quads = 0;
  while (!stack_.empty()) {
    const Quad q = stack_.back();
    stack_.pop_back();
    ++quadrants_;
    int outside = -1;  // the ring it lies outside of
    for (std::size_t k = 0; k < rings.size() && outside < 0; ++k) {
      if (kernel::quad_outside_ring<kernel::DoubleOps, double>(
              q.x_lo, q.x_hi, q.y_lo, q.y_hi, boxes[static_cast<std::size_t>(rings[k].point)], lo_[k], hi_[k])) {
        outside = static_cast<int>(k);
      }
    }
    if (outside >= 0) {
      empty_leaves_.push_back(q);
      empty_leaves_.back().ring = outside;
      continue;
    }
    const double mx = 0.5 * (q.x_lo + q.x_hi), my = 0.5 * (q.y_lo + q.y_hi);
    // Below the root, this centre was checked when the parent was split (and did not fit).
    if (q.depth == 0 && point_fits(rings, boxes, lo_.data(), hi_.data(), mx, my)) {
      *wx = mx, *wy = my;
      return Verdict::kFeasible;
    }
    if (q.depth >= kMaxDepth || ++quads > kMaxQuads) return Verdict::kUnknown;
    // The children's centres before any child is split: depth first, a quadrant that straddles
    // the edge of a thin feasible set would otherwise be followed along that edge to the depth
    // limit while a sibling's centre lies inside (most "unknown" verdicts on TDOA m = 3 were so).
    // (Computed as each child computes its own centre, so that the child need not check it again.)
    for (const double cx : {0.5 * (q.x_lo + mx), 0.5 * (mx + q.x_hi)}) {
      for (const double cy : {0.5 * (q.y_lo + my), 0.5 * (my + q.y_hi)}) {
        if (point_fits(rings, boxes, lo_.data(), hi_.data(), cx, cy)) {
          *wx = cx, *wy = cy;
          return Verdict::kFeasible;
        }
      }
    }
    stack_.push_back({mx, q.x_hi, my, q.y_hi, q.depth + 1});
    stack_.push_back({q.x_lo, mx, my, q.y_hi, q.depth + 1});
    stack_.push_back({mx, q.x_hi, q.y_lo, my, q.depth + 1});
    stack_.push_back({q.x_lo, mx, q.y_lo, my, q.depth + 1});
  }
  return Verdict::kEmpty;
}

void bound_offsets(const RingProblem& problem, const PointBox& anchor, const std::vector<double>& anchor_times,
                   std::vector<PointBox>* boxes) {
  const double c = problem.speed_per_unit, tau = c * problem.eps;
  for (std::size_t j = 0; j < anchor_times.size(); ++j) {
    if (!std::isfinite(anchor_times[j])) continue;
    PointBox& b = (*boxes)[j];
    double nearest, farthest;
    kernel::box_distances<kernel::DoubleOps, double>(anchor, b, &nearest, &farthest);
    b.w_lo = c * anchor_times[j] - tau - farthest;
    b.w_hi = c * anchor_times[j] + tau - nearest;
  }
}

}  // namespace tdoa::search
