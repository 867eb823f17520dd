"""What ``fsae-mbs lap`` does: load, run the lap, optionally vary one set-up parameter, report.

The report is the lap :class:`~fsae_mbs.result.Outcome`'s JSON (the lap summary with units
in its keys, ``lap_time_s``, ``max_speed_kph``, plus ``status``, ``reason`` and the hashes)
with the variation, the plots and the wall time; :func:`format_report` renders it as a
readable table.

``--vary`` is a shortcut for a one-factor set-up study of the lap
(:func:`variation_study`, docs/studies.md): the same cases, case ids and records as
``fsae-mbs study run`` of that factor, run in this process (or on a local pool of
``--workers`` processes) into a temporary store.
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.lapsim.lap import run_lap
from fsae_mbs.studies.executors import InProcess, LocalPool
from fsae_mbs.studies.runner import run_study
from fsae_mbs.studies.study_file import study_from_dict
from fsae_mbs.track import load_track
from fsae_mbs.vehicle.folder import load_setup, load_vehicle

#: Set-up parameters the quasi-static model does not see (dampers act in transients only;
#: static toe only moves where on the slip curve the peak is reached; the spring perch
#: moves the multibody model's static ride height, and the lap keeps the design position).
NO_EFFECT = ("damper_clicks", "static_toe_deg", "spring_perch_offset_mm")


def run_lap_command(
    track_path,
    vehicle_dir,
    setup_path=None,
    road_friction: float | None = None,
    step_m: float = 0.5,
    vary: str | None = None,
    plot_dir=None,
    workers: int | None = None,
) -> dict:
    """Run the lap (and a set-up variation) and return the report dict.

    Parameters
    ----------
    track_path, vehicle_dir, setup_path : path-like
    road_friction : float, optional
        Road friction scale (1.0 the tyre's test surface); default the vehicle's road.
    step_m : float
        Track resolution, m.
    vary : str, optional
        ``"KEY=LOW:HIGH:N"`` or ``"KEY=a,b,c"``, KEY a dotted set-up parameter.
    plot_dir : path-like, optional
        Folder for the baseline lap's outcome: plots, channel CSV files and summary JSON.
    workers : int, optional
        Run the variation's cases on this many local worker processes (default: one
        after another in this process).
    """
    start = time.perf_counter()
    setup = load_setup(setup_path) if setup_path else None
    vehicle = load_vehicle(vehicle_dir, setup=setup).on_road(road_friction)
    track = load_track(track_path, step_m=step_m)
    study = None
    if vary:  # checked before any lap runs
        key, values = parse_variation(vary)
        study = variation_study(key, values, vehicle_dir, track_path, setup_path, road_friction,
                                step_m)  # fmt: skip
    outcome = run_lap(vehicle, track)
    report = outcome.to_json()
    if study is not None and outcome.passed:
        report["variation"] = run_variation(study, workers)
    if plot_dir and outcome.passed:
        files = outcome.save(plot_dir)
        report["plots"] = [str(path) for path in files if path.suffix == ".png"]
        report["files"] = [str(path) for path in files]
    report["wall_time_s"] = time.perf_counter() - start
    return report


def parse_variation(text: str) -> tuple[str, list]:
    """``"KEY=LOW:HIGH:N"`` -> (KEY, N values from LOW to HIGH); ``"KEY=a,b"`` -> listed values.

    Raises
    ------
    InputError
        Naming ``--vary`` for anything else.
    """
    if "=" not in text:
        raise InputError(f"'{text}' is not KEY=LOW:HIGH:N or KEY=a,b,c", key="--vary")
    key, spec = (part.strip() for part in text.split("=", 1))
    if ":" in spec:
        parts = spec.split(":")
        try:
            low, high, count = float(parts[0]), float(parts[1]), int(parts[2])
        except (ValueError, IndexError):
            raise InputError(f"'{spec}' is not LOW:HIGH:N", key="--vary") from None
        if len(parts) != 3 or count < 1 or not (math.isfinite(low) and math.isfinite(high)):
            raise InputError(f"'{spec}' is not LOW:HIGH:N with N >= 1", key="--vary")
        return key, np.linspace(low, high, count).tolist()
    values = [item.strip() for item in spec.split(",") if item.strip()]
    if not values:
        raise InputError("no values given", key="--vary")
    return key, [_number_or_text(value) for value in values]


def _number_or_text(value: str):
    try:
        return float(value)
    except ValueError:
        return value


def variation_study(
    key: str,
    values,
    vehicle_dir,
    track_path,
    setup_path=None,
    road_friction: float | None = None,
    step_m: float = 0.5,
):
    """The one-factor study of the quasi-static lap that ``--vary KEY=...`` runs.

    One factor ``key`` with ``values`` as its levels, each run once (a full factorial of
    one factor), objective the lap time.

    Parameters
    ----------
    key : str
        Dotted set-up parameter.
    values : list
        Its levels (file units).
    vehicle_dir, track_path, setup_path : path-like
    road_friction : float, optional
        Default: the vehicle's road.
    step_m : float
        Track resolution, m.

    Raises
    ------
    InputError
        Naming the option ``--vary`` (not a file) for an unknown parameter or a level
        outside its range.
    """
    vehicle = {"folder": str(Path(vehicle_dir).resolve())}
    if setup_path is not None:
        vehicle["setup"] = str(Path(setup_path).resolve())
    if road_friction is not None:
        vehicle["road_friction"] = float(road_friction)
    data = {
        "schema_version": 1,
        "name": "vary-" + key.replace(".", "-"),
        "description": f"fsae-mbs lap --vary {key}",
        "vehicle": vehicle,
        "analysis": {"kind": "lap", "track": str(Path(track_path).resolve()), "step_m": step_m},
        "objectives": [{"metric": "lap_time_s"}],
        "factors": [{"key": key, "levels": list(values)}],
        "design": {"type": "full_factorial"},
    }
    try:
        return study_from_dict(data, Path.cwd() / "--vary")
    except InputError as error:
        # the study is built from the option, not read from a file: name the option
        raise InputError(error.problem, key="--vary") from None


def run_variation(study, workers: int | None = None) -> dict:
    """Run a :func:`variation_study` and return the report's ``variation`` entry.

    Parameters
    ----------
    study : Study
        One factor.
    workers : int, optional
        Local worker processes; default: in this process.
    """
    (factor,) = study.factors
    executor = InProcess() if workers is None else LocalPool(workers=workers)
    with tempfile.TemporaryDirectory(prefix="fsae-mbs-vary-") as out:
        summary = run_study(study, out, executor, progress=False, keep_records=True)
    by_value = {record.factors[factor.name]: record for record in summary.records}
    rows = [_variation_row(value, by_value[value]) for value in factor.levels]
    out = {"parameter": factor.name, "runs": rows}
    if factor.name.split(".")[-1] in NO_EFFECT:
        out["note"] = f"{factor.name} has no effect in the quasi-static model"
    return out


def run_statuses(report: dict) -> list[str]:
    """The status of every run a report holds: the lap's, then each ``--vary`` case's."""
    cases = report.get("variation", {}).get("runs", [])
    return [report["status"], *(row["status"] for row in cases)]


def _variation_row(value, record) -> dict:
    if record.status != "passed":
        return {"value": value, "status": record.status, "reason": record.reason}
    metrics = record.metrics
    sectors = sorted(
        (int(name.rpartition(".")[2]), time)
        for name, time in metrics.items()
        if name.startswith("sector_time_s.")
    )
    return {
        "value": value,
        "status": record.status,
        "lap_time_s": metrics["lap_time_s"],
        "sector_times_s": [time for _, time in sectors],
        "max_lat_acc_g": metrics["max_lat_acc_g"],
    }


def format_report(report: dict) -> str:
    """A readable table of a report."""
    if report["status"] != "passed":
        return f"{report['vehicle']} ({report['setup']}) on {report['track']}: {report['reason']}"
    lines = [
        f"{report['vehicle']} ({report['setup']}) on {report['track']}, "
        f"road friction {report['road_friction']:.2f}",
        f"  lap time            {report['lap_time_s']:10.3f} s",
        f"  distance            {report['distance_m']:10.1f} m",
        f"  speed max / mean / min  {report['max_speed_kph']:.1f} / "
        f"{report['mean_speed_kph']:.1f} / {report['min_speed_kph']:.1f} km/h",
        f"  max lateral         {report['max_lat_acc_g']:10.2f} g",
        f"  max acceleration    {report['max_long_acc_g']:10.2f} g",
        f"  max braking         {report['max_brake_g']:10.2f} g",
        f"  top gear            {report['top_gear']:10d}",
        "  sector times        " + "  ".join(f"{t:.3f}" for t in report["sector_times_s"]) + " s",
        f"  envelope / lap      {report['envelope_time_s'] * 1e3:.0f} ms / "
        f"{report['solve_time_s'] * 1e3:.0f} ms",
    ]
    variation = report.get("variation")
    if variation:
        lines += _variation_lines(variation, report["lap_time_s"])
    for path in report.get("plots", []):
        lines.append(f"  plot: {path}")
    return "\n".join(lines)


def _variation_lines(variation: dict, base_lap_time_s: float) -> list[str]:
    """The ``--vary`` table: one row per value, with column headers and units."""
    lines = [
        f"  varying {variation['parameter']} (baseline lap {base_lap_time_s:.3f} s):",
        f"    {'value':>14}  {'lap time s':>10}  {'change s':>9}  {'max lateral g':>13}",
    ]
    for row in variation["runs"]:
        value = row["value"]
        shown = f"{value:g}" if isinstance(value, float) else str(value)
        if "lap_time_s" not in row:
            lines.append(f"    {shown:>14}  {row['status']}: {row['reason']}")
            continue
        change = row["lap_time_s"] - base_lap_time_s
        lines.append(
            f"    {shown:>14}  {row['lap_time_s']:10.3f}  {change:+9.3f}  "
            f"{row['max_lat_acc_g']:13.2f}"
        )
    if "note" in variation:
        lines.append(f"  note: {variation['note']}")
    return lines
