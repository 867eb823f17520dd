"""Calibrate the ASSUMED data of the reference car to the source's published baseline.

The source (a published Adams/Car model of this car) gives hardpoints, masses, springs,
anti-roll bars and the baseline set-up, and publishes its baseline results (docs/
fsae_reference.md, Published baseline). The values it does not give are ASSUMED in
vehicles/fsae_reference; this script re-chooses them, each within a plausible range, so
that the baseline set-up reproduces those results. docs/calibration.md records the outcome.

How a candidate is applied: through the DATA. The vehicle folder is copied to a temporary
folder, the candidate's values are written into the copy's vehicle.toml (key by key, the
comments kept), its engine torque curve is scaled, and the vehicle is loaded from the copy
with the package's own loader. That way every candidate goes through the same checks as a
user's file and the script does not depend on the Vehicle dataclass's field names (which
other work may rename): a parameter is a TOML key, so a key added later (such as a steering
column stiffness) is calibrated with ``--set section.key=value`` without editing this file.

Usage, from the repository root (``export PYTHONPATH=$PWD``)::

    python calibration/calibrate.py check                      # all six events, targets table
    python calibration/calibrate.py check --events brake acceleration
    python calibration/calibrate.py check --set brakes.max_total_torque_nm=1250
    python calibration/calibrate.py brake-window               # analytic lock window
    python calibration/calibrate.py solve acceleration         # 1-D search of one lever
    python calibration/calibrate.py solve ackermann
    python calibration/calibrate.py grid powertrain.engine_torque_scale 0.7 0.8 \\
        --events acceleration
    python calibration/calibrate.py grid steering.column_stiffness_nm_per_rad 500 1000 \\
        --events ackermann step-steer   # any TOML key, e.g. after the compliance merge

``check`` applies ``--set`` values on top of the shipped vehicle.toml; once the chosen values
are written there, ``check`` with no ``--set`` is the calibrated car.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
VEHICLE_DIR = REPO / "vehicles" / "fsae_reference"
SETUP = "baseline"
EVENTS = ("tilt", "brake", "acceleration", "ackermann", "skidpad", "step-steer")
#: A pseudo-key: factor on the torque column of the vehicle's engine torque curve.
TORQUE_SCALE = "powertrain.engine_torque_scale"
#: Pseudo-keys ``fit.QUANTITY@FZ``: the value of a target of the tyre's fit
#: (tyre/fit_targets.toml), the tyre then refitted. ``fit.peak_mu@FZ`` sets the lateral and
#: the longitudinal peak friction together (the fit keeps them alike).
FIT_PREFIX = "fit."
TYRE_TARGETS = "tyre/fit_targets.toml"


# -- targets: the source's published baseline ------------------------------------------------


@dataclass(frozen=True)
class Target:
    """One published baseline figure and how to read it from the event summaries."""

    name: str
    event: str
    value: float | str
    tolerance: float | None  #: None: a verdict, compared as text
    read: Callable[[Mapping], float | str | None]
    unit: str = ""

    def met(self, result) -> bool:
        if result is None:
            return False
        if self.tolerance is None:
            return result == self.value
        return abs(result - self.value) <= self.tolerance


def _tilt_uphill(summary: Mapping) -> float | None:
    fz = summary.get("min_fz_n") or {}
    return min(fz.get("fl", math.inf), fz.get("rl", math.inf)) if fz else None


def _tilt_verdict(summary: Mapping) -> str:
    fz = summary.get("min_fz_n") or {}
    lowest = "front" if fz.get("fl", 0.0) <= fz.get("rl", 0.0) else "rear"
    return f"{'passes' if summary.get('passed') else 'fails'}, {lowest} lowest"


def _brake_verdict(summary: Mapping) -> str:
    locks = summary.get("lock_time_s") or {}
    locked = {wheel for wheel, t in locks.items() if t is not None}
    front = "fronts lock" if locked & {"fl", "fr"} else "fronts do not"
    rear = "rears lock" if {"rl", "rr"} <= locked else "rears do not"
    return f"{rear}, {front}"


def _skidpad(key: str, absolute: bool = False):
    def read(summary: Mapping):
        value = summary.get(key)
        return None if value is None else (abs(value) if absolute else value)

    return read


TARGETS = (
    Target("tilt verdict", "tilt", "passes, front lowest", None, _tilt_verdict),
    Target("tilt lowest uphill tyre", "tilt", 44.0, 15.0, _tilt_uphill, "N"),
    Target("brake verdict", "brake", "rears lock, fronts do not", None, _brake_verdict),
    Target("acceleration 75 m", "acceleration", 5.21, 0.15, _skidpad("time_s"), "s"),
    Target("skidpad limit speed", "skidpad", 45.0, 1.5, _skidpad("speed_kph"), "km/h"),
    Target("skidpad lateral acceleration", "skidpad", 1.7, 0.08, _skidpad("lat_acc_g"), "g"),
    Target("skidpad roll", "skidpad", 3.55, 0.5, _skidpad("roll_deg", True), "deg"),
    Target("tau_s", "ackermann", 0.182, 0.004, _skidpad("tau_s")),
    Target("K_us", "step-steer", 0.045, 0.02, _skidpad("k_us_rad_per_g"), "rad/g"),
)


# -- applying candidate values to a copy of the vehicle folder ------------------------------


def set_toml_value(text: str, dotted_key: str, value: float | str) -> str:
    """``text`` of a TOML file with ``section.key`` set to ``value``, comments kept.

    A key missing from its section is added at the section's end.
    """
    section, key = dotted_key.rsplit(".", 1)
    literal = f'"{value}"' if isinstance(value, str) else repr(float(value))
    lines = text.splitlines(keepends=True)
    header = re.compile(rf"^\s*\[{re.escape(section)}\]\s*(#.*)?$")
    start = next((i for i, line in enumerate(lines) if header.match(line)), None)
    if start is None:
        raise KeyError(f"vehicle.toml has no section [{section}] (for {dotted_key})")
    end = next(
        (i for i in range(start + 1, len(lines)) if lines[i].lstrip().startswith("[")),
        len(lines),
    )
    pattern = re.compile(rf"^(\s*{re.escape(key)}\s*=\s*)([^#\n]*?)(\s*#.*)?$")
    for i in range(start + 1, end):
        match = pattern.match(lines[i].rstrip("\n"))
        if match:
            lines[i] = f"{match.group(1)}{literal}{match.group(3) or ''}\n"
            return "".join(lines)
    last = end
    while last > start + 1 and not lines[last - 1].strip():
        last -= 1
    lines.insert(last, f"{key} = {literal}\n")
    return "".join(lines)


def scale_torque_curve(path: Path, factor: float) -> None:
    """Multiply the torque column of an engine torque CSV by ``factor`` (comments kept)."""
    out = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#") or not line.strip() or line.startswith("speed"):
            out.append(line)
            continue
        speed, torque = next(csv.reader([line]))
        out.append(f"{speed},{float(torque) * factor:.2f}")
    path.write_text("\n".join(out) + "\n", encoding="utf-8")


def set_fit_target(text: str, quantity: str, fz_n: float, value: float) -> str:
    """``text`` of a fit-targets TOML with the value of the target ``quantity`` at ``fz_n``
    (at the file's own pressure) set to ``value``."""
    blocks = text.split("[[targets]]")
    hits = 0
    for i, block in enumerate(blocks[1:], 1):
        body = block.split("\n# --")[0]
        if "pressure_kpa" in body or not re.search(rf'quantity\s*=\s*"{quantity}"', body):
            continue
        load = re.search(r"fz_n\s*=\s*([0-9.eE+-]+)", body)
        if load is None or abs(float(load.group(1)) - fz_n) > 0.5:
            continue
        blocks[i] = re.sub(r"(?m)^value\s*=\s*[^#\n]*", f"value = {value!r}", block, count=1)
        hits += 1
    if not hits:
        raise KeyError(f"{TYRE_TARGETS} has no target {quantity} at {fz_n} N")
    return "[[targets]]".join(blocks)


def refit_tyre(folder: Path, targets: Mapping[str, float]) -> None:
    """Refit the tyre of the vehicle copy in ``folder`` with changed fit targets."""
    from fsae_mbs.tyre import fit

    path = folder / TYRE_TARGETS
    text = path.read_text(encoding="utf-8")
    for key, value in targets.items():
        quantity, _, load = key.removeprefix(FIT_PREFIX).partition("@")
        quantities = (
            ("lateral_peak_mu", "longitudinal_peak_mu") if quantity == "peak_mu" else (quantity,)
        )
        for name in quantities:
            text = set_fit_target(text, name, float(load), float(value))
    path.write_text(text, encoding="utf-8")
    written, rows, result = fit.run(path)
    print(f"  tyre refit: {result.message} ({result.evaluations} evaluations), {written.name}")
    for name, wanted, achieved in rows:
        print(f"    {name}: {wanted} -> {achieved}")


def vehicle_with(values: Mapping[str, float], folder: Path, source: Path = VEHICLE_DIR):
    """The vehicle of ``source`` with ``values`` (dotted TOML keys) applied, via a copy in
    ``folder``. Returns the loaded Vehicle (baseline set-up)."""
    import fsae_mbs

    target = folder / source.name
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(source, target)
    toml = target / "vehicle.toml"
    text = toml.read_text(encoding="utf-8")
    fit_targets = {k: v for k, v in values.items() if k.startswith(FIT_PREFIX)}
    if fit_targets:
        refit_tyre(target, fit_targets)
    for key, value in values.items():
        if key.startswith(FIT_PREFIX):
            continue
        if key == TORQUE_SCALE:
            curve = re.search(r'^\s*torque_curve\s*=\s*"([^"]+)"', text, re.M)
            scale_torque_curve(target / curve.group(1), float(value))
        else:
            text = set_toml_value(text, key, value)
    toml.write_text(text, encoding="utf-8")
    return fsae_mbs.load_vehicle(target, setup=target / "setups" / f"{SETUP}.toml")


# -- running the events -------------------------------------------------------------------


def run_events(values: Mapping[str, float], events: Iterable[str]) -> dict[str, dict]:
    """Summaries of ``events`` (full procedures) of the car with ``values`` applied.

    The step-steer series takes tau_s from the Ackermann test when that ran too.
    """
    import fsae_mbs

    summaries: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="calibrate_") as folder:
        car = vehicle_with(values, Path(folder))
        for name in EVENTS:
            if name not in events:
                continue
            options = {}
            if name == "step-steer" and "ackermann" in summaries:
                options["tau_s"] = summaries["ackermann"].get("tau_s")
            started = time.perf_counter()
            summary = dict(fsae_mbs.run_event(name, car, **options).summary)
            summary["_wall_s"] = time.perf_counter() - started
            summaries[name] = summary
            print(
                f"  {name}: {summary.get('status')} ({summary['_wall_s']:.0f} s wall)", flush=True
            )
    return summaries


