"""What the understeer report runs for one set-up, and the numbers it draws from the runs.

For each set-up: the Ackermann test (tau_s), the step-steer series at 50 km/h and the
constant-radius test (the two K_us methods), and the constant-radius test once more on a
copy of the car whose tyre has no camber sensitivity (the camber part of the understeer
budget). The numbers are those of :mod:`fsae_mbs.events.steady_state_analysis`; SI inside, units in
the keys.

Every layer takes its tyre from ``vehicle.tyre``, so the camber-free car is the same car
with a tyre whose camber scalings LGAX, LGAY, LGAZ are 0.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.events import steady_state_analysis as understeer
from fsae_mbs.events.registry import run_event
from fsae_mbs.kinematics import sweep_steer_axle
from fsae_mbs.units import KPH

#: The report's runs, by key: (event name, which copy of the car: see :func:`car_variants`).
RUNS = {
    "ackermann": ("ackermann", "car"),
    "step-steer": ("step-steer", "car"),
    "constant-radius": ("constant-radius", "car"),
    "constant-radius-no-camber": ("constant-radius", "no_camber"),
    "constant-radius-rigid-steering": ("constant-radius", "rigid_steering"),
}
#: The camber scalings of PAC2002 (MF 6.1 files name the first two LKYC, LKZC).
CAMBER_SCALINGS = ("LGAX", "LGAY", "LGAZ")


@dataclass
class SetupRuns:
    """One set-up's runs (Outcomes by :data:`RUNS` key) and its report numbers."""

    label: str
    vehicle: object
    outcomes: dict = field(default_factory=dict)
    numbers: dict = field(default_factory=dict)
    wall_time_s: float = 0.0


def car_variants(vehicle) -> dict:
    """The car, the car on a camber-blind tyre, the car with a rigid steering."""
    steering = dataclasses.replace(vehicle.steering, torsional_stiffness_nm_per_rad=None)
    return {
        "car": vehicle,
        "no_camber": without_camber(vehicle),
        "rigid_steering": dataclasses.replace(vehicle, steering=steering),
    }


def without_camber(vehicle):
    """The car on its tyre without camber sensitivity (camber scalings set to 0)."""
    return dataclasses.replace(
        vehicle, tyre=vehicle.tyre.with_coefficients(**dict.fromkeys(CAMBER_SCALINGS, 0.0))
    )


def run_setup(
    vehicle,
    label: str | None = None,
    *,
    quick=False,
    backend=None,
    progress: Callable[[str], None] | None = None,
) -> SetupRuns:
    """Every run of the report for one set-up, and its numbers.

    ``backend``: the events' backend (None: the full model).
    """
    progress = progress or (lambda message: None)
    result = SetupRuns(label or vehicle.setup.name, vehicle)
    started = time.perf_counter()
    cars = car_variants(vehicle)
    tau_s = None
    for key, (event, variant) in RUNS.items():
        progress(f"{result.label}: {key} ...")
        options = dict(quick=quick, backend=backend, progress=progress)
        if event != "ackermann":
            options["tau_s"] = tau_s
        outcome = run_event(event, cars[variant], **options)
        result.outcomes[key] = outcome
        if key == "ackermann":
            tau_s = outcome.summary.get("tau_s")
    result.wall_time_s = time.perf_counter() - started
    result.numbers = setup_numbers(vehicle, result.outcomes)
    result.numbers["wall_time_s"] = result.wall_time_s
    return result


def rack_only_steer_deg(vehicle, points) -> np.ndarray | None:
    """The front road-wheel angle (mean of both) the rack alone gives at each point's rack
    travel, deg: the kinematics at design ride height. None without rack channels or a
    steered front axle."""
    rack_mm = understeer.column(points, "rack_mm")
    if rack_mm is None or not getattr(vehicle.front, "steered", False):
        return None
    table = np.linspace(rack_mm.min() - 1.0, rack_mm.max() + 1.0, 25)
    sweep = sweep_steer_axle(vehicle, table * 1e-3)
    return np.interp(rack_mm, table, sweep["road_wheel_angle_deg"])


