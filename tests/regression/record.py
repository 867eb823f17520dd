"""The figures a refactoring must not change: the quick FSAE events' summaries, quasi-static
lap times on three tracks and the optimal-control lap on the FSG centreline.

``python tests/regression/record.py OUT.json`` writes them; ``test_regression.py`` compares
a fresh run with ``reference_results.json`` beside this file (recorded on the code before
the structure change, after the deliberate changes of road default and gravity).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
CAR = REPO / "vehicles" / "fsae_reference"
TRACKS = {
    "fsg": REPO / "tests" / "data" / "tracks" / "amz_fssim_FSG_centreline.csv",
    "autocross": REPO / "tracks" / "fsae_autocross.csv",
    "acceleration": REPO / "tracks" / "fsae_acceleration.csv",
}
#: Summary keys that are not results (timing, files, free text).
VOLATILE = {"wall_time_s", "files", "reason", "vehicle_hash", "setup_hash", "status"}


def numbers(value):
    """Only the numeric and boolean content of a summary, recursively (text dropped)."""
    if isinstance(value, dict):
        kept = {str(k): numbers(v) for k, v in value.items() if k not in VOLATILE}
        return {k: v for k, v in kept.items() if v is not None}
    if isinstance(value, list | tuple):
        return [numbers(v) for v in value]
    if isinstance(value, bool):
        return value
    if isinstance(value, int | float):
        return float(value) if math.isfinite(value) else None
    if hasattr(value, "item"):
        return numbers(value.item())
    return None


def event_summaries(vehicle) -> dict:
    import fsae_mbs

    outcomes = fsae_mbs.run_all(vehicle, quick=True)
    return {name: numbers(outcome.summary) for name, outcome in outcomes.items()}


def lap_times(vehicle) -> dict:
    import fsae_mbs

    return {
        name: fsae_mbs.simulate_lap(vehicle, fsae_mbs.load_track(path)).lap_time_s
        for name, path in TRACKS.items()
    }


def ocp_lap(vehicle) -> float:
    import fsae_mbs
    from fsae_mbs.ocp import OcpSettings

    track = fsae_mbs.load_track(TRACKS["fsg"], step_m=1.0)
    return fsae_mbs.solve_min_lap_time(vehicle, track, settings=OcpSettings(step_m=1.0)).lap_time_s


def collect(parts=("events", "laps", "ocp")) -> dict:
    import fsae_mbs

    vehicle = fsae_mbs.load_vehicle(CAR)
    makers = {"events": event_summaries, "laps": lap_times, "ocp": ocp_lap}
    return {part: makers[part](vehicle) for part in parts}


if __name__ == "__main__":
    Path(sys.argv[1]).write_text(json.dumps(collect(), indent=1) + "\n")
