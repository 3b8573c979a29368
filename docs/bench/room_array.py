#!/usr/bin/env python3
"""Writes a compact microphone array in a room (SEARCH.md, "Aperture"): 4 receivers within 0.15 m
of the centre of an 8 x 6 m room, 12 claps uniform in the room, one every 0.5 s, 343 m/s, times
jittered uniformly within +-10 us; the file states eps 11 us, diameter 10 m and aperture 0.3 m.

    /usr/bin/python3 docs/bench/room_array.py OUT.csv [--no-aperture]
"""
import sys

import numpy as np


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    rng = np.random.default_rng(3)
    c, n, m = 343.0, 4, 12
    angle = rng.random(n) * 2 * np.pi
    receivers = np.array([4.0, 3.0]) + 0.15 * np.sqrt(rng.random(n))[:, None] * np.stack(
        [np.cos(angle), np.sin(angle)], 1)
    sources = rng.random((m, 2)) * np.array([8.0, 6.0])
    emitted = 0.5 * np.arange(m) + rng.random(m) * 0.1
    times = emitted[:, None] + np.linalg.norm(sources[:, None, :] - receivers[None, :, :], axis=2) / c
    times += rng.uniform(-1e-5, 1e-5, (m, n))
    with open(sys.argv[1], "w") as out:
        out.write("# speed: 343\n# eps: 1.1e-05\n# diameter: 10\n")
        if "--no-aperture" not in sys.argv:
            out.write("# aperture: 0.3\n")
        out.write("signal," + ",".join(f"m{i + 1}" for i in range(n)) + "\n")
        for j in range(m):
            out.write(f"s{j + 1}," + ",".join(f"{times[j, i]:.9f}" for i in range(n)) + "\n")


if __name__ == "__main__":
    main()
