"""Run the FSAE events on a vehicle: drive, post-process, write channels, plots and JSON.

Each ``run_<event>(vehicle, ...)`` plays the event's mini-events (from
:mod:`fsae_mbs.events.definitions`) with a :class:`~fsae_mbs.drivers.MiniEventDriver`
on a backend (the full model by default), computes the event's figures and, given
``out_dir``, writes ``<out_dir>/<event>/summary.json``, the channels and the plots. An
event that cannot complete reports ``passed: false`` with a ``reason`` and still writes
what it computed. Frames ISO 8855; SI inside, units in the summary's key names.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import MiniEventDriver
from fsae_mbs.events import analysis, plots
from fsae_mbs.events import channels as ch
from fsae_mbs.events.backend import Backend, FullModelBackend, RunOutput
from fsae_mbs.events.definitions import (
    AccelerationEvent,
    AckermannTest,
    BrakeTest,
    Skidpad,
    StepSteerSeries,
    TiltTest,
    road_friction,
)
from fsae_mbs.events.report import json_text
from fsae_mbs.events.search import SearchRun, limit_speed_search
from fsae_mbs.units import KPH, G

Progress = Callable[[str], None]
#: Recording interval of the brake test's model channels (wheel lock times), s.
LOCK_RESOLUTION_S = 0.001
#: Moving-average window of the acceleration event's peak acceleration, s.
PEAK_WINDOW_S = 0.1


@dataclass
class EventReport:
    """What an event produced: its JSON summary, the files written and the runs."""

    name: str
    summary: dict
    files: list[Path] = field(default_factory=list)
    runs: list[RunOutput] = field(default_factory=list)


def _quiet(message: str) -> None:
    pass


def _chosen(procedure, default: type, quick: bool, vehicle):
    """The procedure to run: ``procedure`` (``default()`` when None), quick variant if asked,
    on its own road or else the vehicle's."""
    procedure = procedure or default()
    procedure = dataclasses.replace(procedure, road_friction=road_friction(procedure, vehicle))
    return procedure.quick() if quick else procedure


def _drive(vehicle, event, end_time_s, backend, tuning=None, **options) -> RunOutput:
    driver = MiniEventDriver.for_vehicle(event, vehicle, tuning)
    return (backend or FullModelBackend())(vehicle, event, driver, end_time_s, **options)


def _base_summary(name: str, vehicle, quick: bool, runs: list[RunOutput], road: float) -> dict:
    last = runs[-1] if runs else None
    outcome = last.driver.outcome if last else None
    if last is None:
        reason = "no run"
    elif last.error:
        reason = last.error
    elif outcome is None:
        reason = f"the run ended at {last.simulated_time_s:.2f} s before the event completed"
    else:
        reason = outcome.reason
    return {
        "event": name,
        "vehicle": vehicle.name,
        "setup": vehicle.setup.name,
        "quick": quick,
        "road_friction": road,
        "passed": bool(outcome and outcome.completed and not last.error),
        "reason": reason,
        "simulated_time_s": float(sum(run.simulated_time_s for run in runs)),
        "wall_time_s": float(sum(run.wall_time_s for run in runs)),
        "runs": len(runs),
    }


def _fail(summary: dict, reason: str) -> None:
    if summary["passed"]:
        summary["reason"] = reason
    summary["passed"] = False


def _channels_at(run: RunOutput, names: dict[str, str], time_s: np.ndarray):
    """Model channels ``{key: name}`` resampled on ``time_s``; None when one is missing."""
    model_time = run.channel(ch.TIME)
    if model_time is None or not all(name in run.channels for name in names.values()):
        return None
    return {key: np.interp(time_s, model_time, run.channels[name]) for key, name in names.items()}


def _channel_at(run: RunOutput, name: str, time_s: np.ndarray):
    """One model channel resampled on ``time_s``; None when the model has none of that name."""
    values = _channels_at(run, {name: name}, time_s)
    return None if values is None else values[name]


