// A linear relaxation of one signal's exact condition over a box of source positions, for the
// cones the band test cannot decide: the box test of band_kernel.h bounds each receiver's distance
// over the whole sector separately and so loses about the sector's diameter, while bounds that are
// linear in the source position lose only its squared radius over the distance, so a thin gap
// between what the receivers demand is seen on sectors many times wider.
//
// For a source S = S0 + delta in the box S0 +- (hx, hy) (H = |(hx, hy)|) and a heard receiver i
// with box B_i, range d_i and tolerance tau, the exact condition needs, for the emission w,
//     near_i(S) <= d_i - w + tau   and   far_i(S) >= d_i - w - tau,
// near_i and far_i the least and greatest distance from S to B_i. Bounds linear in delta:
//   - near_i(S) >= n . S - max over B_i of n . M for every unit vector n; n points from the point
//     of B_i nearest to S0 towards S0, which makes it exact at S0;
//   - far_i(S) = |(X, Y)|, X = S.x - c_x for the end c_x of B_i farther from S: affine in S while
//     the box of sources stays on one side of B_i's middle in x, else bounded by its largest
//     value there (likewise Y); for that vector V, |V| <= |V0| + (V0 / |V0|) . (V - V0) +
//     |V - V0|^2 / (2 |V0|) (squares compared), and a V0 shorter than H / 2 takes the Lipschitz
//     bound |V0| + |V - V0| instead.
// Eliminating w, every ordered pair (i, l) leaves the half-plane
//     (n_i - u_l) . delta <= d_i - d_l + 2 tau + far0_l - near0_i
// (far0, near0 the constant terms). The relaxation is empty when these leave nothing of the box.
//
// Written once for any number type: in double, the box is clipped by the half-planes to decide,
// and an empty clip names three of them whose combination with non-negative weights excludes the
// box (Farkas); in CGAL::Interval_nt that combination is re-checked with every coefficient
// enclosed, which certifies the emptiness.
#pragma once

#include "search/band_kernel.h"

#include <algorithm>
#include <cmath>

