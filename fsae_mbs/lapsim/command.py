"""What ``fsae-mbs lap`` does: load, run the lap, optionally vary one set-up parameter, report.

The report is the lap :class:`~fsae_mbs.result.Outcome`'s JSON (the lap summary with units
in its keys, ``lap_time_s``, ``max_speed_kph``, plus ``status``, ``reason`` and the hashes)
with the variation, the plots and the wall time; :func:`format_report` renders it as a
readable table.
"""

from __future__ import annotations

import math
import time

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.io.vehicle_toml import load_setup, load_vehicle
from fsae_mbs.lapsim.lap import run_lap
from fsae_mbs.track import load_track

#: Set-up parameters the quasi-static model does not see (dampers act in transients only;
#: static toe only moves where on the slip curve the peak is reached).
NO_EFFECT = ("damper_clicks", "static_toe_deg")


def run_lap_command(
    track_path,
    vehicle_dir,
    setup_path=None,
    road_friction: float | None = None,
    step_m: float = 0.5,
    vary: str | None = None,
    plot_dir=None,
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
    """
    start = time.perf_counter()
    setup = load_setup(setup_path) if setup_path else None
    vehicle = load_vehicle(vehicle_dir, setup=setup).on_road(road_friction)
    track = load_track(track_path, step_m=step_m)
    outcome = run_lap(vehicle, track)
    report = outcome.to_json()
    if vary and outcome.passed:
        report["variation"] = _variation(vehicle, track, vary)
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


def _variation(vehicle, track, text: str) -> dict:
    key, values = parse_variation(text)
    if key not in vehicle.setup.parameter_names():
        known = ", ".join(vehicle.setup.parameter_names())
        raise InputError(f"unknown set-up parameter (known: {known})", key=key)
    rows = []
    for value in values:
        setup = vehicle.setup.with_values({key: value})
        outcome = run_lap(vehicle.with_setup(setup), track)
        if not outcome.passed:
            rows.append({"value": value, "status": outcome.status.value, "reason": outcome.reason})
            continue
        rows.append(
            {
                "value": value,
                "lap_time_s": outcome.summary["lap_time_s"],
                "sector_times_s": outcome.summary["sector_times_s"],
                "max_lat_acc_g": outcome.summary["max_lat_acc_g"],
            }
        )
    out = {"parameter": key, "runs": rows}
    if key.split(".")[-1] in NO_EFFECT:
        out["note"] = f"{key} has no effect in the quasi-static model"
    return out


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
        lines.append(f"  varying {variation['parameter']}:")
        base = report["lap_time_s"]
        for row in variation["runs"]:
            value = row["value"]
            shown = f"{value:g}" if isinstance(value, float) else str(value)
            if "lap_time_s" not in row:
                lines.append(f"    {shown:>14}  {row['reason']}")
                continue
            lines.append(
                f"    {shown:>14}  {row['lap_time_s']:9.3f} s  ({row['lap_time_s'] - base:+.3f} s)"
            )
        if "note" in variation:
            lines.append(f"  note: {variation['note']}")
    for path in report.get("plots", []):
        lines.append(f"  plot: {path}")
    return "\n".join(lines)
