"""What ``fsae-mbs ocp`` does: load the car and track, solve (:func:`fsae_mbs.ocp.run_ocp`),
write the plots, and render the report as text.

The report is the :class:`~fsae_mbs.result.Outcome`'s JSON: the solve's figures with units
in the keys (``lap_time_s``, ``solve_time_s``), ``status`` (passed when IPOPT reached its
optimal status, error otherwise), ``reason`` (the solver's message) and the hashes.
"""

from __future__ import annotations

from fsae_mbs.errors import InputError, require_extra
from fsae_mbs.ocp.run import FREE_CHOICES, run_ocp
from fsae_mbs.track import load_track
from fsae_mbs.vehicle.double_track import DoubleTrackVehicle
from fsae_mbs.vehicle.folder import load_vehicle


def run_ocp_command(
    track_path,
    vehicle_dir,
    setup_path=None,
    free="",
    road_friction=None,
    step_m=1.0,
    scheme="trapezoidal",
    plot_dir=None,
    centreline=False,
    line_out=None,
) -> dict:
    """Solve and report (the ``fsae-mbs ocp`` command without the printing).

    Parameters
    ----------
    centreline : bool
        Hold the car on the centreline (``OcpSettings.centreline``).
    line_out : path-like, optional
        Write the optimal racing line there as a track CSV (:mod:`fsae_mbs.ocp.line`); for
        an FSAE car the report then has the quasi-static lap on that line too.

    Returns
    -------
    dict
        The outcome's JSON (:func:`run_ocp`) with ``plots`` written when ``plot_dir``:
        the PNG files; the folder also gets the outcome's ``summary.json``.
    """
    from fsae_mbs.ocp.double_track import car_from_double_track  # lazy: casadi
    from fsae_mbs.ocp.settings import OcpSettings  # lazy: numpy

    groups = parse_free(free)
    require_extra("casadi", "ocp")
    track = load_track(track_path, step_m=step_m)
    vehicle = load_vehicle(vehicle_dir, setup=setup_path)
    if isinstance(vehicle, DoubleTrackVehicle):
        car = car_from_double_track(vehicle, road_friction=road_friction or 1.0)
    else:
        car = vehicle.on_road(road_friction)
    settings = OcpSettings(step_m=step_m, scheme=scheme, centreline=centreline)
    outcome = run_ocp(car, track, groups, settings, line_out=line_out)
    report = outcome.to_json()
    if plot_dir is not None:
        files = outcome.save(plot_dir)
        report["plots"] = [str(path) for path in files if path.suffix == ".png"]
    return report


def parse_free(text: str) -> tuple[str, ...]:
    """The ``--free`` list as a tuple of group names (InputError for an unknown one)."""
    names = tuple(name.strip() for name in text.split(",") if name.strip())
    for name in names:
        if name not in FREE_CHOICES:
            raise InputError(
                f"unknown free parameter {name!r} (choose from {', '.join(FREE_CHOICES)})",
                key="--free",
            )
    return names


def format_report(report: dict) -> str:
    """Human-readable lines of a report."""
    lines = [f"{report['track']} / {report['vehicle']} ({report['setup']}): {report['message']}"]
    if report["success"]:
        lines.append(f"  lap time              {report['lap_time_s']:.3f} s")
    lines.append(
        f"  solver                {report['solver_status']}, {report['iterations']} "
        f"iterations, {report['solve_time_s']:.2f} s (+ {report['build_time_s']:.2f} s "
        "set-up)"
    )
    if "baseline" in report:
        base = report["baseline"]
        text = f"{base['lap_time_s']:.3f} s" if base["success"] else base["solver_status"]
        lines.append(f"  baseline set-up       {text}")
        if report.get("lap_time_gain_s") is not None:
            lines.append(f"  gain                  {report['lap_time_gain_s'] * 1e3:.1f} ms")
    for key, value in report["parameters"].items():
        lines.append(f"  {key:<34s} {value:.6g}")
    if "quasi_static_lap_time_s" in report:
        quasi_static = report["quasi_static_lap_time_s"]
        lines.append(f"  quasi-static lap      {quasi_static:.3f} s (centreline)")
    if "quasi_static_on_line_lap_time_s" in report:
        on_line = report["quasi_static_on_line_lap_time_s"]
        lines.append(f"  quasi-static lap      {on_line:.3f} s (on the racing line)")
    if "line_out" in report:
        lines.append(f"  racing line written   {report['line_out']}")
    for axle, errors in report["metamodel_fit"].items():
        lines.append(
            f"  meta-model {axle:<6s}     ride height RMS {errors['ride_height_rms_mm']:.2f} "
            f"mm (max {errors['ride_height_max_mm']:.2f}), roll RMS "
            f"{errors['roll_rms_deg']:.3f} deg (max {errors['roll_max_deg']:.3f})"
        )
    return "\n".join(lines)