namespace tdoa::search::kernel {

constexpr int kMaxLinearMembers = 8;  // receivers beyond these add no half-planes (still sound)
constexpr int kMaxHalfPlanes = 4 + kMaxLinearMembers * (kMaxLinearMembers - 1);

// a . delta <= b, delta the offset of the source from the centre of its box.
template <class NT>
struct HalfPlane {
  NT ax, ay, b;
};

// The centre of a box of sources and its half-widths (rounded up in interval arithmetic, so that
// the box lies within centre +- half-widths).
template <class Ops, class NT>
struct LinearPiece {
  double s0x, s0y;
  NT hx, hy;
  int count = 0;  // half-planes
  HalfPlane<NT> planes[kMaxHalfPlanes];
};

// Which three half-planes, weighted 1, mu_p and mu_q, exclude the box.
struct Farkas {
  int c = -1, p = -1, q = -1;
  double mu_p = 0, mu_q = 0;
};

// One receiver's bounds linear in delta over the piece: near_i(S) >= near0 + near . delta and
// far_i(S) <= far0 + far . delta.
template <class NT>
struct LinearBounds {
  NT near_x, near_y, near0;
  NT far_x, far_y, far0;
};

template <class Ops, class NT, class Member>
LinearBounds<NT> linear_bounds(const Member& m, double s0x, double s0y, const NT& hx, const NT& hy,
                               const NT& reach) {
  const NT zero = Ops::from(0);
  LinearBounds<NT> r;
  // Near: for any unit vector n, the distance to the box is at least n . S - max over the box of
  // n . M; n points from the box's nearest point to S0, which makes it exact at S0.
  const double px = std::clamp(s0x, Ops::lower(m.x_lo), Ops::upper(m.x_hi));
  const double py = std::clamp(s0y, Ops::lower(m.y_lo), Ops::upper(m.y_hi));
  const double vx = s0x - px, vy = s0y - py;
  if (vx != 0 || vy != 0) {
    const NT length = Ops::sqrt(NT(vx) * vx + NT(vy) * vy);
    const NT nx = NT(vx) / length, ny = NT(vy) / length;
    const NT support_x = vx > 0 ? m.x_hi : m.x_lo, support_y = vy > 0 ? m.y_hi : m.y_lo;
    r.near_x = nx, r.near_y = ny;
    r.near0 = nx * (NT(s0x) - support_x) + ny * (NT(s0y) - support_y);
  } else {
    r.near_x = zero, r.near_y = zero, r.near0 = zero;
  }
  // Far: far(S) = |(X, Y)| with X = S.x - c_x for the box's end c_x farther from S. While the
  // piece stays on one side of the box's middle in x, c_x is fixed and X affine; otherwise |X|
  // is at most its largest value over the piece, a constant (and likewise in y). For the
  // vector V of these, |V| <= |V0| + (V0 / |V0|) . (V - V0) + |V - V0|^2 / (2 |V0|).
  auto axis = [&](const NT& lo, const NT& hi, double s0, const NT& h, NT* value, bool* affine) {
    if (Ops::upper(hi) == Ops::lower(lo) || Ops::certainly_less(2 * (NT(s0) + h), lo + hi)) {
      return *value = NT(s0) - hi, *affine = true, void();  // a point, or the piece below the middle
    }
    if (Ops::certainly_less(lo + hi, 2 * (NT(s0) - h))) return *value = NT(s0) - lo, *affine = true, void();
    const NT offset = NT(s0) - (lo + hi) / 2;
    *value = Ops::max(offset, -offset) + h + (hi - lo) / 2, *affine = false;
  };
  NT wx, wy;  // V0
  bool affine_x, affine_y;
  axis(m.x_lo, m.x_hi, s0x, hx, &wx, &affine_x);
  axis(m.y_lo, m.y_hi, s0y, hy, &wy, &affine_y);
  const NT moved = (affine_x ? hx * hx : zero) + (affine_y ? hy * hy : zero);  // bounds |V - V0|^2
  const NT rho0 = Ops::sqrt(wx * wx + wy * wy);
  // The curvature term beats the Lipschitz bound only when V0 is not too short.
  if (Ops::certainly_less(reach, 2 * rho0)) {
    r.far_x = affine_x ? wx / rho0 : zero, r.far_y = affine_y ? wy / rho0 : zero;
    r.far0 = rho0 + moved / (2 * rho0);
  } else {
    r.far_x = zero, r.far_y = zero, r.far0 = rho0 + Ops::sqrt(moved);
  }
  return r;
}

// The centre and half-widths of the piece [x_lo, x_hi] x [y_lo, y_hi] (rounded up in interval
// arithmetic) and its four sides, the half-planes 0 to 3 (bottom, right, top, left).
template <class NT>
struct LinearFrame {
  double s0x, s0y;
  NT hx, hy;
  HalfPlane<NT> side(int index) const {
    const NT zero(0), one(1);
    switch (index) {
      case 0: return {zero, -one, hy};
      case 1: return {one, zero, hx};
      case 2: return {zero, one, hy};
      default: return {-one, zero, hx};
    }
  }
};

template <class Ops, class NT = typename Ops::NT>
LinearFrame<NT> linear_frame(double x_lo, double x_hi, double y_lo, double y_hi) {
  const double s0x = 0.5 * (x_lo + x_hi), s0y = 0.5 * (y_lo + y_hi);
  return {s0x, s0y, Ops::max(NT(x_hi) - s0x, NT(s0x) - x_lo), Ops::max(NT(y_hi) - s0y, NT(s0y) - y_lo)};
}

// The half-plane of the ordered pair (i, l): the emission that receiver i's nearest point allows
// at the latest against the one receiver l's farthest point needs at the earliest.
template <class NT, class Member>
HalfPlane<NT> pair_plane(const Member& mi, const LinearBounds<NT>& bi, const Member& ml, const LinearBounds<NT>& bl) {
  return {bi.near_x - bl.far_x, bi.near_y - bl.far_y, mi.d - ml.d + mi.tau + ml.tau + bl.far0 - bi.near0};
}

// The half-planes of the relaxation over the box [x_lo, x_hi] x [y_lo, y_hi]: the box's four
// sides first (bottom, right, top, left), then one per ordered pair of receivers, (i, l) at
// 4 + i (k - 1) + (l < i ? l : l - 1) for k receivers (see plane_pair).
template <class Ops, class NT, class Members>
void linear_relaxation(const Members& members, int member_count, double x_lo, double x_hi, double y_lo, double y_hi,
                       LinearPiece<Ops, NT>* piece) {
  const LinearFrame<NT> frame = linear_frame<Ops, NT>(x_lo, x_hi, y_lo, y_hi);
  piece->s0x = frame.s0x, piece->s0y = frame.s0y, piece->hx = frame.hx, piece->hy = frame.hy;
  for (int side = 0; side < 4; ++side) piece->planes[side] = frame.side(side);
  piece->count = 4;
  const int k = std::min(member_count, kMaxLinearMembers);
  const NT reach = Ops::sqrt(piece->hx * piece->hx + piece->hy * piece->hy);
  LinearBounds<NT> bounds[kMaxLinearMembers];
  for (int i = 0; i < k; ++i) {
    bounds[i] = linear_bounds<Ops>(members[i], piece->s0x, piece->s0y, piece->hx, piece->hy, reach);
  }
  for (int i = 0; i < k; ++i) {
    for (int l = 0; l < k; ++l) {
      if (i != l) piece->planes[piece->count++] = pair_plane(members[i], bounds[i], members[l], bounds[l]);
    }
  }
}

// The receivers (i, l) of pair half-plane `plane` (>= 4) of a relaxation of k receivers.
inline void plane_pair(int plane, int k, int* i, int* l) {
  const int index = plane - 4;
  *i = index / (k - 1);
  const int j = index % (k - 1);
  *l = j < *i ? j : j + 1;
}

// Double precision: clips the box by the half-planes; true if nothing is left, with the three
// half-planes that exclude it. Only a guide: the certificate re-checks the combination.
// Otherwise, if `centre` is given, writes there the mean of the clipped polygon's vertices (an
// offset from the piece's centre): a source that satisfies the relaxation, worth trying exactly.
template <class Ops>
bool clip_is_empty(const LinearPiece<Ops, double>& piece, Farkas* farkas, double* centre = nullptr) {
  constexpr int kMaxVertices = kMaxHalfPlanes + 4;
  double vx[2][kMaxVertices], vy[2][kMaxVertices];
  int label[2][kMaxVertices];  // the half-plane along the edge leaving each vertex
  const double hx = piece.hx, hy = piece.hy;
  int cur = 0, n = 4;
  const double corner_x[4] = {-hx, hx, hx, -hx}, corner_y[4] = {-hy, -hy, hy, hy};
  for (int v = 0; v < 4; ++v) vx[0][v] = corner_x[v], vy[0][v] = corner_y[v], label[0][v] = v;
  // Most empty pieces are excluded by one half-plane alone (its least value over the box exceeds
  // its bound; about 70 % on exact m = 20 instances): then the box's sides facing it complete
  // the Farkas combination, and no polygon need be clipped. The most violated one is taken.
  double best_margin = 0;
  int best = -1;
  // Half-planes that hold on the whole box cannot cut the polygon inside it: not clipped.
  int cutting[kMaxHalfPlanes];
  int cuts = 0;
  for (int c = 4; c < piece.count; ++c) {
    const HalfPlane<double>& h = piece.planes[c];
    const double reach = std::abs(h.ax) * hx + std::abs(h.ay) * hy;
    const double margin = -reach - h.b;
    if (margin > best_margin) best_margin = margin, best = c;
    cutting[cuts] = c;  // kept where it cuts (no branch on the data)
    cuts += reach > h.b ? 1 : 0;
  }
  if (best >= 0) {
    // -a = |a_x| (-sign a_x, 0) + |a_y| (0, -sign a_y): sides 3 or 1 and 0 or 2.
    const HalfPlane<double>& h = piece.planes[best];
    farkas->c = best;
    farkas->p = h.ax > 0 ? 3 : 1, farkas->mu_p = std::abs(h.ax);
    farkas->q = h.ay > 0 ? 0 : 2, farkas->mu_q = std::abs(h.ay);
    return true;
  }
  double excess[kMaxVertices];
  for (int k = 0; k < cuts; ++k) {
    const int c = cutting[k];
    const HalfPlane<double>& h = piece.planes[c];
    // Only the extremes in the loop (no branch, no dependence through memory); the lowest vertex
    // is looked up only when the polygon is gone.
    double low = kInfinity, high = -kInfinity;
    for (int v = 0; v < n; ++v) {
      const double e = h.ax * vx[cur][v] + h.ay * vy[cur][v] - h.b;
      excess[v] = e;
      low = std::min(low, e), high = std::max(high, e);
    }
    if (high <= 0) continue;  // no vertex outside
    if (low > 0) {            // no vertex inside
      int lowest = 0;
      while (excess[lowest] != low) ++lowest;
      // The vertex lowest in a's direction is the minimum of a . delta over the polygon, so -a
      // lies in the cone of the outward normals of its two edges: -a = mu_p a_p + mu_q a_q.
      const int p = label[cur][(lowest + n - 1) % n], q = label[cur][lowest];
      const HalfPlane<double>& hp = piece.planes[p];
      const HalfPlane<double>& hq = piece.planes[q];
      const double det = hp.ax * hq.ay - hp.ay * hq.ax;
      farkas->c = c, farkas->p = p, farkas->q = q;
      farkas->mu_p = farkas->mu_q = 0;
      if (det != 0) {
        farkas->mu_p = std::max(0.0, (-h.ax * hq.ay + h.ay * hq.ax) / det);
        farkas->mu_q = std::max(0.0, (-hp.ax * h.ay + hp.ay * h.ax) / det);
      }
      return true;
    }
    const int next = 1 - cur;
    int m = 0;
    for (int v = 0; v < n; ++v) {
      const int w = v + 1 == n ? 0 : v + 1;
      const bool v_in = excess[v] <= 0, w_in = excess[w] <= 0;
      if (v_in) vx[next][m] = vx[cur][v], vy[next][m] = vy[cur][v], label[next][m++] = label[cur][v];
      if (v_in != w_in) {
        const double s = excess[v] / (excess[v] - excess[w]);
        vx[next][m] = vx[cur][v] + s * (vx[cur][w] - vx[cur][v]);
        vy[next][m] = vy[cur][v] + s * (vy[cur][w] - vy[cur][v]);
        label[next][m++] = v_in ? c : label[cur][v];
      }
    }
    cur = next, n = m;
  }
  if (centre) {
    centre[0] = centre[1] = 0;
    for (int v = 0; v < n; ++v) centre[0] += vx[cur][v], centre[1] += vy[cur][v];
    centre[0] /= n, centre[1] /= n;
  }
  return false;
}

// Whether the weighted sum of the three half-planes excludes the whole box for certain: for every
// delta in it, v . delta >= -(|v_x| hx + |v_y| hy) exceeds the sum's right-hand side.
template <class Ops, class NT>
bool farkas_excludes(const HalfPlane<NT>& hc, const HalfPlane<NT>& hp, const HalfPlane<NT>& hq, const Farkas& f,
                     const NT& hx, const NT& hy) {
  const NT vx = hc.ax + NT(f.mu_p) * hp.ax + NT(f.mu_q) * hq.ax;
  const NT vy = hc.ay + NT(f.mu_p) * hp.ay + NT(f.mu_q) * hq.ay;
  const NT rhs = hc.b + NT(f.mu_p) * hp.b + NT(f.mu_q) * hq.b;
  const NT total = rhs + Ops::max(vx, -vx) * hx + Ops::max(vy, -vy) * hy;
  return Ops::certainly_less(total, Ops::from(0));
}

template <class Ops, class NT>
bool farkas_excludes(const LinearPiece<Ops, NT>& piece, const Farkas& f) {
  return farkas_excludes<Ops>(piece.planes[f.c], piece.planes[f.p], piece.planes[f.q], f, piece.hx, piece.hy);
}

// farkas_excludes over linear_relaxation's piece of the box, building only the three half-planes
// that `f` names (and the bounds of only the receivers they involve): the same coefficients,
// a fraction of the work. `f` may come from another pass over (nearly) the same box, e.g. the
// double-precision one that found it: whatever it names, the check itself is rigorous in NT.
template <class Ops, class NT, class Members>
bool linear_excludes(const Members& members, int member_count, double x_lo, double x_hi, double y_lo, double y_hi,
                     const Farkas& f) {
  const int k = std::min(member_count, kMaxLinearMembers);
  const int planes = 4 + k * (k - 1);
  if (f.c < 4 || f.c >= planes || f.p < 0 || f.p >= planes || f.q < 0 || f.q >= planes) return false;
  const LinearFrame<NT> frame = linear_frame<Ops, NT>(x_lo, x_hi, y_lo, y_hi);
  const NT reach = Ops::sqrt(frame.hx * frame.hx + frame.hy * frame.hy);
  LinearBounds<NT> bounds[kMaxLinearMembers];
  bool known[kMaxLinearMembers] = {};
  auto bounds_of = [&](int i) -> const LinearBounds<NT>& {
    if (!known[i]) bounds[i] = linear_bounds<Ops>(members[i], frame.s0x, frame.s0y, frame.hx, frame.hy, reach);
    known[i] = true;
    return bounds[i];
  };
  auto plane = [&](int index) {
    if (index < 4) return frame.side(index);
    int i, l;
    plane_pair(index, k, &i, &l);
    return pair_plane(members[i], bounds_of(i), members[l], bounds_of(l));
  };
  return farkas_excludes<Ops>(plane(f.c), plane(f.p), plane(f.q), f, frame.hx, frame.hy);
}

// Which step of a cone's test proved it empty in double precision, so that its certificate can
// re-check that step first (a cone the bands alone empty is re-checked by them anyway).
enum class EmptyStep : unsigned char { kBands, kSpread, kLinear };

struct EmptyReason {
  EmptyStep step = EmptyStep::kBands;
  Farkas farkas;  // for kLinear: the three half-planes and their weights
};

// The certificate's test of one cone (band_certificate.cc; the fast test in band_test.cc composes
// the same steps in double): the bands leave nothing, the box test of all receivers on the sector
// they leave fails, or the linear relaxation over that sector is empty for certain. `guide` are
// the members in double precision, which find the three half-planes to combine; their
// combination is then re-checked with the interval `members`. With `reason` from the double
// pass, a linear verdict is re-checked first with its own three half-planes, which spares the box
// test and building the whole relaxation twice; only if that fails are all the steps tried.
template <class Ops, class NT, class Bands, class Members>
bool cone_is_empty_linear(const Bands& bands, int count, const Members& members, const Member<double>* guide,
                          double t0, double t1, double rho_min, double rho_max, const EmptyReason* reason = nullptr) {
  double box[4] = {0, 0, 0, 0};
  if (!cone_sector<Ops, NT>(bands, count, members, t0, t1, rho_min, rho_max, box)) return true;
  if (reason && reason->step == EmptyStep::kLinear &&
      linear_excludes<Ops, NT>(members, count + 1, box[0], box[1], box[2], box[3], reason->farkas)) {
    return true;
  }
  if (spread_is_empty<Ops, NT>(members, count + 1, box[0], box[1], box[2], box[3])) return true;
  LinearPiece<DoubleOps, double> guess;
  linear_relaxation<DoubleOps, double>(guide, count + 1, box[0], box[1], box[2], box[3], &guess);
  Farkas farkas;
  if (!clip_is_empty(guess, &farkas)) return false;
  LinearPiece<Ops, NT> piece;
  linear_relaxation<Ops, NT>(members, count + 1, box[0], box[1], box[2], box[3], &piece);
  return farkas_excludes(piece, farkas);
}

}  // namespace tdoa::search::kernel
