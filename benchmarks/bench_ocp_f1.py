"""Benchmark and case study of the Perantoni & Limebeer (2014) F1 car on Catalunya.

Run: ``python benchmarks/bench_ocp_f1.py [--points N] [--no-cases]``. One core (pinned,
BLAS/OpenMP threads 1). Prints the plain car's solve (set-up and IPOPT wall times,
iterations, lap) and the published heave-spring / ride-height cases: A baseline, B
ride-height offsets free, C heave-stiffness offsets free, D both (each warm-started from
A), with the optimal parameters in the source's SAE axes, the gains against A and the
parameters that end on a bound.
"""

from __future__ import annotations

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})

import argparse  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CATALUNYA = REPO / "tests" / "data" / "tracks" / "fastest_lap_catalunya.csv"
VEHICLE_DIR = REPO / "vehicles" / "f1_limebeer2014"
TIME_LIMIT_S = 15.0  #: target: Catalunya at 500 points in under 15 s on one core
CASES = {"A": (), "B": ("ride_height",), "C": ("spring_rate",), "D": ("ride_height", "spring_rate")}
#: Reported parameter, its SI key, and the factor and sign to the source's units and axes.
REPORTED = (
    ("front ride-height offset, mm (SAE)", "ride_height_offset_front_m", -1e3),
    ("rear ride-height offset, mm (SAE)", "ride_height_offset_rear_m", -1e3),
    ("front heave stiffness offset, kN/m", "spring_rate_offset_front_n_per_m", 1e-3),
    ("rear heave stiffness offset, kN/m", "spring_rate_offset_rear_n_per_m", 1e-3),
)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=500, help="grid points (default 500)")
    parser.add_argument("--no-cases", action="store_true", help="only the plain car's solve")
    args = parser.parse_args()
    from fsae_mbs.ocp.double_track import car_from_double_track, heave_case_bounds
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem
    from fsae_mbs.ocp.settings import OcpSettings
    from fsae_mbs.track import load_track
    from fsae_mbs.vehicle.double_track import load_heave_spring_case
    from fsae_mbs.vehicle.folder import load_vehicle

    vehicle = load_vehicle(VEHICLE_DIR)
    track = load_track(CATALUNYA, step_m=None)
    settings = OcpSettings(step_m=track.length_m / args.points)
    tick = time.perf_counter()
    problem = MinimumLapTimeProblem(car_from_double_track(vehicle), track, settings)
    build = time.perf_counter() - tick
    plain = problem.solve()
    total = build + plain.solve_time_s
    verdict = "PASS" if plain.success and total <= TIME_LIMIT_S else "FAIL"
    print(f"Catalunya {track.length_m:.0f} m, {problem.grid.n_points} points, one core")
    print(
        f"  plain car: build {build:.2f} s, IPOPT {plain.solve_time_s:.2f} s, "
        f"{plain.iterations} iterations, {plain.message}  [{verdict}: {TIME_LIMIT_S:.0f} s]"
    )
    if args.no_cases:
        return 0 if plain.success else 1
    case = load_heave_spring_case(VEHICLE_DIR)
    heave = MinimumLapTimeProblem(
        car_from_double_track(vehicle, case), track, settings, heave_case_bounds(case)
    )
    bounds = dict(zip(
        ("ride_height_offset_front_m", "ride_height_offset_rear_m",
         "spring_rate_offset_front_n_per_m", "spring_rate_offset_rear_n_per_m"),
        zip(*heave.bounds.as_arrays(), strict=True), strict=True,
    ))  # fmt: skip
    results = {}
    for name, free in CASES.items():
        warm = results.get("A")
        results[name] = heave.solve(free=free, warm_start=warm if warm and warm.success else None)
    base = results["A"].lap_time_s
    print("  heave-spring / ride-height case (lap s, gain ms against A, parameters):")
    for name, result in results.items():
        if not result.success:
            print(f"    {name}: {result.message}")
            continue
        gain = (base - result.lap_time_s) * 1e3 if base else float("nan")
        values = ", ".join(
            f"{label} {result.parameters[key] * scale:+.2f}" for label, key, scale in REPORTED
        )
        on_bound = [key for key in result.free_parameters if _on_bound(result, key, bounds)]
        print(f"    {name}: {result.lap_time_s:.3f} s, gain {gain:6.1f} ms, "
              f"{result.iterations} it, {result.solve_time_s:.1f} s; {values}; "
              f"on a bound: {', '.join(on_bound) or 'none'}")  # fmt: skip
    return 0


def _on_bound(result, key, bounds) -> bool:
    """True when a free parameter ends within 0.1 % of the span from one of its bounds."""
    low, high = bounds[key]
    value = result.parameters[key]
    return min(value - low, high - value) <= 1e-3 * (high - low)


if __name__ == "__main__":
    raise SystemExit(main())