def _front_steer_deg(run: RunOutput, time_s: np.ndarray):
    """Mean front road-wheel angle (model channels) on ``time_s``, deg; None without them."""
    steer = _channels_at(run, {code: ch.STEER_DEG[code] for code in ("fl", "fr")}, time_s)
    return None if steer is None else 0.5 * (steer["fl"] + steer["fr"])


# -- tilt ---------------------------------------------------------------------------------


def run_tilt(
    vehicle,
    procedure: TiltTest | None = None,
    *,
    quick=False,
    backend=None,
    out_dir=None,
    progress: Progress = _quiet,
) -> EventReport:
    """Tilt-table test: every tyre's normal force against platform angle."""
    procedure = _chosen(procedure, TiltTest, quick, vehicle)
    progress(
        f"tilt: platform to {procedure.max_angle_deg:g} deg at {procedure.rate_deg_per_s:g} deg/s"
    )
    run = _drive(vehicle, procedure.event(vehicle), procedure.duration_s + 0.2, backend)
    summary = _base_summary("tilt", vehicle, quick, [run], procedure.road_friction)
    time_s = run.channel(ch.TIME)
    forces = {code: run.channel(name) for code, name in ch.NORMAL_FORCE.items()}
    files: list[Path] = []
    if time_s is None or any(value is None for value in forces.values()):
        _fail(summary, "the model gave no normal-force channels")
        return _finish("tilt", summary, [run], out_dir, files)
    angle = run.channel(ch.ROAD_TILT_DEG)
    if angle is None:
        started = np.clip(time_s - procedure.settle_s, 0.0, None)
        angle = np.minimum(started * procedure.rate_deg_per_s, procedure.max_angle_deg)
    figures = analysis.tilt_summary(angle, forces, procedure.min_normal_force_n)
    total = sum(forces.values())
    weight_n = vehicle.mass.total_mass_kg * G
    weight = weight_n * np.cos(np.radians(angle))
    settled = time_s > procedure.settle_s
    error = np.abs(total - weight)[settled]
    passed = figures.pop("passed")
    summary.update(figures)
    summary["max_fz_sum_error_n"] = float(error.max()) if error.size else None
    summary["weight_n"] = float(weight_n)
    outcome = run.driver.outcome
    lifted = bool(outcome and outcome.reason.startswith("wheel lift"))
    summary["lift_angle_deg"] = float(angle[-1]) if lifted else None
    if not passed:
        _fail(
            summary, f"{figures['lowest_wheel']} unloaded at {figures['angle_deg_at_min']:.1f} deg"
        )
    if out_dir is not None:
        files.append(
            plots.tilt_plot(angle, forces, _event_dir(out_dir, "tilt") / "normal_forces.png")
        )
    return _finish("tilt", summary, [run], out_dir, files)


# -- brake ---------------------------------------------------------------------------------