def result_of(target: Target, summaries: Mapping[str, Mapping]):
    summary = summaries.get(target.event)
    return None if summary is None else target.read(summary)


def _show(value) -> str:
    if value is None:
        return "-"
    return value if isinstance(value, str) else f"{value:.4g}"


def table(summaries: Mapping[str, Mapping]) -> str:
    """Markdown table: each target beside the model's result."""
    rows = ["| target | source | tolerance | model | met |", "|---|---|---|---|---|"]
    for target in TARGETS:
        if target.event not in summaries:
            continue
        result = result_of(target, summaries)
        tolerance = "verdict" if target.tolerance is None else f"+-{target.tolerance:g}"
        rows.append(
            f"| {target.name} | {_show(target.value)} {target.unit} | {tolerance} | "
            f"{_show(result)} | {'yes' if target.met(result) else 'NO'} |"
        )
    return "\n".join(rows)


def extras(summaries: Mapping[str, Mapping]) -> str:
    """Figures beside the targets that explain them (not targets themselves)."""
    lines = []
    if "tilt" in summaries:
        s = summaries["tilt"]
        lines.append(f"tilt: min Fz {s.get('min_fz_n')}, at {s.get('angle_deg_at_min')} deg")
    if "brake" in summaries:
        s = summaries["brake"]
        lines.append(
            f"brake: lock times {s.get('lock_time_s')}, start {s.get('brake_start_time_s')} s"
        )
    if "acceleration" in summaries:
        s = summaries["acceleration"]
        lines.append(
            f"acceleration: shifts {s.get('shift_times_s')} s, final {s.get('final_speed_kph')}"
        )
    if "skidpad" in summaries:
        s = summaries["skidpad"]
        lines.append(
            f"skidpad: steering wheel max {s.get('max_steering_wheel_deg')} deg (source 74.5)"
        )
    return "\n".join(lines)


