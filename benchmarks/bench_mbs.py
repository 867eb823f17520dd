"""Speed of the full multibody model: real-time factor, steps/s, Newton iterations, profile.

Run: ``python benchmarks/bench_mbs.py [--repeats 3] [--quick] [--against OLD_TREE]``. Not a
test; it prints its figures. Manoeuvre: the reference car with PAC2002 tyres,
10 s at 15 m/s in second gear: 3 s straight, steering ramped to 0.45 rad over 1 s, then a
steady turn to 10 s, throttle held by a PI speed loop (the driver runs every step). The
machine is shared: each configuration is run ``--repeats`` times and the best and median reported,
with CPU time (less sensitive to other processes) beside wall time.

``--against OLD_TREE`` (a tree of the old code, e.g. ``git archive <commit> | tar -x -C
OLD_TREE``) first runs the default configuration with the old code and with this tree
side by side, each in its own subprocess with ``PYTHONPATH`` pointing there, alternating
old and new ``--repeats`` times, and prints the median real-time factors and their ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from fsae_mbs import load_vehicle
from fsae_mbs.drivers.interface import DriverInputs
from fsae_mbs.mbs import Simulation, SimulationSettings, tyre_force
from fsae_mbs.mbs import runtime as runtime_module
from fsae_mbs.mbs import simulation as simulation_module

REPO = Path(__file__).resolve().parents[1]

SPEED = 15.0


class StraightThenTurn:
    """Straight for 3 s, steering ramp to 0.45 rad over 1 s, hold; PI throttle on speed."""

    def __init__(self):
        self.integral, self.last = 0.0, None

    def synchronize(self, state):
        t = state.time_s
        dt = 0.0 if self.last is None else t - self.last
        self.last = t
        error = SPEED - state.speed_m_per_s
        self.integral += error * dt
        throttle = min(max(0.25 + 0.6 * error + 0.5 * self.integral, 0.0), 1.0)
        steer = 0.45 * min(max(t - 3.0, 0.0), 1.0)
        return DriverInputs(steering_wheel_rad=steer, throttle=throttle, gear=2)

    def finished(self):
        return None


class Timers:
    """Wall time spent in the Python parts of each step (wraps the methods)."""

    @staticmethod
    def parts() -> dict:
        """Label -> (class, method) timed (looked up when timing: the ``--worker`` of an
        old tree imports this file too)."""
        return {
            "pre-step total": (simulation_module.Simulation, "_pre_step"),
            "post-step total": (simulation_module.Simulation, "_post_step"),
            "  tyres + aero (evaluate)": (runtime_module.ModelRuntime, "evaluate"),
            "    one tyre contact + PAC2002": (tyre_force.WheelContact, "evaluate"),
            "    state read (2 bulk calls)": (runtime_module.ModelRuntime, "read_state"),
            "  controls (brakes, driveline, coil-overs)": (
                runtime_module.ModelRuntime,
                "apply_controls",
            ),
            "  result rows (channel values)": (simulation_module.ChannelRecorder, "values"),
            "  driver call": (simulation_module.Simulation, "_call_driver"),
        }

    def __init__(self):
        parts = self.parts()
        self.total = dict.fromkeys(parts, 0.0)
        self._saved = []
        for label, (cls, name) in parts.items():
            original = getattr(cls, name)
            self._saved.append((cls, name, original))
            setattr(cls, name, self._wrap(label, original))

    def _wrap(self, label, original):
        total = self.total

        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                total[label] += time.perf_counter() - start

        return timed

    def restore(self):
        for cls, name, original in self._saved:
            setattr(cls, name, original)


def run(vehicle, settings, timers=False):
    timer = Timers() if timers else None
    sim = Simulation(vehicle, StraightThenTurn(), settings)
    cpu0, wall0 = time.process_time(), time.perf_counter()
    result = sim.run()
    cpu, wall = time.process_time() - cpu0, time.perf_counter() - wall0
    if timer:
        timer.restore()
    return result, sim.statistics, cpu, wall, timer


def measure(vehicle, label, settings, repeats):
    rows = [run(vehicle, settings) for _ in range(repeats)]
    stats = rows[0][1]
    steps, simulated = stats["steps"], stats["simulated_s"]
    solve = [r[1]["solve_wall_s"] for r in rows]
    cpu = [r[2] for r in rows]
    print(
        f"{label:42s} RTF(solve wall) best {simulated / min(solve):5.2f} median "
        f"{simulated / statistics.median(solve):5.2f} | RTF(run CPU incl. static+build) "
        f"{simulated / statistics.median(cpu):5.2f} | steps/s "
        f"{steps / statistics.median(solve):6.0f}"
        f" | Newton it/step {stats['newton_iterations'] / steps:4.2f}"
        f" | Jacobians {stats.get('jacobian_updates', -1)}"
    )
    return rows[0][0]


def convergence(vehicle, step):
    """Halve the step on the benchmark manoeuvre: relative change of the turn's steady state."""
    coarse = run(vehicle, SimulationSettings(step_s=step, **COMMON))[0]
    fine = run(vehicle, SimulationSettings(step_s=step / 2, **COMMON))[0]
    print(f"\nconvergence: h = {step * 1e3:g} ms vs {step * 500:g} ms (means over 8-10 s; "
          "histories after 0.2 s)")  # fmt: skip
    for name in ("chassis_ay_m_per_s2", "chassis_roll_deg", "yaw_rate_deg_per_s", "fz_fl_n",
                 "fz_rr_n", "side_slip_deg", "speed_m_per_s", "steer_fl_deg"):  # fmt: skip
        a = np.mean(coarse.window(8.0, 10.0)[name])
        b = np.mean(fine.window(8.0, 10.0)[name])
        t = fine["time_s"]
        late = t >= 0.2  # after the start transient (the PI loop's first throttle step)
        change_t = np.abs(np.interp(t, coarse["time_s"], coarse[name]) - fine[name])
        history = np.max(change_t[late]) / np.ptp(fine[name][late]) * 100
        change = abs(a - b) / abs(b) * 100
        print(f"  {name:22s} {b:10.4f}  change {change:6.3f} %   "
              f"max history change {history:5.2f} % of range")  # fmt: skip