def run_brake(
    vehicle,
    procedure: BrakeTest | None = None,
    *,
    quick=False,
    backend=None,
    out_dir=None,
    progress: Progress = _quiet,
) -> EventReport:
    """Brake test: launch, first-gear run to the brake speed, full stop; lock times."""
    procedure = _chosen(procedure, BrakeTest, quick, vehicle)
    progress(
        f"brake: {procedure.brake_speed_kph:g} km/h to a stop at road friction "
        f"{procedure.road_friction:g}"
    )
    end_time = 6.0 if procedure.rolling_start else 25.0
    # lock times to the millisecond: the model records every LOCK_RESOLUTION_S
    event = procedure.event(vehicle)
    run = _drive(vehicle, event, end_time, backend, output_interval_s=LOCK_RESOLUTION_S)
    summary = _base_summary("brake", vehicle, quick, [run], procedure.road_friction)
    trace = run.trace
    braking = next((r for r in run.driver.log if r.name == "braking"), None)
    brake_start = braking.start_time_s if braking else math.inf
    model_time = run.channel(ch.TIME)
    lock_time = model_time if model_time is not None else trace["time_s"]
    spins = _channels_at(run, ch.WHEEL_SPIN, lock_time)
    car_speed = np.interp(lock_time, trace["time_s"], trace["speed_m_per_s"])
    stop = analysis.stopping_distance_m(
        trace["time_s"],
        trace["distance_m"],
        trace["brake"],
        trace["speed_m_per_s"],
        procedure.stop_speed_kph * KPH,
    )
    summary["initial_speed_kph"] = float(braking.start_speed_m_per_s / KPH) if braking else None
    summary.update(stop)
    summary["brake_balance_front"] = vehicle.setup.brake_balance_front
    files: list[Path] = []
    if spins is None:
        summary.update(all_locked=False, lock_time_s=dict.fromkeys(ch.CODES))
        _fail(summary, "the model gave no wheel-spin channels")
        return _finish("brake", summary, [run], out_dir, files)
    locks = analysis.lock_times(
        lock_time,
        car_speed,
        spins,
        brake_start,
        moving_speed_m_per_s=procedure.stop_speed_kph * KPH,
    )
    locks = {code: _ms(t) for code, t in locks.items()}
    summary["lock_time_s"] = locks
    summary["lock_delay_s"] = {
        code: (None if t is None else _ms(t - (stop["brake_start_time_s"] or brake_start)))
        for code, t in locks.items()
    }
    summary["all_locked"] = all(t is not None for t in locks.values())
    if summary["stopping_distance_m"] is not None:
        summary["total_distance_m"] = float(trace["distance_m"][-1])
        if summary["total_distance_m"] > procedure.length_m:
            used = summary["total_distance_m"]
            _fail(summary, f"needed {used:.1f} m of a {procedure.length_m:g} m straight")
    if not summary["all_locked"]:
        free = [code for code, t in locks.items() if t is None]
        _fail(summary, f"not every wheel locked ({', '.join(free)} did not)")
    if out_dir is not None:
        radius = _loaded_radius_m(vehicle)
        wheel_speeds = {code: spin * radius for code, spin in spins.items()}
        files.append(
            plots.brake_plot(
                lock_time,
                car_speed,
                wheel_speeds,
                locks,
                _event_dir(out_dir, "brake") / "wheel_speeds.png",
            )
        )
    return _finish("brake", summary, [run], out_dir, files)


def _ms(time_s: float | None) -> float | None:
    """A time rounded to 0.1 ms (drops the float noise of summed steps)."""
    return None if time_s is None else round(float(time_s), 4)


def _loaded_radius_m(vehicle) -> float:
    """Loaded tyre radius at design: the wheel centre height (car.md: 232.45 mm)."""
    return float(vehicle.front.hardpoints["wheel_center"].position[2])


# -- acceleration --------------------------------------------------------------------------


def run_acceleration(
    vehicle,
    procedure: AccelerationEvent | None = None,
    *,
    quick=False,
    backend=None,
    out_dir=None,
    progress: Progress = _quiet,
) -> EventReport:
    """Acceleration event: 75 m from a standing start with automatic up-shifts."""
    procedure = _chosen(procedure, AccelerationEvent, quick, vehicle)
    progress(f"acceleration: {procedure.length_m:g} m from rest")
    run = _drive(vehicle, procedure.event(vehicle), 25.0, backend)
    summary = _base_summary("acceleration", vehicle, quick, [run], procedure.road_friction)
    trace = run.trace
    elapsed = analysis.photocell_time_s(
        trace["time_s"], trace["distance_m"], procedure.photocell_m, procedure.length_m
    )
    summary["time_s"] = elapsed
    summary["photocells_m"] = [procedure.photocell_m, procedure.length_m]
    # the headline peak is of the 0.1 s moving average: the raw one is clutch judder
    smooth = analysis.moving_average(trace["time_s"], trace["ax_m_per_s2"], PEAK_WINDOW_S)
    summary["peak_long_acc_g"] = float(np.max(smooth) / G)
    summary["peak_long_acc_raw_g"] = float(np.max(trace["ax_m_per_s2"]) / G)
    summary["peak_window_s"] = PEAK_WINDOW_S
    summary["shift_times_s"] = [_ms(t) for t in run.driver.shift_times_s]
    summary["final_speed_kph"] = float(trace["speed_m_per_s"][-1] / KPH)
    pitch = _channel_at(run, ch.PITCH_DEG, trace["time_s"])
    summary["max_pitch_deg"] = None if pitch is None else float(np.max(np.abs(pitch)))
    if elapsed is None:
        _fail(summary, f"did not reach {procedure.length_m:g} m")
    files = []
    if out_dir is not None:
        files.append(
            plots.acceleration_plot(
                trace["time_s"],
                trace["distance_m"],
                trace["ax_m_per_s2"] / G,
                pitch,
                run.driver.shift_times_s,
                _event_dir(out_dir, "acceleration") / "acceleration.png",
            )
        )
    return _finish("acceleration", summary, [run], out_dir, files)


