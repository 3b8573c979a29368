#!/usr/bin/env python3
"""Number of solutions of the offset systems our minimal solvers use, by a Groebner basis over
a prime field (sympy) on random data: the dimension of the quotient ring is the number of
complex solutions, counted with multiplicity, for generic data (random values mod p stand for
generic measurements: every minimal case's measurement map is dominant).

The systems are built exactly as in src/minimal/: g_ij = f_ij^2 - 2 f_ij o_j, the compacted
F^_ij = g_ij - g_0j - g_i0 + g_00, the rank constraints (minors of F^), and the distance
equations (maximal minors of W, distance_constraints.h); for (3,5) the closed-form chart in
(o_0, mu) of plane_receivers_line_senders_3r5s.cc.

    /usr/bin/python3 docs/minimal/count_solutions.py [case ...]   (cases: 9r3s 3r5s 5r2s 4r3s 4r9s)
"""
import itertools
import random
import sys
import time
from functools import lru_cache

import sympy as sp

P = 32003


def poly(expr, gens):
    return sp.Poly(expr, *gens, modulus=P)


def inverse(x):
    return pow(int(x) % P, P - 2, P)


def maximal_minors(rows):
    """Every maximal minor of a tall matrix of polynomials, sub-minors shared."""
    columns = len(rows[0])

    @lru_cache(maxsize=None)
    def minor(subset):
        column = columns - len(subset)
        if len(subset) == 1:
            return rows[subset[0]][column]
        total = None
        for position, r in enumerate(subset):
            term = rows[r][column] * minor(subset[:position] + subset[position + 1:])
            if position % 2:
                term = -term
            total = term if total is None else total + term
        return total

    return [minor(s) for s in itertools.combinations(range(len(rows)), columns)]


def compacted(f, o, gens):
    k, n = len(f), len(f[0])
    g = [[poly(f[i][j] ** 2 - 2 * f[i][j] * o[j], gens) for j in range(n)] for i in range(k)]
    return [[g[i][j] - g[0][j] - g[i][0] + g[0][0] for j in range(1, n)] for i in range(1, k)]


def distance_rows(f, o, gens, low, receivers_lower):
    """Rows of W: monomials of r~^T H r~, -2 r~, -(d^2 differences to sensor 0 of the other set)."""
    F = compacted(f, o, gens)
    if not receivers_lower:
        F = [list(col) for col in zip(*F)]
    rows = []
    for a, r in enumerate(F):
        quadratic = []
        for p in range(low):
            for q in range(p, low):
                quadratic.append(r[p] * r[p] if p == q else r[p] * r[q] * 2)
        if receivers_lower:
            difference = (f[a + 1][0] - o[0]) ** 2 - (f[0][0] - o[0]) ** 2
        else:
            difference = (f[0][a + 1] - o[a + 1]) ** 2 - (f[0][0] - o[0]) ** 2
        rows.append(quadratic + [r[p] * (-2) for p in range(low)] + [-poly(difference, gens)])
    return rows


def rank_minors(f, o, gens, rank):
    F = compacted(f, o, gens)
    out = []
    for rs in itertools.combinations(range(len(F)), rank + 1):
        for cs in itertools.combinations(range(len(F[0])), rank + 1):
            out.append(sp.Matrix([[F[r][c].as_expr() for c in cs] for r in rs]).det())
    return [poly(sp.expand(e), gens) for e in out]


def random_data(k, n):
    return [[random.randrange(1, P) for _ in range(n)] for _ in range(k)]


def system_9r3s():
    o = sp.symbols("o0:3")
    return o, maximal_minors(distance_rows(random_data(9, 3), o, o, 2, True))


def system_5r2s():
    o = sp.symbols("o0:2")
    return o, maximal_minors(distance_rows(random_data(5, 2), o, o, 1, True))


def system_4r3s():
    o = sp.symbols("o0:3")
    f = random_data(4, 3)
    return o, rank_minors(f, o, o, 1) + maximal_minors(distance_rows(f, o, o, 1, True))


