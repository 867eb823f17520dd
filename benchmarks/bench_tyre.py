"""Tyre speed: reading a .tir file, 10^6 vectorised evaluations and the 4-wheel scalar path.

Run on demand (not a test): ``python benchmarks/bench_tyre.py``. Budgets: the .tir file
read (TeimOrbit parse) in under 5 ms; 10^6 (fx, fy, mz) evaluations <= 1 s; all four
wheels through the scalar path <= 100 us.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from fsae_mbs.io.teimorbit import read_teimorbit
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.tyre.transient import advance_slip_state

TIR = (
    Path(__file__).resolve().parents[1]
    / "vehicles"
    / "fsae_reference"
    / "tyre"
    / "fsae_r25b_18x6-10.tir"
)
WHEELS = [
    (700.0, 0.04, 0.05, 0.01, 15.0),
    (650.0, 0.05, 0.04, -0.01, 15.0),
    (720.0, -0.03, 0.06, 0.02, 15.0),
    (690.0, 0.02, -0.03, 0.0, 15.0),
]


def vectorised(tyre: Pac2002Tyre, n: int = 10**6, repeats: int = 3) -> list[float]:
    rng = np.random.default_rng(1)
    fz = rng.uniform(200.0, 1500.0, n)
    kappa = rng.uniform(-0.2, 0.2, n)
    alpha = rng.uniform(-0.2, 0.2, n)
    gamma = rng.uniform(-0.05, 0.05, n)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        tyre.evaluate(fz, kappa, alpha, gamma, 15.0)
        times.append(time.perf_counter() - start)
    return times


def scalar_four_wheels(tyre: Pac2002Tyre, calls: int = 20_000) -> float:
    forces = tyre.operating_point().forces
    best = float("inf")
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(calls // 5):
            for wheel in WHEELS:
                forces(*wheel)
        best = min(best, (time.perf_counter() - start) / (calls // 5))
    return best


def transient_four_wheels(calls: int = 20_000) -> float:
    start = time.perf_counter()
    for _ in range(calls):
        for _ in range(4):
            advance_slip_state(0.01, 0.02, 15.0, -0.3, 0.5, 1e-3, 0.15, 0.18)
    return (time.perf_counter() - start) / calls


def read_tir_file(repeats: int = 20) -> float:
    """The shortest of ``repeats`` reads of the .tir file, s."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        read_teimorbit(TIR)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    print(f"reading the .tir file: {read_tir_file() * 1e3:.2f} ms, best of 20 (budget 5 ms)")
    tyre = Pac2002Tyre.from_tir(TIR)
    times = vectorised(tyre)
    print(
        f"vectorised, 10^6 points, all outputs: first {times[0]:.3f} s, best {min(times):.3f} s "
        "(budget 1 s)"
    )
    per_call = scalar_four_wheels(tyre)
    print(
        f"scalar path, 4 wheels (fx, fy, mz, mx, my): {per_call * 1e6:.1f} us per call "
        "(budget 100 us)"
    )
    print(f"transient slip step, 4 wheels: {transient_four_wheels() * 1e6:.1f} us per call")
    single = np.array([700.0])
    start = time.perf_counter()
    for _ in range(200):
        tyre.evaluate(single, 0.05, 0.05, 0.01, 15.0)
    one_point_us = (time.perf_counter() - start) / 200 * 1e6
    print(f"numpy path on one point, for comparison: {one_point_us:.0f} us")


if __name__ == "__main__":
    main()