# -- skidpad -------------------------------------------------------------------------------


def run_skidpad(
    vehicle,
    procedure: Skidpad | None = None,
    *,
    quick=False,
    backend=None,
    out_dir=None,
    progress: Progress = _quiet,
    tuning=None,
) -> EventReport:
    """Skidpad: the highest stable entry speed, its first-circle time and steady figures."""
    procedure = _chosen(procedure, Skidpad, quick, vehicle)
    runs: list[RunOutput] = []

    def run_at(speed: float) -> SearchRun:
        event = procedure.event(vehicle, speed)
        end_time = procedure.end_distance_m / speed + 5.0
        run = _drive(vehicle, event, end_time, backend, tuning)
        runs.append(run)
        outcome = run.driver.outcome
        stable = bool(outcome and outcome.completed and not run.error)
        reason = run.error or (outcome.reason if outcome else "no outcome")
        if stable:
            stable, reason = _skidpad_tracking(run, procedure, vehicle, reason)
        return SearchRun(speed, stable, reason, run)

    def report(search_run: SearchRun) -> None:
        verdict = "stable" if search_run.stable else f"unstable ({search_run.reason})"
        progress(f"skidpad: {search_run.speed_m_per_s / KPH:.1f} km/h {verdict}")

    start = (
        procedure.search_start_kph * KPH if procedure.search_start_kph else _grip_guess(procedure)
    )
    outcome = limit_speed_search(
        run_at,
        start,
        procedure.search_step_kph * KPH,
        procedure.search_tolerance_kph * KPH,
        procedure.search_max_runs,
        on_run=report,
    )
    best = outcome.best
    summary = _base_summary("skidpad", vehicle, quick, runs, procedure.road_friction)
    summary["search"] = {
        "limit_speed_kph": None if best is None else best.speed_m_per_s / KPH,
        "lowest_unstable_kph": (
            None
            if outcome.lowest_unstable_m_per_s is None
            else outcome.lowest_unstable_m_per_s / KPH
        ),
        "runs": [
            {"entry_speed_kph": r.speed_m_per_s / KPH, "stable": r.stable, "reason": r.reason}
            for r in outcome.runs
        ],
        "reason": outcome.reason,
    }
    files: list[Path] = []
    if best is None:
        summary.update(passed=False, reason=f"limit search: {outcome.reason}")
        summary.update(
            dict.fromkeys(
                ("circle_time_s", "speed_kph", "lat_acc_g", "roll_deg", "max_steering_wheel_deg"),
                None,
            )
        )
        return _finish("skidpad", summary, runs, out_dir, files)
    summary.update(passed=True, reason=f"limit search {outcome.reason}")
    summary.update(_skidpad_figures(best.result, procedure))
    if summary["circle_time_s"] is None:
        _fail(summary, "the first circle was not completed")
    if out_dir is not None:
        files.append(_skidpad_plot(best.result, procedure, _event_dir(out_dir, "skidpad")))
    return _finish("skidpad", summary, runs, out_dir, files, result_run=best.result)