def system_3r5s():
    """The (o_0, mu) chart: rows of F^ proportional, F^_2j = mu F^_1j."""
    o0, mu = sp.symbols("o0 mu")
    gens = (o0, mu)
    f = random_data(3, 5)
    a = lambda i, j: f[i][j] ** 2 - f[0][j] ** 2 - f[i][0] ** 2 + f[0][0] ** 2
    c = lambda i, j: -2 * (f[i][j] - f[0][j])
    bp, bq = 2 * (f[1][0] - f[0][0]), 2 * (f[2][0] - f[0][0])
    rows = []
    for j in range(1, 5):
        kappa = c(2, j) * inverse(c(1, j))
        big_a = (a(2, j) - kappa * a(1, j)) + (bq - kappa * bp) * o0
        denominator = mu - kappa
        scaled_offset = (big_a - (a(1, j) + bp * o0) * denominator) * inverse(c(1, j))
        t = f[0][j] * denominator - scaled_offset
        t0 = f[0][0] - o0
        rows.append([poly(big_a ** 2, gens), poly(-2 * big_a * denominator, gens),
                     poly(-(t ** 2 - t0 ** 2 * denominator ** 2), gens)])
    return gens, maximal_minors(rows)


def system_4r9s():
    """The open case, in the chart of system_3r5s one dimension up: F^ (3 x 8) has rank 2, so
    row 3 = l1 row 1 + l2 row 2, which gives every o_j (j >= 1) as a rational function of
    (o_0, l1, l2); the 28 maximal minors of W (8 x 6), each row multiplied by the square of its
    denominator, are then polynomials of degree 22 in these 3 unknowns."""
    o0, l1, l2 = sp.symbols("o0 l1 l2")
    gens = (o0, l1, l2)
    f = random_data(4, 9)
    a = lambda i, j: f[i][j] ** 2 - f[0][j] ** 2 - f[i][0] ** 2 + f[0][0] ** 2
    b = lambda i: 2 * (f[i][0] - f[0][0])
    c = lambda i, j: -2 * (f[i][j] - f[0][j])
    rows = []
    for j in range(1, 9):
        numerator = l1 * (a(1, j) + b(1) * o0) + l2 * (a(2, j) + b(2) * o0) - a(3, j) - b(3) * o0
        denominator = c(3, j) - l1 * c(1, j) - l2 * c(2, j)  # o_j = numerator / denominator
        s1 = (a(1, j) + b(1) * o0) * denominator + c(1, j) * numerator  # F^_1j times the denominator
        s2 = (a(2, j) + b(2) * o0) * denominator + c(2, j) * numerator
        t = f[0][j] * denominator - numerator
        t0 = f[0][0] - o0
        rows.append([poly(s1 * s1, gens), poly(2 * s1 * s2, gens), poly(s2 * s2, gens),
                     poly(-2 * s1 * denominator, gens), poly(-2 * s2 * denominator, gens),
                     poly(-(t ** 2 - t0 ** 2 * denominator ** 2), gens)])
    return gens, maximal_minors(rows)


def count(gens, polys):
    basis = sp.groebner([p.as_expr() for p in polys], *gens, modulus=P, order="grevlex")
    if not basis.is_zero_dimensional:
        return None, basis
    leading = [sp.Poly(g, *gens, modulus=P).monoms(order="grevlex")[0] for g in basis.exprs]
    bound = max(max(m) for m in leading) + 1
    standard = [e for e in itertools.product(range(bound), repeat=len(gens))
                if not any(all(e[v] >= m[v] for v in range(len(gens))) for m in leading)]
    return len(standard), basis


CASES = {"9r3s": (system_9r3s, 75), "3r5s": (system_3r5s, 16), "5r2s": (system_5r2s, 10), "4r3s": (system_4r3s, 6),
         "4r9s": (system_4r9s, "unsolved")}

if __name__ == "__main__":
    random.seed(1)
    for name in sys.argv[1:] or [c for c in CASES if c != "4r9s"]:
        build, paper = CASES[name]
        start = time.time()
        gens, polys = build()
        solutions, _ = count(gens, polys)
        found = "not zero-dimensional" if solutions is None else f"{solutions} solutions"
        print(f"{name}: {len(polys)} equations of degree {max(p.total_degree() for p in polys)} in {len(gens)} unknowns: "
              f"{found} (paper: {paper}), {time.time() - start:.0f} s", flush=True)
