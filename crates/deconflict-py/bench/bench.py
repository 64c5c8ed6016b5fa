"""Benchmark of the Python binding against the same calls from Rust (not a test).

    python crates/deconflict-py/bench/bench.py [--quick]

1. `decide_all` on n = 10^4 vehicles (all-to-all sensing, and within a range R holding ~10
   neighbours each), best of 3, against `decide_snapshot` timed inside Rust on the same arrays
   (the native `bench_decide_all`): the ratio is the binding's cost.
2. `Controller.decide` per call from Python (k = 0 and k = 10 sensed vehicles, as a NumPy
   array and as a list of tuples), against the same call in a Rust loop (`bench_decide`):
   the difference is the per-call overhead.
"""

import math
import sys
import time

import numpy as np

import deconflict as dc
from deconflict import _native


def disc(n, density, rng):
    """n vehicles uniform on a disc holding `density` vehicles per unit area."""
    radius = math.sqrt(n / (math.pi * density))
    r = radius * np.sqrt(rng.uniform(0, 1, n))
    a = rng.uniform(0, 2 * math.pi, n)
    return np.column_stack(
        [r * np.cos(a), r * np.sin(a), rng.uniform(-math.pi, math.pi, n), np.ones(n)]
    )


def best(f, repeats):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def main(quick):
    rng = np.random.default_rng(0)
    n = 2000 if quick else 10_000
    # R = 4 on a disc of 0.2 vehicles per unit area: pi * 16 * 0.2 ~ 10 neighbours.
    states = disc(n, 0.2, rng)
    u_d = np.zeros(n)
    print(f"decide_all, n = {n} (best of 3)")
    for label, sensing_range in (("all-to-all", None), ("within R = 4 (~10 sensed)", 4.0)):
        py = best(lambda: dc.decide_all(states, u_d, sensing_range=sensing_range), 3)
        rust = _native.bench_decide_all(states, u_d, 3, None, sensing_range)
        print(f"  {label:28s} Python {py * 1e3:9.2f} ms   Rust {rust * 1e3:9.2f} ms   ratio {py / rust:5.3f}")

    calls = 20_000 if quick else 200_000
    own = (0.0, 0.0, 0.3, 1.0)
    near = disc(10, 0.2, rng)
    print(f"Controller.decide, {calls} calls")
    c = dc.Controller()
    for label, others in (
        ("k = 0", None),
        ("k = 10, NumPy (10, 4)", near),
        ("k = 10, list of tuples", [tuple(r) for r in near]),
    ):
        start = time.perf_counter()
        for _ in range(calls):
            c.decide(own, 0.0, others)
        py = (time.perf_counter() - start) / calls
        rust = _native.bench_decide(own, 0.0, [] if others is None else others, calls)
        print(
            f"  {label:24s} Python {py * 1e9:8.0f} ns   Rust {rust * 1e9:8.0f} ns   "
            f"overhead {(py - rust) * 1e9:8.0f} ns"
        )


if __name__ == "__main__":
    main("--quick" in sys.argv)
