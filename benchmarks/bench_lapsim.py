"""Speed of the quasi-static lap simulation (issue 6 targets), printed as figures.

    python benchmarks/bench_lapsim.py

Targets: one lap of a 1 km track at 0.5 m resolution within 50 ms once the envelope is
built; the envelope within 2 s; the whole ``fsae-mbs lap`` command on the AMZ FSG
centreline within 3 s. Also prints the reference car's lap times on the shipped tracks.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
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


def main() -> int:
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
