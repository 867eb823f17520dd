"""Benchmark of the minimum-lap-time optimal control on the AMZ FSG track.

Run: ``python benchmarks/bench_ocp.py [--schemes] [--solvers]``. One core: the script pins
itself to CPU 0 and sets the BLAS/OpenMP thread counts to 1 before numpy and CasADi load.

Prints: set-up and solve wall times, IPOPT iterations and status, the optimal lap on the
1 m grid, the quasi-static lap on the centreline and the margin, the same OCP held on the
centreline (how much of the margin is the racing line), the quasi-static lap on the
OCP's racing line (target: within 2 % of the OCP), the freed ride-height and
spring-rate offsets with the time gained, a warm-started parameter case, the meta-model
fit errors and the CasADi-vs-numpy tyre error. ``--schemes`` adds the grid and collocation
study (trapezoidal 0.5/1/2 m, Radau degree 2 and 3 at 1 m); ``--solvers`` adds SPRAL.
"""

from __future__ import annotations

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"
if hasattr(os, "sched_setaffinity"):
    os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
FSG = REPO / "tests" / "data" / "tracks" / "amz_fssim_FSG_centreline.csv"
VEHICLE_DIR = REPO / "vehicles" / "fsae_reference"
#: Target: the optimal status in at most 20 s of wall time on one core (fit, build, guess, solve).
TIME_LIMIT_S = 20.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--schemes", action="store_true", help="grid and collocation study")
    parser.add_argument("--solvers", action="store_true", help="MUMPS against SPRAL")
    args = parser.parse_args()
    if not FSG.is_file():
        print(f"track {FSG} not found (it ships in tests/data/tracks)")
        return 1
    started = time.perf_counter()
    from fsae_mbs.lapsim.lap import simulate_lap
    from fsae_mbs.ocp.car import car_from_vehicle, fit_metamodels
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem
    from fsae_mbs.ocp.settings import OcpSettings
    from fsae_mbs.track import load_track
    from fsae_mbs.vehicle.folder import load_vehicle

    vehicle = load_vehicle(VEHICLE_DIR)
    track = load_track(FSG, step_m=1.0)
    imports = time.perf_counter() - started

    tick = time.perf_counter()
    models = fit_metamodels(vehicle)
    fit_time = time.perf_counter() - tick
    tick = time.perf_counter()
    problem = MinimumLapTimeProblem(
        car_from_vehicle(vehicle, metamodels=models), track, OcpSettings(step_m=1.0)
    )
    nlp_time = time.perf_counter() - tick
    tick = time.perf_counter()
    quasi_static = simulate_lap(vehicle, problem.track)
    qss_time = time.perf_counter() - tick
    baseline = problem.solve(initial_guess=quasi_static)
    total = fit_time + nlp_time + qss_time + baseline.solve_time_s

    print(
        f"FSG centreline {track.length_m:.1f} m, {problem.grid.n_points} points (1 m), "
        f"trapezoidal, MUMPS, one core"
    )
    print(f"  imports + vehicle + track     {imports:6.2f} s")
    print(f"  suspension meta-model fit     {fit_time:6.2f} s")
    print(f"  NLP build (assembled derivs)  {nlp_time:6.2f} s")
    print(f"  quasi-static lap (guess)      {qss_time:6.2f} s")
    print(
        f"  IPOPT solve                   {baseline.solve_time_s:6.2f} s, "
        f"{baseline.iterations} iterations, {baseline.solver_status}"
    )
    verdict = "PASS" if baseline.success and total <= TIME_LIMIT_S else "FAIL"
    print(
        f"  total (fit + build + guess + solve) {total:6.2f} s  [{verdict}: limit "
        f"{TIME_LIMIT_S:.0f} s]"
    )
    if not baseline.success:
        print(f"  {baseline.message}")
        return 1
    print(
        f"  optimal lap                   {baseline.lap_time_s:.3f} s "
        f"(control-rate penalty {baseline.regularisation_s * 1e3:.2f} ms)"
    )
    print(f"  quasi-static lap, centreline  {quasi_static.lap_time_s:.3f} s")
    margin = quasi_static.lap_time_s - baseline.lap_time_s
    print(
        f"  margin                        {margin:.3f} s "
        f"({100 * margin / quasi_static.lap_time_s:.1f} %)"
    )
    _centreline_split(vehicle, track, models, quasi_static, baseline)
    _racing_line_agreement(vehicle, problem, baseline)
    _free_parameters(problem, baseline)
    _study(problem, baseline, quasi_static)
    _fit_errors(models)
    _tyre_error(vehicle)
    if args.schemes:
        _schemes(vehicle, track, models, quasi_static)
    if args.solvers:
        _solvers(vehicle, track, models, quasi_static)
    return 0


def _centreline_split(vehicle, track, models, quasi_static, baseline):
    """The same OCP with the car held on the centreline (1 cm either side)."""
    from fsae_mbs.ocp.car import car_from_vehicle
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem
    from fsae_mbs.ocp.settings import OcpSettings

    narrow = MinimumLapTimeProblem(
        car_from_vehicle(vehicle, metamodels=models), track, OcpSettings(step_m=1.0)
    )
    half = narrow.car.half_width_m + 0.01
    width = np.full(track.s_m.shape, half)
    on_line = dataclasses.replace(track, width_left_m=width, width_right_m=width)
    narrow = MinimumLapTimeProblem(
        car_from_vehicle(vehicle, metamodels=models), on_line, OcpSettings(step_m=1.0)
    )
    held = narrow.solve(initial_guess=quasi_static)
    if not held.success:
        print(f"  OCP on the centreline: {held.message}")
        return
    print(
        f"  OCP held on the centreline    {held.lap_time_s:.3f} s ({held.iterations} it, "
        f"{held.solve_time_s:.2f} s): model vs quasi-static "
        f"{quasi_static.lap_time_s - held.lap_time_s:.3f} s, racing line "
        f"{held.lap_time_s - baseline.lap_time_s:.3f} s"
    )