# -- the levers and their searches ---------------------------------------------------------


@dataclass(frozen=True)
class Lever:
    """A one-event, monotonic lever: solve ``key`` in ``bounds`` for one target."""

    key: str
    bounds: tuple[float, float]  #: plausible range
    target: str  #: name of a Target
    xtol: float


LEVERS = {
    # the scale is on the shipped curve (42.1 N m peak): 0.9-1.3 is a 38-55 N m peak
    "acceleration": Lever(TORQUE_SCALE, (0.9, 1.3), "acceleration 75 m", 0.005),
    "ackermann": Lever("steering.rack_travel_per_steering_wheel_mm_per_rad", (11.0, 15.0),
                       "tau_s", 0.02),
}  # fmt: skip


def solve(lever: Lever, base: Mapping[str, float]) -> float:
    """Value of ``lever.key`` meeting its target (bracketing root search, few runs)."""
    from scipy.optimize import brentq

    target = next(t for t in TARGETS if t.name == lever.target)

    def miss(x: float) -> float:
        summaries = run_events({**base, lever.key: x}, [target.event])
        result = result_of(target, summaries)
        print(f"{lever.key} = {x:.5g}: {target.name} {_show(result)} (target {target.value})")
        return result - target.value

    return brentq(miss, *lever.bounds, xtol=lever.xtol)