def _skidpad_tracking(run: RunOutput, procedure: Skidpad, vehicle, reason: str):
    """Whether a completed run kept tracking the line: no steering oscillation in circle 1,
    and nowhere the steering wound to (nearly) full lock (terminal understeer, typically
    after the change of circle: the line is lost)."""
    figures = _skidpad_figures(run, procedure)
    wobble = figures["steering_wheel_std_deg"]
    if not wobble <= procedure.max_steering_std_deg:
        limit = procedure.max_steering_std_deg
        return False, (f"oscillating: steering-wheel std {wobble:.1f} deg over the steady part "
                       f"of circle 1 (limit {limit:g} deg)")  # fmt: skip
    lock = math.degrees(vehicle.steering.steering_wheel_limit_rad)
    steer = float(np.degrees(np.max(np.abs(run.trace["steering_wheel_rad"]))))  # whole run
    if steer >= procedure.max_steering_fraction * lock:
        return False, f"understeer: steering wheel at {steer:.0f} deg of {lock:.0f} deg lock"
    return True, reason


def _grip_guess(procedure: Skidpad) -> float:
    """First guess of the limit: 1.8 g of lateral acceleration on the driving line (a
    Formula SAE car on slicks), scaled by the road friction."""
    return math.sqrt(1.8 * G * procedure.road_friction * procedure.radius_m)


def _first_circle_mask(trace, procedure: Skidpad, start: float, end: float):
    s = trace["path_s_m"]
    begin = procedure.straight_m
    return (s > begin + start * procedure.circle_length_m) & (
        s < begin + end * procedure.circle_length_m
    )


def _skidpad_figures(run: RunOutput, procedure: Skidpad) -> dict:
    trace = run.trace
    circle, circle_start = analysis.skidpad_circle_time_s(
        trace["time_s"], trace["x_m"], procedure.timing_line_x_m
    )
    steady = _first_circle_mask(trace, procedure, 0.4, 0.95)
    whole = _first_circle_mask(trace, procedure, 0.0, 1.0)
    speed = trace["speed_m_per_s"][steady]
    lat = -trace["ay_m_per_s2"][steady]  # right-hand first circle: a_y < 0
    figures = {
        "circle_time_s": circle,
        "circle_start_time_s": circle_start,
        "entry_speed_kph": float(trace["speed_m_per_s"][0] / KPH),
        "speed_kph": float(np.mean(speed) / KPH),
        "lat_acc_g": float(np.mean(lat) / G),
        "v2_over_r_g": float(np.mean(speed**2) / procedure.radius_m / G),
        "max_steering_wheel_deg": float(
            np.degrees(np.max(np.abs(trace["steering_wheel_rad"][whole])))
        ),
        "steady_steering_wheel_deg": float(
            np.degrees(np.mean(trace["steering_wheel_rad"][steady]))
        ),
        "steering_wheel_std_deg": float(np.degrees(np.std(trace["steering_wheel_rad"][steady]))),
        "max_path_offset_m": float(np.max(np.abs(trace["path_offset_m"]))),
        "side_slip_deg": float(np.degrees(np.mean(trace["side_slip_rad"][steady]))),
        "radius_m": procedure.radius_m,
    }
    time_steady = trace["time_s"][steady]
    roll = _channel_at(run, ch.ROLL_DEG, time_steady)
    figures["roll_deg"] = None if roll is None else float(np.mean(roll))
    camber = _channels_at(run, ch.CAMBER_DEG, time_steady)
    figures["camber_deg"] = (
        None if camber is None else {k: float(np.mean(v)) for k, v in camber.items()}
    )
    arb = _channels_at(run, ch.ARB_TORQUE, time_steady)
    figures["arb_torque_nm"] = (
        None if arb is None else {k: float(np.mean(v)) for k, v in arb.items()}
    )
    return figures


