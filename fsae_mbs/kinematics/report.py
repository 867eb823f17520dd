"""Reports of the kinematics: design tables, sweep tables, JSON, CSV and plots.

Frame and signs as in :mod:`fsae_mbs.kinematics.metrics`. Numbers are in the units of
their keys (deg, mm, N/m ...); tables show the unit beside each name.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.figures import pyplot
from fsae_mbs.kinematics.axle import axle_metrics, sweep_roll, sweep_steer_axle
from fsae_mbs.kinematics.corner import CornerKinematics

#: Unit suffixes of keys -> unit shown in tables (longest suffix first).
UNITS = (
    ("_nm_per_deg", "N m/deg"), ("_nm_per_rad", "N m/rad"), ("_n_per_m", "N/m"),
    ("_deg_per_mm", "deg/mm"), ("_deg_per_deg", "deg/deg"), ("_mm_per_deg", "mm/deg"),
    ("_percent", "%"), ("_hz", "Hz"), ("_deg", "deg"), ("_mm", "mm"), ("_ratio", "-"),
)  # fmt: skip

DESIGN_SECTIONS = (
    ("Alignment (set-up)", ("camber_deg", "toe_deg", "camber_shim_mm",
                            "tierod_length_change_mm")),
    ("Steering axis", ("caster_deg", "kpi_deg", "scrub_radius_mm", "mechanical_trail_mm",
                       "spindle_length_mm")),
    ("Geometry", ("track_mm", "roll_centre_height_mm", "anti_dive_percent",
                  "anti_squat_percent", "anti_lift_percent")),
    ("Kinematic rates", ("camber_gain_deg_per_mm", "bump_steer_deg_per_mm",
                         "roll_camber_deg_per_deg", "roll_steer_deg_per_deg",
                         "roll_centre_lateral_mm_per_deg")),
    ("Springs and anti-roll bar", ("spring_motion_ratio", "arb_motion_ratio",
                                   "wheel_rate_n_per_m", "tyre_rate_n_per_m",
                                   "ride_rate_n_per_m", "ride_frequency_hz",
                                   "arb_rate_nm_per_rad", "spring_roll_stiffness_nm_per_deg",
                                   "arb_roll_stiffness_nm_per_deg",
                                   "roll_stiffness_nm_per_deg")),
    ("Steering", ("steering_ratio", "ackermann_percent")),
)  # fmt: skip

SWEEP_TABLE_KEYS = {
    "bump": ("travel_mm", "camber_deg", "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm",
             "mechanical_trail_mm", "roll_centre_height_mm", "half_track_change_mm",
             "spring_motion_ratio", "wheel_rate_n_per_m"),
    "roll": ("roll_deg", "roll_centre_height_mm", "roll_centre_lateral_mm", "arb_twist_deg",
             "left_travel_mm", "right_travel_mm", "left_camber_deg", "right_camber_deg",
             "left_toe_deg", "right_toe_deg"),
    "steer": ("rack_mm", "steering_wheel_deg", "road_wheel_angle_deg",
              "left_road_wheel_angle_deg", "right_road_wheel_angle_deg", "ackermann_percent",
              "left_camber_deg", "right_camber_deg", "left_scrub_radius_mm",
              "left_mechanical_trail_mm"),
}  # fmt: skip

SIGN_NOTE = (
    "Signs (ISO 8855): camber < 0 top inboard; toe > 0 toe-in; road-wheel angle > 0 left; "
    "caster > 0 top rearward;\nKPI > 0 top inboard; scrub > 0 axis meets road inboard of "
    "the contact patch; trail > 0 ahead of it;\nroll > 0 right side down; wheel travel > 0 "
    "bump; motion ratio = spring compression / wheel travel."
)


def split_unit(key: str) -> tuple[str, str]:
    """``"camber_gain_deg_per_mm"`` -> ``("camber gain", "deg/mm")``."""
    for suffix, unit in UNITS:
        if key.endswith(suffix):
            name = key[: -len(suffix)] if suffix != "_ratio" else key
            return name.replace("_", " "), unit
    return key.replace("_", " "), "-"


def parse_range(text: str, option: str) -> np.ndarray:
    """``"start:stop:count"`` -> evenly spaced values (inclusive)."""
    parts = str(text).split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise InputError(f"'{text}' is not start:stop:count (e.g. -30:30:61)", key=option) from None
    if count < 1 or not (math.isfinite(start) and math.isfinite(stop)):
        raise InputError(f"'{text}': count must be at least 1 and the ends finite", key=option)
    return np.linspace(start, stop, count)


# -- computing --------------------------------------------------------------------------


def design_report(vehicle, axles) -> dict[str, dict[str, float]]:
    """``{axle: axle_metrics}``."""
    return {axle: axle_metrics(vehicle, axle) for axle in axles}


def _public(values: dict) -> dict[str, np.ndarray]:
    """The per-point metric arrays of a sweep (no points, no private keys)."""
    return {
        key: np.asarray(value)
        for key, value in values.items()
        if not key.startswith("_") and np.ndim(value) == 1
    }


def sweep_data(vehicle, sweep: str, axles, values: np.ndarray) -> dict[str, dict]:
    """Flat per-axle dicts of metric arrays for a sweep.

    ``values`` is wheel travel (mm), roll (deg) or rack travel (mm) for ``bump``,
    ``roll``, ``steer``.
    """
    out = {}
    for axle in axles:
        if sweep == "bump":
            left = CornerKinematics(vehicle, axle, "left").sweep_bump(values * 1e-3)
            out[axle] = _public(left)
        else:
            if sweep == "roll":
                result = sweep_roll(vehicle, axle, np.radians(values))
            else:
                result = sweep_steer_axle(vehicle, values * 1e-3)
            flat = _public(result)
            for side in ("left", "right"):
                flat.update({f"{side}_{k}": v for k, v in _public(result[side]).items()})
            out[axle] = flat
    return out


# -- writing ------------------------------------------------------------------------------


def _format(value: float) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    magnitude = abs(value)
    if magnitude >= 1000.0:
        return f"{value:.0f}"
    if magnitude >= 10.0:
        return f"{value:.2f}"
    if magnitude >= 0.1 or magnitude == 0.0:
        return f"{value:.3f}"
    return f"{value:.4f}"


def setup_summary(vehicle, axles) -> list[str]:
    """One line per axle: the set-up values the metrics depend on."""
    lines = []
    for axle in axles:
        s = vehicle.setup.axle(axle)
        lines.append(
            f"{axle:>5} set-up: camber {math.degrees(s.static_camber_rad):+.2f} deg, toe "
            f"{math.degrees(s.static_toe_rad):+.2f} deg, spring {s.spring_rate_n_per_m:.0f} N/m, "
            f"anti-roll rocker lever {s.arb_rocker_lever_m * 1e3:.1f} mm, tyre "
            f"{s.tyre_pressure_pa / 1e3:.0f} kPa"
        )
    return lines


def design_table(
    report: dict[str, dict[str, float]], title: str, setup_lines: list[str] = ()
) -> str:
    """A readable per-axle table of design metrics, unit column included."""
    axles = list(report)
    widths = (34, 9) + (12,) * len(axles)
    header = ("metric", "unit", *(axle for axle in axles))
    lines = [title, "=" * len(title), *setup_lines, "",
             _row(header, widths), _row(["-" * w for w in widths], widths)]  # fmt: skip
    for section, keys in DESIGN_SECTIONS:
        present = [key for key in keys if any(key in report[a] for a in axles)]
        if not present:
            continue
        lines.append(section)
        for key in present:
            name, unit = split_unit(key)
            cells = [_format(report[a][key]) if key in report[a] else "" for a in axles]
            lines.append(_row(("  " + name, unit, *cells), widths))
    if {"front", "rear"} <= set(axles):
        front = report["front"]["roll_stiffness_nm_per_deg"]
        total = front + report["rear"]["roll_stiffness_nm_per_deg"]
        lines.append(f"Roll stiffness distribution: {100.0 * front / total:.1f} % front")
    lines += ["", SIGN_NOTE]
    return "\n".join(lines)


def _row(cells, widths) -> str:
    first, *rest = cells
    return f"{first:<{widths[0]}}" + "".join(
        f"{cell:>{width}}" for cell, width in zip(rest, widths[1:], strict=True)
    )


def sweep_table(data: dict[str, dict], sweep: str, title: str) -> str:
    """Readable sweep tables, one block per axle, units in the headers."""
    lines = [title, "=" * len(title)]
    for axle, values in data.items():
        keys = [key for key in SWEEP_TABLE_KEYS[sweep] if key in values]
        headers = []
        for key in keys:
            name, unit = split_unit(key)
            headers.append(f"{name} [{unit}]")
        widths = [max(len(h), 9) + 1 for h in headers]
        lines += ["", f"{axle} axle" + (" (left corner)" if sweep == "bump" else "")]
        lines.append("".join(f"{h:>{w}}" for h, w in zip(headers, widths, strict=True)))
        for i in range(len(values[keys[0]])):
            cells = (_format(float(values[key][i])) for key in keys)
            lines.append("".join(f"{c:>{w}}" for c, w in zip(cells, widths, strict=True)))
    lines += ["", SIGN_NOTE]
    return "\n".join(lines)


def write_csv(data: dict[str, dict], path: str | Path) -> None:
    """One row per axle and point; columns ``axle`` then the metric keys."""
    keys = _all_keys(data)
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["axle", *keys])
        for axle, values in data.items():
            n = len(next(iter(values.values())))
            for i in range(n):
                writer.writerow(
                    [axle, *(repr(float(values[k][i])) if k in values else "" for k in keys)]
                )


def write_design_csv(report: dict[str, dict[str, float]], path: str | Path) -> None:
    """Design metrics as CSV: ``metric, <axle>...``."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["metric", *report])
        for key in _all_keys(report):
            writer.writerow([key, *(repr(report[a].get(key, float("nan"))) for a in report)])