def brake_window(values: Mapping[str, float] | None = None) -> dict[str, float]:
    """Total brake torques (N m) between which the rears lock and the fronts do not.

    Quasi-static: axle loads from the load transfer at the deceleration reached (rigid
    body, centre-of-mass height over wheelbase, aero downforce at the speed), peak
    longitudinal friction of the tyre on the vehicle's road at each wheel's load, loaded
    radius at static load. The fronts see most load while the rears lock and slide (the
    deceleration is then highest), at the lowest speed (no downforce): that is the upper
    bound. The rears lock at the start of the stop (full downforce) above the lower bound.
    """
    import numpy as np
    from scipy.optimize import brentq

    from fsae_mbs.tyre.metrics import longitudinal_peak

    with tempfile.TemporaryDirectory(prefix="calibrate_") as folder:
        car = vehicle_with(values or {}, Path(folder))
    tyre = car.tyre.with_road_friction(car.road_friction)
    mass = car.mass.total_mass_kg
    weight = mass * 9.80665
    height = float(car.mass.centre_of_mass_m[2])  # above the ground, m
    wheelbase = car.wheelbase_m
    static = car.static_axle_loads_n()
    front_share = car.setup.brake_balance_front
    radius = float(tyre.loaded_radius(weight / 4.0))
    aero = car.aero

    def loads(decel_g: float, speed: float) -> tuple[float, float]:
        down = 0.5 * aero.air_density_kg_per_m3 * aero.downforce_area_m2 * speed**2
        shift = weight * decel_g * height / wheelbase
        cp = aero.centre_of_pressure_front
        return static["front"] + shift + cp * down, static["rear"] - shift + (1 - cp) * down

    def peak(fz_axle: float) -> float:
        return longitudinal_peak(tyre, fz_axle / 2).mu * fz_axle

    def sliding(fz_axle: float) -> float:
        return -float(np.asarray(tyre.evaluate(fz_axle / 2, -1.0, 0.0, 0.0).fx)) * 2

    def rear_lock(torque: float, speed: float) -> float:
        front, rear = loads(torque / radius / weight, speed)
        return (1 - front_share) * torque / radius - peak(rear)

    def front_lock(torque: float, speed: float) -> float:
        decel = torque / radius / weight
        for _ in range(60):  # rears locked and sliding: the deceleration they add
            front, rear = loads(decel, speed)
            decel = (front_share * torque / radius + sliding(rear)) / weight
        front, rear = loads(decel, speed)
        return front_share * torque / radius - peak(front)

    start_speed = 65.7 / 3.6
    return {
        "rear_lock_at_start_nm": brentq(rear_lock, 100.0, 8000.0, args=(start_speed,)),
        "rear_lock_at_rest_nm": brentq(rear_lock, 100.0, 8000.0, args=(0.0,)),
        "front_lock_at_rest_nm": brentq(front_lock, 100.0, 8000.0, args=(0.0,)),
        "front_lock_at_start_nm": brentq(front_lock, 100.0, 8000.0, args=(start_speed,)),
        "loaded_radius_m": radius,
        "height_m": height,
    }


