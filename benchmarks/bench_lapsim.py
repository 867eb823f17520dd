"""Speed of the quasi-static lap simulation against its targets, printed as figures.

    python benchmarks/bench_lapsim.py [--against OLD_TREE] [--repeats 7] [--study 40]

Targets: one lap of a 1 km track at 0.5 m resolution within 50 ms once the envelope is
built; the envelope within 2 s; the whole ``fsae-mbs lap`` command on the AMZ FSG
centreline within 3 s. Also prints the reference car's lap times on the shipped tracks.

Set-up study targets: a new set-up's lap (``run_lap``: kinematics summary, envelope,
passes, channels) under 0.15 s; 1000 set-ups on a 1 km track under 90 s on 2 workers.
``--against OLD_TREE`` (``git archive <commit> | tar -x -C OLD_TREE``) times the new
set-up laps of the old code too, alternating old and new in fresh processes; medians of
``--repeats``, wall and CPU time (the machine may be shared). ``--study N`` runs an N-case
study of a 1 km track on 2 local workers and projects 1000 cases from its wall time (the
pool's start counted in, so a small N overstates it; ``--study 1000`` is the target itself).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from fsae_mbs import load_vehicle
from fsae_mbs.lapsim import GGVEnvelope, QuasiStaticCar, simulate_lap
from fsae_mbs.track import Track, load_track
from fsae_mbs.tyre import Pac2002Tyre

REPO = Path(__file__).resolve().parents[1]
VEHICLE = REPO / "vehicles" / "fsae_reference"
FSG = REPO / "tests" / "data" / "tracks" / "amz_fssim_FSG_centreline.csv"
TRACKS = [REPO / "tracks" / name for name in
          ("fsae_acceleration.csv", "fsae_skidpad.csv", "fsae_autocross.csv")]  # fmt: skip


def one_km_track(step_m: float = 0.5) -> Track:
    """The autocross layout scaled to exactly 1000 m (a closed loop stays closed)."""
    autocross = load_track(REPO / "tracks" / "fsae_autocross.csv", step_m=0.25)
    scale = 1000.0 / autocross.length_m
    s = np.append(autocross.s_m, autocross.length_m) * scale
    kappa = np.append(autocross.curvature_1_per_m, autocross.curvature_1_per_m[0]) / scale
    return Track.from_curvature(s, kappa, closed=True, step_m=step_m, name="autocross x 1.23")


def timed(function, repeat: int):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        value = function()
        times.append(time.perf_counter() - start)
    return value, statistics.median(times), min(times)


AUTOCROSS = REPO / "tracks" / "fsae_autocross.csv"


def new_setup_laps(repeats: int) -> dict:
    """Median wall and CPU time of ``run_lap`` for a new set-up (camber and anti-roll lever
    changed each time, pressures kept) on the autocross and on FSG, s."""
    from fsae_mbs.lapsim.lap import run_lap

    vehicle = load_vehicle(VEHICLE)
    out = {}
    for name, path in (("autocross", AUTOCROSS), ("fsg", FSG)):
        track = load_track(path)
        run_lap(vehicle, track)  # imports, and the tyre tables of the base pressures
        walls, cpus = [], []
        for i in range(repeats):
            values = {"front.static_camber_deg": -0.5 - 0.1 * i,
                      "rear.arb_rocker_lever_m": 0.040 + 0.002 * i}  # fmt: skip
            car = vehicle.with_setup(vehicle.setup.with_values(values))
            cpu, wall = time.process_time(), time.perf_counter()
            outcome = run_lap(car, track)
            walls.append(time.perf_counter() - wall)
            cpus.append(time.process_time() - cpu)
        out[name] = {"wall_s": statistics.median(walls), "cpu_s": statistics.median(cpus),
                     "lap_time_s": outcome.summary["lap_time_s"]}  # fmt: skip
    return out


def side_by_side(old_tree: Path, repeats: int) -> None:
    """New set-up laps of the old tree and of this one, alternating processes; medians."""
    runs = {"old": [], "new": []}
    for _ in range(3):
        for label, tree in (("old", old_tree), ("new", REPO)):
            env = {**os.environ, "PYTHONPATH": str(tree), "FSAE_MBS_CACHE": "off"}
            command = [sys.executable, __file__, "--worker", "--repeats", str(repeats)]
            out = subprocess.run(command, env=env, cwd=tree, check=True, capture_output=True,
                                 text=True).stdout  # fmt: skip
            runs[label].append(json.loads(out.splitlines()[-1]))
    print(f"a new set-up's lap (run_lap, envelope included), median of 3 x {repeats} "
          f"(old code: {old_tree}):")  # fmt: skip
    print(f"  {'track':10s} {'old wall':>9s} {'old CPU':>9s} {'new wall':>9s} {'new CPU':>9s}"
          f" {'CPU ratio':>9s}  lap time old -> new")  # fmt: skip
    for track in ("autocross", "fsg"):
        row = {label: {key: statistics.median(r[track][key] for r in runs[label])
                       for key in ("wall_s", "cpu_s", "lap_time_s")} for label in runs}  # fmt: skip
        old, new = row["old"], row["new"]
        print(f"  {track:10s} {old['wall_s']:8.3f}s {old['cpu_s']:8.3f}s {new['wall_s']:8.3f}s "
              f"{new['cpu_s']:8.3f}s {old['cpu_s'] / new['cpu_s']:8.1f}x  "
              f"{old['lap_time_s']:.9f} -> {new['lap_time_s']:.9f} s "
              f"({(new['lap_time_s'] - old['lap_time_s']) * 1e3:+.6f} ms)")  # fmt: skip
    print()


def study_projection(cases: int, workers: int = 2) -> None:
    """Wall time of an N-case lap study of a 1 km track on ``workers`` local processes
    (the local pool's forked processes, eight lap cases each, and a Dask LocalCluster of
    long-lived ones where installed), and the time 1000 cases would take at that rate."""
    from fsae_mbs.studies.executors import DaskExecutor, LocalPool
    from fsae_mbs.studies.runner import run_study

    executors = {"local pool (8 cases a process)": lambda: LocalPool(workers)}
    try:
        import distributed  # noqa: F401

        executors["Dask LocalCluster (long-lived workers)"] = lambda: DaskExecutor(workers=workers)
    except ImportError:
        pass
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        study = write_one_km_study(folder, cases)
        print(f"study of {cases} new set-ups (camber) on a 1 km track, {workers} workers:")
        for label, make in executors.items():
            wall = time.perf_counter()
            summary = run_study(study, folder / label.split()[0], make(), progress=False,
                                keep_records=True)  # fmt: skip
            wall = time.perf_counter() - wall
            errors = [r.reason for r in summary.records if r.status != "passed"]
            if errors:
                raise RuntimeError(f"{len(errors)} cases did not pass: {errors[0]}")
            per_case = statistics.median(r.wall_time_s for r in summary.records)
            analysis = statistics.median(r.analysis_time_s for r in summary.records)
            print(f"  {label:40s} {wall:6.1f} s wall (start-up included); per case median "
                  f"{per_case * 1e3:4.0f} ms in its worker ({analysis * 1e3:4.0f} ms the lap); "
                  f"1000 set-ups: {1000 * wall / cases:4.0f} s   (target <= 90 s)")  # fmt: skip
    print()


def write_one_km_study(folder: Path, cases: int):
    """A study file of ``cases`` static cambers on the 1 km track (as a curvature table)."""
    from fsae_mbs.studies.study_file import load_study

    track = one_km_track()
    s_m = [*track.s_m, track.length_m]  # the last row closes the loop
    kappa = [*track.curvature_1_per_m, track.curvature_1_per_m[0]]
    csv = folder / "one_km.csv"
    csv.write_text("# closed = true\n# s_m,curvature_1_per_m\n" + "".join(
        f"{s:.6f},{k:.9f}\n" for s, k in zip(s_m, kappa, strict=True)
    ))  # fmt: skip
    levels = ", ".join(f"{-0.5 - 2.0 * i / max(cases - 1, 1):.5f}" for i in range(cases))
    path = folder / "study.toml"
    path.write_text(f"""schema_version = 1