def _skidpad_plot(run: RunOutput, procedure: Skidpad, folder: Path) -> Path:
    trace = run.trace
    time_s = trace["time_s"]
    series = {
        "speed [km/h]": trace["speed_m_per_s"] / KPH,
        "lat. acc. [g]": trace["ay_m_per_s2"] / G,
        "steering wheel [deg]": np.degrees(trace["steering_wheel_rad"]),
    }
    roll = _channel_at(run, ch.ROLL_DEG, time_s)
    if roll is not None:
        series["roll [deg]"] = roll
    camber = _channels_at(run, ch.CAMBER_DEG, time_s)
    if camber is not None:
        series["camber [deg]"] = camber
    path = procedure.path()
    return plots.skidpad_plot(
        trace["distance_m"],
        series,
        folder / "skidpad.png",
        path_xy=(path.x_m, path.y_m),
        car_xy=(trace["x_m"], trace["y_m"]),
    )


# -- Ackermann and step steer ------------------------------------------------------------


def run_ackermann(
    vehicle,
    procedure: AckermannTest | None = None,
    *,
    quick=False,
    backend=None,
    out_dir=None,
    progress: Progress = _quiet,
) -> EventReport:
    """Steering ratio: tau_s = (l / R) / steering-wheel angle on a large circle, slowly."""
    procedure = _chosen(procedure, AckermannTest, quick, vehicle)
    progress(f"ackermann: R = {procedure.radius_m:g} m at {procedure.speed_kph:g} km/h")
    run = _drive(vehicle, procedure.event(vehicle), procedure.max_time_s + 1.0, backend)
    summary = _base_summary("ackermann", vehicle, quick, [run], procedure.road_friction)
    trace = run.trace
    end = trace["time_s"][-1]
    window = procedure.steady_window_s
    wheel = analysis.steady_mean(trace["time_s"], trace["steering_wheel_rad"], end, window)
    yaw_rate = analysis.steady_mean(trace["time_s"], trace["yaw_rate_rad_per_s"], end, window)
    speed = analysis.steady_mean(trace["time_s"], trace["speed_m_per_s"], end, window)
    kinematic = vehicle.wheelbase_m / procedure.radius_m  # methods.md: delta_p = l / R
    summary["steering_wheel_deg"] = math.degrees(wheel)
    summary["kinematic_steer_deg"] = math.degrees(kinematic)
    summary["tau_s"] = kinematic / wheel if abs(wheel) > 1e-9 else None
    # the car's own curvature r / v as a check of the tracking
    summary["radius_from_yaw_rate_m"] = speed / yaw_rate if abs(yaw_rate) > 1e-9 else None
    steer = _front_steer_deg(run, trace["time_s"])
    if steer is not None:
        road_wheel = analysis.steady_mean(trace["time_s"], steer, end, window)
        summary["road_wheel_deg"] = road_wheel
        summary["tau_s_measured"] = math.radians(road_wheel) / wheel
    summary["max_path_offset_m"] = float(np.max(np.abs(trace["path_offset_m"])))
    summary["speed_kph"] = speed / KPH
    files = []
    if out_dir is not None:
        files.append(
            plots.time_plot(
                trace["time_s"],
                {
                    "steering wheel [deg]": np.degrees(trace["steering_wheel_rad"]),
                    "path offset [m]": trace["path_offset_m"],
                    "speed [km/h]": trace["speed_m_per_s"] / KPH,
                },
                _event_dir(out_dir, "ackermann") / "ackermann.png",
                "Ackermann steering-ratio test",
            )
        )
    return _finish("ackermann", summary, [run], out_dir, files)