COMMON = dict(end_time_s=10.0, initial_speed_m_per_s=SPEED, initial_gear=2)


def worker():
    """One default run with the package on the path; print its figures as JSON."""
    vehicle = load_vehicle(REPO / "vehicles" / "fsae_reference")
    result, stats, cpu, wall, _ = run(vehicle, SimulationSettings(**COMMON))
    steady = result.window(8.0, 10.0)
    print(json.dumps({
        "rtf": stats["simulated_s"] / stats["solve_wall_s"],
        "rtf_cpu": stats["simulated_s"] / cpu, "steps": stats["steps"],
        "solve_wall_s": stats["solve_wall_s"], "cpu_s": cpu, "wall_s": wall,
        "newton_per_step": stats["newton_iterations"] / stats["steps"],
        "step_s": result.metadata["settings"]["step_s"],
        "ay": float(np.mean(steady["chassis_ay_m_per_s2"])),
        "roll": float(np.mean(steady["chassis_roll_deg"])),
    }))  # fmt: skip


def side_by_side(old_tree, repeats):
    """Default configuration, old tree against this one, alternating; medians."""
    runs = {"old": [], "new": []}
    for _ in range(repeats):
        for label, tree in (("old", old_tree), ("new", REPO)):
            env = {**os.environ, "PYTHONPATH": str(tree)}
            out = subprocess.run([sys.executable, __file__, "--worker"], env=env, cwd=tree,
                                 check=True, capture_output=True, text=True).stdout  # fmt: skip
            runs[label].append(json.loads(out.splitlines()[-1]))
    print(f"side by side, default settings, median of {repeats} (old code: {old_tree})")
    median = {k: {f: statistics.median(r[f] for r in v) for f in v[0]} for k, v in runs.items()}
    for label, row in median.items():
        print(f"  {label}: h = {row['step_s'] * 1e3:g} ms, {row['steps']:.0f} steps, "
              f"Newton it/step {row['newton_per_step']:.2f}, RTF {row['rtf']:5.2f} "
              f"(on CPU {row['rtf_cpu']:5.2f}) "
              f"(solve wall {row['solve_wall_s']:.2f} s, run CPU {row['cpu_s']:.2f} s); "
              f"steady turn a_y {row['ay']:.3f} m/s^2, roll {row['roll']:.3f} deg")  # fmt: skip
    ratio = median["new"]["rtf"] / median["old"]["rtf"]
    ratio_cpu = median["new"]["rtf_cpu"] / median["old"]["rtf_cpu"]
    ratios = [n["rtf"] / o["rtf"] for n, o in zip(runs["new"], runs["old"], strict=True)]
    print(f"  RTF ratio new/old: {ratio:.2f} on solve wall time, {ratio_cpu:.2f} on run CPU "
          "time (per pair, wall: "
          f"{', '.join(f'{r:.2f}' for r in ratios)}); a_y change "
          f"{(median['new']['ay'] / median['old']['ay'] - 1) * 100:+.3f} %, roll change "
          f"{(median['new']['roll'] / median['old']['roll'] - 1) * 100:+.3f} %\n")  # fmt: skip


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="defaults only, one repeat")
    parser.add_argument("--against", type=Path, help="tree of the old code to compare with")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        return worker()
    if args.against:
        side_by_side(args.against.resolve(), args.repeats)
    vehicle = load_vehicle(REPO / "vehicles" / "fsae_reference")
    print(f"full model, reference car, {COMMON['end_time_s']:g} s straight then steady turn\n")
    defaults = SimulationSettings(**COMMON)
    repeats = 1 if args.quick else args.repeats
    label = f"default ({defaults.step_s * 1e3:g} ms, rel 1e-4, EigenSparse)"
    result = measure(vehicle, label, defaults, repeats)
    if not args.quick:
        variants = {
            "h = 2 ms": dict(step_s=0.002),
            "h = 2.5 ms": dict(step_s=0.0025),
            "relative Newton tolerance 1e-6": dict(newton_relative_tolerance=1e-6),
            "relative Newton tolerance 1e-5": dict(newton_relative_tolerance=1e-5),
            "EigenDense": dict(linear_solver="eigen_dense"),
            "full Newton (no Jacobian reuse)": dict(modified_newton=False),
            "driver every 5 ms": dict(driver_interval_s=0.005),
            "spectral radius 0.6": dict(spectral_radius=0.6),
        }
        for label, changes in variants.items():
            measure(vehicle, label, defaults.replace(**changes), repeats)
    print(f"\nsteady turn: a_y {np.mean(result.window(8, 10)['chassis_ay_m_per_s2']):.2f} m/s^2,"
          f" roll {np.mean(result.window(8, 10)['chassis_roll_deg']):.2f} deg")  # fmt: skip
    _, stats, cpu, wall, timer = run(vehicle, defaults, timers=True)
    steps, solve = stats["steps"], stats["solve_wall_s"]
    print(f"\nwhere the time goes (one run with timers, {steps} steps, "
          f"{solve / steps * 1e6:.0f} us/step in the solve):")  # fmt: skip
    python = timer.total["pre-step total"] + timer.total["post-step total"]
    for label, seconds in timer.total.items():
        per = seconds / steps * 1e6
        if "one tyre" in label:
            per = seconds / (4 * steps) * 1e6
            label += " (per tyre)"
        print(f"  {label:46s} {per:7.1f} us/step")
    print(f"  {'Exudyn C++ (solve minus Python callbacks)':46s} "
          f"{(solve - python) / steps * 1e6:7.1f} us/step")  # fmt: skip
    print(
        f"  {'set-up: build, static equilibrium':46s} {stats['setup_wall_s'] * 1e3:7.0f} ms per run"
    )
    if not args.quick:
        convergence(vehicle, defaults.step_s)


if __name__ == "__main__":
    main()