[vehicle]
folder = "{VEHICLE}"
[analysis]
kind = "lap"
track = "{csv}"
[[objectives]]
metric = "lap_time_s"
[[factors]]
name = "camber"
keys = ["front.static_camber_deg", "rear.static_camber_deg"]
levels = [{levels}]
""")
    return load_study(path)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", type=Path, help="tree of the old code to compare with")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--study", type=int, default=200, metavar="N", help="cases (0: none)")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        print(json.dumps(new_setup_laps(args.repeats)))
        return 0
    if args.against:
        side_by_side(args.against.resolve(), args.repeats)
    else:
        laps = new_setup_laps(args.repeats)
        for name, row in laps.items():
            print(f"a new set-up's lap on {name}: median {row['wall_s'] * 1e3:.0f} ms wall, "
                  f"{row['cpu_s'] * 1e3:.0f} ms CPU   (target <= 150 ms)")  # fmt: skip
    if args.study:
        study_projection(args.study)
    vehicle = load_vehicle(VEHICLE)
    tyre = Pac2002Tyre.from_tir(vehicle.tyre_file)
    car, car_time, _ = timed(lambda: QuasiStaticCar.from_vehicle(vehicle, 0.75, tyre=tyre), 3)
    print(f"car model (kinematics summary, tyre on road 0.75): {car_time * 1e3:7.1f} ms")
    envelope, env_median, env_min = timed(lambda: GGVEnvelope.build(car), 3)
    print(f"envelope build: median {env_median:6.3f} s, min {env_min:6.3f} s   (target <= 2 s)")

    track = one_km_track()
    lap, lap_median, lap_min = timed(lambda: simulate_lap(envelope, track), 20)
    print(f"1 km lap ({track.n_points} points, {track.step_m:.3f} m): median "
          f"{lap_median * 1e3:6.1f} ms, min {lap_min * 1e3:6.1f} ms   (target <= 50 ms); "
          f"lap time {lap.lap_time_s:.3f} s")  # fmt: skip

    if FSG.is_file():
        command = [sys.executable, "-m", "fsae_mbs.cli", "lap", str(FSG), str(VEHICLE), "--json"]
        walls = []
        for _ in range(3):
            start = time.perf_counter()
            subprocess.run(command, check=True, capture_output=True, cwd=REPO)
            walls.append(time.perf_counter() - start)
        print(f"fsae-mbs lap on FSG (whole command): median {statistics.median(walls):5.2f} s, "
              f"min {min(walls):5.2f} s   (target <= 3 s)")  # fmt: skip

    print("\nlap times of the reference car (baseline set-up):")
    print(f"  {'track':34s} {'road 1.0':>10s} {'road 0.75':>10s}")
    envelopes = {1.0: GGVEnvelope.build(QuasiStaticCar.from_vehicle(vehicle, 1.0, tyre=tyre)),
                 0.75: envelope}  # fmt: skip
    for path in [*TRACKS, FSG] if FSG.is_file() else TRACKS:
        loaded = load_track(path)
        times = [simulate_lap(envelopes[mu], loaded) for mu in (1.0, 0.75)]
        print(f"  {loaded.name:34s} {times[0].lap_time_s:9.3f}s {times[1].lap_time_s:9.3f}s")
        if loaded.name == "fsae_acceleration":
            cells = [r.time_at(75.0) - r.time_at(0.3) for r in times]
            print(f"  {'  (photocells 0.3 m to 75 m)':34s} {cells[0]:9.3f}s {cells[1]:9.3f}s")
        if loaded.name == "fsae_skidpad":
            cells = [0.5 * (r.sector_times_s[2] + r.sector_times_s[4]) for r in times]
            print(f"  {'  (mean of the two timed laps)':34s} {cells[0]:9.3f}s {cells[1]:9.3f}s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