def run_step_steer(
    vehicle,
    procedure: StepSteerSeries | None = None,
    *,
    quick=False,
    backend=None,
    out_dir=None,
    progress: Progress = _quiet,
    tau_s: float | None = None,
) -> EventReport:
    """Step-steer series at constant speed: steady states and the understeer gradient.

    The front steer angle of each steady state is the mean of the front road-wheel angle
    channels where the model gives them, else ``tau_s`` x steering-wheel angle (``tau_s``
    from the Ackermann test, or the geometric estimate when None).
    """
    from fsae_mbs.drivers import steering_ratio_estimate

    procedure = _chosen(procedure, StepSteerSeries, quick, vehicle)
    progress(
        f"step-steer: {procedure.steps} x {procedure.step_deg:g} deg "
        f"at {procedure.speed_kph:g} km/h"
    )
    run = _drive(
        vehicle,
        procedure.event(vehicle),
        procedure.lead_in_s + procedure.steps * procedure.max_time_s + 1.0,
        backend,
    )
    summary = _base_summary("step-steer", vehicle, quick, [run], procedure.road_friction)
    trace = run.trace
    time_s = trace["time_s"]
    front_steer = _front_steer_deg(run, time_s)
    if front_steer is not None:
        road_wheel = np.radians(front_steer)
        source = "front road-wheel angle channels"
    else:
        tau_s = tau_s or steering_ratio_estimate(vehicle)
        road_wheel = tau_s * trace["steering_wheel_rad"]
        source = f"tau_s = {tau_s:.4f} x steering-wheel angle"
    points = []
    for record in run.driver.log:
        if not record.name.startswith("step") or record.end_time_s is None:
            continue
        spread = analysis.steady_spread(
            time_s, trace["yaw_rate_rad_per_s"], record.end_time_s, procedure.steady_window_s
        )
        if math.degrees(spread) > procedure.steady_tolerance_deg_per_s:
            continue  # ended on its time limit or by an abort, not in a steady state
        points.append(_steady_point(trace, road_wheel, record.end_time_s, procedure))
    summary["steer_source"] = source
    summary["points"] = [_point_summary(p) for p in points]
    keys = ("k_us_rad_per_g", "slope_rad_per_g", "intercept_rad", "beta_gradient_deg_per_g",
            "linear_limit_g")  # fmt: skip
    summary.update(dict.fromkeys(keys))
    fit = None
    if len(points) >= 2:
        fit = analysis.understeer_gradient(points, vehicle.wheelbase_m)
        summary.update({key: fit[key] for key in keys})
        summary["linear_points"] = fit["linear_points"]
        summary["fit_speed_kph"] = fit["speed_m_per_s"] / KPH
        summary["tau_s"] = float(np.mean([p.steer_rad / p.steering_wheel_rad for p in points]))
    else:
        _fail(summary, f"only {len(points)} steady state(s): no gradient")
        summary["tau_s"] = None
    if len(points) < procedure.steps and summary["passed"]:
        summary["reason"] = f"{len(points)} of {procedure.steps} steps steady"
    if run.driver.outcome is None or not run.driver.outcome.completed:
        summary["passed"] = len(points) >= 2  # the series ends at the limit: still a result
        summary["reason"] = f"stopped after {len(points)} steady steps: {summary['reason']}"
    files = []
    if out_dir is not None and points:
        slope = None if fit is None else math.degrees(fit["slope_rad_per_g"])
        files.append(
            plots.step_steer_plot(
                [p["lat_acc_g"] for p in summary["points"]],
                [p["steer_deg"] for p in summary["points"]],
                [p["side_slip_deg"] for p in summary["points"]],
                slope,
                _event_dir(out_dir, "step-steer") / "steer_vs_lateral_acceleration.png",
                fit_intercept_deg=0.0 if fit is None else math.degrees(fit["intercept_rad"]),
            )
        )
    return _finish("step-steer", summary, [run], out_dir, files)


def _steady_point(trace, road_wheel, end_time_s: float, procedure) -> analysis.SteadyPoint:
    """Means over the steady window that closes a step."""

    def mean(values):
        return analysis.steady_mean(trace["time_s"], values, end_time_s, procedure.steady_window_s)

    return analysis.SteadyPoint(
        steering_wheel_rad=mean(trace["steering_wheel_rad"]),
        steer_rad=mean(road_wheel),
        lat_acc_m_per_s2=mean(trace["ay_m_per_s2"]),
        side_slip_rad=mean(trace["side_slip_rad"]),
        speed_m_per_s=mean(trace["speed_m_per_s"]),
        yaw_rate_rad_per_s=mean(trace["yaw_rate_rad_per_s"]),
    )


