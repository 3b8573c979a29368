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

// The half-planes of the relaxation over the box [x_lo, x_hi] x [y_lo, y_hi]: the box's four
// sides first (bottom, right, top, left), then one per ordered pair of receivers.
template <class Ops, class NT, class Members>
void linear_relaxation(const Members& members, int member_count, double x_lo, double x_hi, double y_lo, double y_hi,
                       LinearPiece<Ops, NT>* piece) {
  const double s0x = 0.5 * (x_lo + x_hi), s0y = 0.5 * (y_lo + y_hi);
  piece->s0x = s0x, piece->s0y = s0y;
  const NT hx = Ops::max(NT(x_hi) - s0x, NT(s0x) - x_lo), hy = Ops::max(NT(y_hi) - s0y, NT(s0y) - y_lo);
  piece->hx = hx, piece->hy = hy;
  const NT zero = Ops::from(0), one = Ops::from(1);
  piece->planes[0] = {zero, -one, hy};
  piece->planes[1] = {one, zero, hx};
  piece->planes[2] = {zero, one, hy};
  piece->planes[3] = {-one, zero, hx};
  piece->count = 4;

  const int k = std::min(member_count, kMaxLinearMembers);
  const NT squared_reach = hx * hx + hy * hy;
  const NT reach = Ops::sqrt(squared_reach);
  // Per receiver: near >= near0 + near . delta and far <= far0 + far . delta, where near and far
  // are the least and the greatest distance from the source to the receiver's box.
  NT near_x[kMaxLinearMembers], near_y[kMaxLinearMembers], near0[kMaxLinearMembers];
  NT far_x[kMaxLinearMembers], far_y[kMaxLinearMembers], far0[kMaxLinearMembers];
  for (int i = 0; i < k; ++i) {
    const auto& m = members[i];
    // Near: for any unit vector n, the distance to the box is at least n . S - max over the box of
    // n . M; n points from the box's nearest point to S0, which makes it exact at S0.
    const double px = std::clamp(s0x, Ops::lower(m.x_lo), Ops::upper(m.x_hi));
    const double py = std::clamp(s0y, Ops::lower(m.y_lo), Ops::upper(m.y_hi));
    const double vx = s0x - px, vy = s0y - py;
    if (vx != 0 || vy != 0) {
      const NT length = Ops::sqrt(NT(vx) * vx + NT(vy) * vy);
      const NT nx = NT(vx) / length, ny = NT(vy) / length;
      const NT support_x = vx > 0 ? m.x_hi : m.x_lo, support_y = vy > 0 ? m.y_hi : m.y_lo;
      near_x[i] = nx, near_y[i] = ny;
      near0[i] = nx * (NT(s0x) - support_x) + ny * (NT(s0y) - support_y);
    } else {
      near_x[i] = zero, near_y[i] = zero, near0[i] = zero;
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
      far_x[i] = affine_x ? wx / rho0 : zero, far_y[i] = affine_y ? wy / rho0 : zero;
      far0[i] = rho0 + moved / (2 * rho0);
    } else {
      far_x[i] = zero, far_y[i] = zero, far0[i] = rho0 + Ops::sqrt(moved);
    }
  }
  for (int i = 0; i < k; ++i) {
    for (int l = 0; l < k; ++l) {
      if (i == l) continue;
      const auto& mi = members[i];
      const auto& ml = members[l];
      piece->planes[piece->count++] = {near_x[i] - far_x[l], near_y[i] - far_y[l],
                                       mi.d - ml.d + mi.tau + ml.tau + far0[l] - near0[i]};
    }
  }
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
  double excess[kMaxVertices];
  for (int c = 4; c < piece.count; ++c) {
    const HalfPlane<double>& h = piece.planes[c];
    bool any_inside = false, any_outside = false;
    int lowest = 0;
    for (int v = 0; v < n; ++v) {
      excess[v] = h.ax * vx[cur][v] + h.ay * vy[cur][v] - h.b;
      (excess[v] <= 0 ? any_inside : any_outside) = true;
      if (excess[v] < excess[lowest]) lowest = v;
    }
    if (!any_outside) continue;
    if (!any_inside) {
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
// delta in it, v . delta >= -(|v_x| hx + |v_y| hy) > the sum's right-hand side.
template <class Ops, class NT>
bool farkas_excludes(const LinearPiece<Ops, NT>& piece, const Farkas& f) {
  const HalfPlane<NT>& hc = piece.planes[f.c];
  const HalfPlane<NT>& hp = piece.planes[f.p];
  const HalfPlane<NT>& hq = piece.planes[f.q];
  const NT vx = hc.ax + NT(f.mu_p) * hp.ax + NT(f.mu_q) * hq.ax;
  const NT vy = hc.ay + NT(f.mu_p) * hp.ay + NT(f.mu_q) * hq.ay;
  const NT rhs = hc.b + NT(f.mu_p) * hp.b + NT(f.mu_q) * hq.b;
  const NT total = rhs + Ops::max(vx, -vx) * piece.hx + Ops::max(vy, -vy) * piece.hy;
  return Ops::certainly_less(total, Ops::from(0));
}

// The certificate's test of one cone (band_certificate.cc; the fast test in band_test.cc composes
// the same steps in double): the bands leave nothing, the box test of all receivers on the sector
// they leave fails, or the linear relaxation over that sector is empty for certain. `guide` are
// the members in double precision, which find the three half-planes to combine; their
// combination is then re-checked with the interval `members`.
template <class Ops, class NT, class Bands, class Members>
bool cone_is_empty_linear(const Bands& bands, int count, const Members& members, const Member<double>* guide,
                          double t0, double t1, double rho_min, double rho_max) {
  double box[4] = {0, 0, 0, 0};
  if (!cone_sector<Ops, NT>(bands, count, members, t0, t1, rho_min, rho_max, box)) return true;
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