def _all_keys(per_axle: dict[str, dict]) -> list[str]:
    """The keys of every axle's dict, first appearance first."""
    return list(dict.fromkeys(key for values in per_axle.values() for key in values))


PLOTS = {
    "bump": ("travel_mm", ("camber_deg", "toe_deg", "caster_deg", "kpi_deg",
                           "roll_centre_height_mm", "half_track_change_mm",
                           "spring_motion_ratio", "bump_steer_deg_per_mm")),
    "roll": ("roll_deg", ("camber_deg", "toe_deg", "travel_mm", "roll_centre_height_mm",
                          "roll_centre_lateral_mm", "arb_twist_deg", "half_track_change_mm",
                          "spring_motion_ratio")),
    "steer": ("rack_mm", ("road_wheel_angle_deg", "ackermann_percent", "camber_deg",
                          "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm",
                          "mechanical_trail_mm")),
}  # fmt: skip


def plot_sweep(data: dict[str, dict], sweep: str, path: str | Path, title: str) -> None:
    """The usual kinematic curves of a sweep as one figure (matplotlib, Agg)."""
    plt = pyplot()

    x_key, keys = PLOTS[sweep]
    fig, axes = plt.subplots(2, 4, figsize=(16, 7.5), constrained_layout=True)
    x_name, x_unit = split_unit(x_key)
    for ax, key in zip(axes.flat, keys, strict=True):
        for axle, values in data.items():
            x = values[x_key]
            if key in values:
                ax.plot(x, values[key], label=axle)
            for side, style in (("left", "-"), ("right", "--")):
                if f"{side}_{key}" in values:
                    ax.plot(x, values[f"{side}_{key}"], style, label=f"{axle} {side}")
        name, unit = split_unit(key)
        ax.set_title(f"{name} [{unit}]")
        ax.set_xlabel(f"{x_name} [{x_unit}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