def _point_summary(point: analysis.SteadyPoint) -> dict:
    return {
        "steering_wheel_deg": math.degrees(point.steering_wheel_rad),
        "steer_deg": math.degrees(point.steer_rad),
        "lat_acc_g": point.lat_acc_m_per_s2 / G,
        "side_slip_deg": math.degrees(point.side_slip_rad),
        "speed_kph": point.speed_m_per_s / KPH,
        "yaw_rate_deg_per_s": math.degrees(point.yaw_rate_rad_per_s),
    }


# -- output ---------------------------------------------------------------------------------


def _event_dir(out_dir, name: str) -> Path:
    folder = Path(out_dir) / name
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def _finish(
    name, summary, runs, out_dir, files, result_run: RunOutput | None = None
) -> EventReport:
    run = result_run or (runs[-1] if runs else None)
    errors = [r.error for r in runs if r.error]
    if errors:
        summary["model_errors"] = errors
    if out_dir is not None:
        folder = _event_dir(out_dir, name)
        if run is not None:
            files += _write_channels(run, folder)
        summary_file = folder / "summary.json"
        summary_file.write_text(json_text(summary))
        files.append(summary_file)
        summary["files"] = [str(f) for f in files]
    return EventReport(name, summary, files, runs)


def _write_channels(run: RunOutput, folder: Path) -> list[Path]:
    """The driver trace (CSV) and the model's result (its own format, else CSV)."""
    written = []
    trace = run.trace
    file = folder / "driver_trace.csv"
    np.savetxt(
        file,
        np.column_stack(list(trace.values())),
        delimiter=",",
        header=",".join(trace),
        comments="",
    )
    written.append(file)
    if run.result is not None and hasattr(run.result, "save"):
        written.append(Path(run.result.save(folder / "result.csv")))
    elif run.channels:
        file = folder / "result.csv"
        names = list(run.channels)
        np.savetxt(
            file,
            np.column_stack([run.channels[n] for n in names]),
            delimiter=",",
            header=",".join(names),
            comments="",
        )
        written.append(file)
    return written


RUNNERS = {
    "tilt": run_tilt,
    "brake": run_brake,
    "acceleration": run_acceleration,
    "skidpad": run_skidpad,
    "ackermann": run_ackermann,
    "step-steer": run_step_steer,
}
#: Order of ``fsae-mbs events``: the Ackermann test gives tau_s to the step-steer series.
EVENT_ORDER = ("tilt", "brake", "acceleration", "ackermann", "skidpad", "step-steer")


def run_event(name: str, vehicle, **options) -> EventReport:
    """Run one event by its CLI name (see :data:`RUNNERS`)."""
    if name not in RUNNERS:
        from fsae_mbs.errors import InputError

        raise InputError(f"unknown event (known: {', '.join(RUNNERS)})", key=name)
    return RUNNERS[name](vehicle, **options)


def run_all(
    vehicle,
    *,
    quick=False,
    backend: Backend | None = None,
    out_dir=None,
    progress: Progress = _quiet,
) -> dict[str, EventReport]:
    """Every event in :data:`EVENT_ORDER`; an event that fails to run is reported, not raised."""
    reports: dict[str, EventReport] = {}
    for name in EVENT_ORDER:
        options = dict(quick=quick, backend=backend, out_dir=out_dir, progress=progress)
        if name == "step-steer" and "ackermann" in reports:
            options["tau_s"] = reports["ackermann"].summary.get("tau_s")
        started = time.perf_counter()
        progress(f"[{len(reports) + 1}/{len(EVENT_ORDER)}] {name} ...")
        reports[name] = run_event(name, vehicle, **options)
        summary = reports[name].summary
        progress(
            f"[{len(reports)}/{len(EVENT_ORDER)}] {name}: "
            f"{'passed' if summary['passed'] else 'NOT passed'} "
            f"({time.perf_counter() - started:.0f} s wall)"
        )
    return reports