def _racing_line_agreement(vehicle, problem, baseline):
    """The quasi-static lap on the OCP's racing line (target: within 2 % of the OCP)."""
    import tempfile

    from fsae_mbs.lapsim.lap import simulate_lap
    from fsae_mbs.ocp.line import write_racing_line
    from fsae_mbs.track import load_track

    with tempfile.TemporaryDirectory() as folder:
        line = load_track(write_racing_line(baseline, problem.track, Path(folder) / "line.csv"))
        on_line = simulate_lap(vehicle, line).lap_time_s
    gap = 100 * (on_line - baseline.lap_time_s) / on_line
    print(f"  quasi-static on the OCP line  {on_line:.3f} s ({gap:.1f} % slower than the OCP)")


def _free_parameters(problem, baseline):
    tuned = problem.solve(free=("ride_height", "spring_rate"), warm_start=baseline)
    print(
        f"  free ride height + springs    {tuned.message}, {tuned.solve_time_s:.2f} s "
        "(warm start from the baseline)"
    )
    if tuned.success:
        gain_ms = (baseline.lap_time_s - tuned.lap_time_s) * 1e3
        print(f"    gain against the set-up     {gain_ms:.1f} ms")
        for key, value in tuned.parameters.items():
            print(f"    {key:<34s} {value:.6g}")


def _study(problem, baseline, quasi_static):
    case = {"spring_rate_offset_front_n_per_m": 8000.0, "ride_height_offset_rear_m": 0.004}
    warm = problem.solve(parameters=case, warm_start=baseline)
    cold = problem.solve(parameters=case, initial_guess=quasi_static)
    print(
        f"  parameter case, warm start    {warm.iterations} it, {warm.solve_time_s:.2f} s "
        f"(cold: {cold.iterations} it, {cold.solve_time_s:.2f} s); lap "
        f"{warm.best_iterate_lap_time_s:.3f} / {cold.best_iterate_lap_time_s:.3f} s"
    )


def _fit_errors(models):
    for axle, meta in models.items():
        e = meta.fit_errors()
        print(
            f"  meta-model {axle:<5s} ({meta.samples} samples, {meta.unreachable} beyond travel): "
            f"ride height RMS {e['ride_height_rms_mm']:.2f} mm "
            f"(max {e['ride_height_max_mm']:.2f}), "
            f"roll RMS {e['roll_rms_deg']:.3f} deg (max {e['roll_max_deg']:.3f})"
        )


def _tyre_error(vehicle):
    from fsae_mbs.tyre.casadi_pac2002 import tyre_force_function

    tyre = vehicle.tyre
    grids = np.meshgrid(
        np.linspace(50, 3000, 25),
        np.linspace(-0.3, 0.3, 25),
        np.radians(np.linspace(-15, 15, 25)),
        np.radians([-2.0, 0.0, 2.0]),
    )
    fz, kappa, alpha, gamma = (g.ravel() for g in grids)
    reference = tyre.evaluate(fz=fz, kappa=kappa, alpha=alpha, gamma=gamma, vx=15.0)
    fx, fy = tyre_force_function(tyre).map(fz.size)(fz, kappa, alpha, gamma, np.full(fz.size, 15.0))
    worst = 0.0
    for mine, theirs in ((fx, reference.fx), (fy, reference.fy)):
        mine = np.asarray(mine).ravel()
        scale = np.maximum(np.abs(theirs), 1.0)
        worst = max(worst, float(np.max(np.abs(mine - theirs) / scale)))
    print(f"  CasADi vs numpy PAC2002       worst relative error {worst:.1e} on {fz.size} points")


def _schemes(vehicle, track, models, quasi_static):
    from fsae_mbs.ocp.car import car_from_vehicle
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem
    from fsae_mbs.ocp.settings import OcpSettings

    print("  grid and collocation study (cold starts):")
    cases = [
        ("trapezoidal", 2.0, 3),
        ("trapezoidal", 1.0, 3),
        ("trapezoidal", 0.5, 3),
        ("radau", 1.0, 2),
        ("radau", 1.0, 3),
        ("radau", 2.0, 3),
    ]
    for scheme, step, degree in cases:
        settings = OcpSettings(step_m=step, scheme=scheme, radau_degree=degree)
        problem = MinimumLapTimeProblem(
            car_from_vehicle(vehicle, metamodels=models), track, settings
        )
        result = problem.solve(initial_guess=quasi_static)
        label = f"{scheme} {step:g} m" + (f" d={degree}" if scheme == "radau" else "")
        print(
            f"    {label:<22s} {problem.grid.n_points:5d} points: "
            f"lap {result.best_iterate_lap_time_s:.4f} s, {result.iterations} it, "
            f"{result.solve_time_s:.2f} s, {result.solver_status}"
        )


def _solvers(vehicle, track, models, quasi_static):
    from fsae_mbs.ocp.car import car_from_vehicle
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem
    from fsae_mbs.ocp.settings import OcpSettings

    for solver in ("mumps", "spral"):
        settings = OcpSettings(step_m=1.0, linear_solver=solver)
        problem = MinimumLapTimeProblem(
            car_from_vehicle(vehicle, metamodels=models), track, settings
        )
        result = problem.solve(initial_guess=quasi_static)
        print(
            f"  linear solver {solver:<6s} {result.iterations} it, {result.solve_time_s:.2f} s, "
            f"{result.solver_status}"
        )


if __name__ == "__main__":
    sys.exit(main())