def setup_numbers(vehicle, outcomes: dict) -> dict:
    """The report's numbers of one set-up from its outcomes (see :data:`RUNS`)."""
    wheelbase = vehicle.wheelbase_m
    ackermann = outcomes["ackermann"].summary
    tau_s = ackermann.get("tau_s")
    numbers = {
        "setup": vehicle.setup.name,
        "wheelbase_m": wheelbase,
        "tau_s": tau_s,
        "status": {key: outcome.status.value for key, outcome in outcomes.items()},
        "reasons": {key: outcome.reason for key, outcome in outcomes.items()},
    }
    methods = {}
    for key in RUNS:
        if key == "ackermann":
            continue
        points = outcomes[key].summary.get("points") or []
        rack_only = rack_only_steer_deg(vehicle, points) if key != "step-steer" else None
        gradients = understeer.point_gradients(points, wheelbase, tau_s, rack_only)
        gradients["max_lat_acc_g"] = max((p["lat_acc_g"] for p in points), default=None)
        gradients["points"] = len(points)
        methods[key] = gradients
    for gradients in methods.values():
        slope = gradients["steer_gradient_rad_per_g"]
        # K_us moves by the steer slope x the relative error of tau_s: per 1 % of it
        gradients["k_us_per_percent_tau_s_rad_per_g"] = None if slope is None else 0.01 * slope
    numbers["step_steer"] = methods["step-steer"]
    numbers["step_steer"]["speed_kph"] = _step_speed_kph(outcomes["step-steer"])
    # the event's K_us from the front road-wheel angle channels instead of tau_s x SWA
    numbers["step_steer"]["k_us_road_wheel_rad_per_g"] = outcomes["step-steer"].summary.get(
        "k_us_road_wheel_rad_per_g"
    )
    numbers["constant_radius"] = methods["constant-radius"]
    numbers["constant_radius"]["radius_m"] = outcomes["constant-radius"].summary.get("radius_m")
    numbers["constant_radius_no_camber"] = methods["constant-radius-no-camber"]
    numbers["constant_radius_rigid_steering"] = methods["constant-radius-rigid-steering"]
    step, circle = numbers["step_steer"], numbers["constant_radius"]
    if step["k_us_rad_per_g"] is not None and circle["k_us_rad_per_g"] is not None:
        numbers["agreement"] = understeer.agreement(circle, step)
    for name in ("step_steer", "constant_radius"):
        k_us = numbers[name]["k_us_rad_per_g"]
        if k_us is not None:
            numbers[name]["speed"] = understeer.characteristic_speed(k_us, wheelbase)
    numbers["budget"] = budget(numbers)
    return numbers


def _step_speed_kph(outcome) -> float | None:
    speed = outcome.summary.get("fit_speed_kph")
    if speed is None:
        points = outcome.summary.get("points") or []
        speed = float(np.mean([p["speed_kph"] for p in points])) if points else None
    return speed


def budget(numbers: dict) -> dict | None:
    """The understeer budget of the constant-radius K_us (see
    :func:`understeer.understeer_budget`); None when a part is missing."""
    circle, free = numbers["constant_radius"], numbers["constant_radius_no_camber"]
    rigid = numbers["constant_radius_rigid_steering"]
    needed = (
        circle["k_us_rad_per_g"],
        free["k_us_rad_per_g"],
        free["slip_difference_gradient_rad_per_g"],
        circle["roll_steer_gradient_rad_per_g"],
        rigid["k_us_rad_per_g"],
    )
    if any(value is None for value in needed):
        return None
    *parts, rigid_k_us = needed
    return understeer.understeer_budget(*parts, compliance_rad_per_g=parts[0] - rigid_k_us)


def measured_yaw_rate_gain(points, tau_s: float):
    """(speed m/s, r / delta 1/s) of steady points (delta = tau_s x steering-wheel angle)."""
    speed = understeer.column(points, "speed_kph") * KPH
    steer = tau_s * np.radians(understeer.column(points, "steering_wheel_deg"))
    return speed, np.radians(understeer.column(points, "yaw_rate_deg_per_s")) / steer
