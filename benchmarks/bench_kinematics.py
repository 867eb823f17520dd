"""Speed of the quasi-static kinematics (target: a 61-point bump sweep of one corner in
at most 20 ms after model construction).

Run: ``python benchmarks/bench_kinematics.py [VEHICLE_DIR]``. Prints the median of
repeated runs; nothing is asserted (this is a measurement, not a test).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

from fsae_mbs import load_vehicle
from fsae_mbs.kinematics import (
    CornerKinematics,
    axle_metrics,
    axle_ride_height_and_roll,
    elastic_model,
    sweep_roll,
)

REFERENCE_CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"
TARGET_BUMP_MS = 20.0


def median_ms(function, repeats: int = 30) -> float:
    """Median wall time of ``function()``, ms (after one warm-up call)."""
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)


def main(vehicle_dir: Path = REFERENCE_CAR) -> None:
    vehicle = load_vehicle(vehicle_dir)
    start = time.perf_counter()
    corner = CornerKinematics(vehicle, "front", "left")
    build_ms = (time.perf_counter() - start) * 1e3
    travel = np.linspace(-0.03, 0.03, 61)
    rows = [
        ("CornerKinematics construction (front left, incl. alignment)", build_ms, 1),
        ("61-point bump sweep, front corner", median_ms(lambda: corner.sweep_bump(travel)), 61),
    ]
    rear = CornerKinematics(vehicle, "rear", "right")
    rows.append(
        ("61-point bump sweep, rear corner", median_ms(lambda: rear.sweep_bump(travel)), 61)
    )
    wide = np.linspace(-0.06, 0.06, 61)
    rows.append(
        ("61-point bump sweep +-60 mm, front", median_ms(lambda: corner.sweep_bump(wide)), 61)
    )
    grid = np.meshgrid(np.linspace(-0.03, 0.03, 31), np.linspace(-0.025, 0.025, 31))
    rows.append(("31 x 31 bump-steer grid, front corner",
                 median_ms(lambda: corner.solve(*grid), 10), 961))  # fmt: skip
    roll = np.radians(np.linspace(-3.0, 3.0, 31))
    rows.append(("31-point roll sweep, front axle (2 corners)",
                 median_ms(lambda: sweep_roll(vehicle, "front", roll), 10), 31))  # fmt: skip
    rows.append(("axle_metrics, front (design report)",
                 median_ms(lambda: axle_metrics(vehicle, "front"), 5), 1))  # fmt: skip
    start = time.perf_counter()
    elastic_model(vehicle, "rear")
    rows.append(("elastic axle model construction (rear)", (time.perf_counter() - start) * 1e3, 1))
    rng = np.random.default_rng(0)
    fl, fr = rng.uniform(300.0, 1100.0, 400), rng.uniform(300.0, 1100.0, 400)
    k = rng.uniform(3e4, 9e4, 400)
    rows.append(("axle_ride_height_and_roll, 400 samples (loads, spring rate)",
                 median_ms(lambda: axle_ride_height_and_roll(vehicle, "rear", fl, fr, k), 10),
                 400))  # fmt: skip
    print(f"fsae_mbs kinematics benchmark ({vehicle.name}), median wall times")
    for name, ms, points in rows:
        per_point = f"{ms / points * 1e3:8.1f} us/point" if points > 1 else ""
        print(f"  {name:<62s} {ms:8.2f} ms {per_point}")
    bump_ms = rows[1][1]
    verdict = "meets" if bump_ms <= TARGET_BUMP_MS else "MISSES"
    print(f"61-point bump sweep: {bump_ms:.2f} ms, {verdict} the {TARGET_BUMP_MS:.0f} ms target")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else REFERENCE_CAR)