# -- command line --------------------------------------------------------------------------


def _values(pairs: list[str]) -> dict[str, float]:
    values = {}
    for pair in pairs or []:
        key, _, value = pair.partition("=")
        if not value:
            raise SystemExit(f"--set wants section.key=value, got {pair!r}")
        values[key.strip()] = float(value)
    return values


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    check = commands.add_parser("check", help="run events, print targets beside results")
    check.add_argument("--events", nargs="+", default=list(EVENTS), choices=EVENTS)
    check.add_argument("--json", type=Path, help="also write the event summaries here")
    commands.add_parser("brake-window", help="analytic window of the brake torque capacity")
    solve_cmd = commands.add_parser("solve", help="1-D search of a one-event lever")
    solve_cmd.add_argument("lever", choices=sorted(LEVERS))
    grid = commands.add_parser("grid", help="run events for each value of one key")
    grid.add_argument("key")
    grid.add_argument("grid_values", nargs="+", type=float)
    grid.add_argument("--events", nargs="+", default=list(EVENTS), choices=EVENTS)
    for sub in (check, solve_cmd, grid, commands.choices["brake-window"]):
        sub.add_argument("--set", action="append", metavar="SECTION.KEY=VALUE",
                         help="override a vehicle.toml value (repeatable)")  # fmt: skip
    args = parser.parse_args(argv)
    base = _values(args.set)

    if args.command == "check":
        summaries = run_events(base, args.events)
        print(table(summaries))
        print(extras(summaries))
        if args.json:
            args.json.write_text(json.dumps(summaries, indent=1, default=str), encoding="utf-8")
    elif args.command == "brake-window":
        for key, value in brake_window(base).items():
            print(f"{key}: {value:.4g}")
    elif args.command == "solve":
        lever = LEVERS[args.lever]
        value = solve(lever, base)
        print(f"{lever.key} = {value:.5g} meets {lever.target}")
    elif args.command == "grid":
        for value in args.grid_values:
            print(f"== {args.key} = {value:g}")
            summaries = run_events({**base, args.key: value}, args.events)
            print(table(summaries))
            print(extras(summaries))
    return 0


if __name__ == "__main__":
    sys.exit(main())
