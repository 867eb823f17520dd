"""Skidpad (docs/procedures.md, Skidpad): the highest stable entry speed on the figure of
eight, its first-circle time and the steady figures of circle 1.

A limit-speed search (:mod:`fsae_mbs.events.search`) runs the event at several entry
speeds; a run is stable when it completes and keeps tracking the line, and its stability
margin is how far it stayed from the nearest tracking limit. The limit is the margin's
zero, to 0.05 km/h; the figures are taken at it, linear in entry speed through the two
highest stable runs. Passes when a stable speed is found and its first circle completed.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import (
    Constant,
    EndCondition,
    Event,
    LeftPathAbort,
    Machine,
    MiniEvent,
    Road,
    Segment,
    SpinAbort,
    SteeringLockAbort,
    WheelLiftAbort,
)
from fsae_mbs.drivers import Path as DrivingLine
from fsae_mbs.events import analysis, plots
from fsae_mbs.events import channels as ch
from fsae_mbs.events.backend import RunOutput
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, select_gear
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.events.search import BISECTION, MARGIN, SearchRun, at_limit, limit_speed_search
from fsae_mbs.result import Outcome, Status
from fsae_mbs.units import KPH, G


@dataclass(frozen=True)
class Skidpad:
    """Figure of eight (FSAE rules geometry) with straights before and after.

    The driving line runs along the middle of the lane: radius = inner diameter / 2 + lane
    width / 2. From the start the car drives ``straight_m``, ``laps_per_circle`` laps of
    the right circle (clockwise), as many of the left one, and ``straight_m`` out.
    """

    inner_diameter_m: float = 15.25
    lane_width_m: float = 3.0
    centre_distance_m: float = 18.25
    straight_m: float = 50.0
    laps_per_circle: int = 1
    end_distance_m: float = 210.0  #: beyond the start
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None  #: None: the lowest gear that keeps the engine below its shift speed
    max_offset_m: float | None = None  #: loss of tracking; None: half the lane width
    #: loss of tracking too: steering-wheel spread (std) over the steady part of circle 1
    max_steering_std_deg: float = 5.0
    #: loss of tracking: the steering wound past this fraction of full lock anywhere
    max_steering_fraction: float = 0.95
    #: roll-over: a wheel off the ground this long
    max_lift_s: float = 0.3
    # limit-speed search
    search_start_kph: float | None = None  #: None: a friction-circle estimate
    search_step_kph: float = 4.0
    search_resolution_kph: float = 0.05  #: the limit to this (docs/procedures.md, Skidpad)
    search_max_runs: int = 12

    def quick(self) -> Skidpad:
        return dataclasses.replace(
            self, straight_m=15.0, end_distance_m=15.0 + 2.0 * math.pi * self.radius_m + 10.0,
            search_step_kph=4.0, search_max_runs=8,
        )  # fmt: skip

    @property
    def radius_m(self) -> float:
        """Radius of the driving line, m."""
        return 0.5 * self.inner_diameter_m + 0.5 * self.lane_width_m

    @property
    def circle_length_m(self) -> float:
        return 2.0 * math.pi * self.radius_m

    def path(self) -> DrivingLine:
        """The driving line: straight, right circle(s), left circle(s), straight."""
        turn = 2.0 * math.pi * self.laps_per_circle
        segments = [
            Segment.straight(self.straight_m),
            Segment.arc(-self.radius_m, turn),
            Segment.arc(self.radius_m, turn),
            Segment.straight(self.straight_m),
        ]
        return DrivingLine.from_segments(segments, name="skidpad")

    @property
    def timing_line_x_m(self) -> float:
        """x of the timing line (through the circles' common tangent point), m."""
        return self.straight_m

    def event(self, vehicle, entry_speed_m_per_s: float) -> Event:
        gear = self.gear or select_gear(vehicle.powertrain, entry_speed_m_per_s)
        drive = MiniEvent(
            "skidpad",
            (EndCondition("distance_m", ">", self.end_distance_m),),
            steering=Machine(),
            throttle=Machine(entry_speed_m_per_s),
            brake=Machine(entry_speed_m_per_s),
            clutch=Constant(0.0),
            gear=Constant(gear),
            max_duration_s=self.end_distance_m / max(entry_speed_m_per_s, 1.0) * 3.0 + 5.0,
        )
        offset = self.max_offset_m if self.max_offset_m is not None else 0.5 * self.lane_width_m
        # full lock, deg (120, not the 119.99999999999999 of its radians)
        lock = round(math.degrees(vehicle.steering.steering_wheel_limit_rad), 9)
        aborts = (
            SpinAbort(), LeftPathAbort(offset), WheelLiftAbort(hold_s=self.max_lift_s),
            SteeringLockAbort(self.max_steering_fraction * lock, lock),  # ends such a run early
        )  # fmt: skip
        return Event(
            "skidpad", (drive,), aborts=aborts, path=self.path(),
            initial_speed_m_per_s=entry_speed_m_per_s, initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"skidpad at {entry_speed_m_per_s / KPH:.1f} km/h entry",
        )  # fmt: skip


def search_limit(run: EventRun) -> None:
    """The drives of the limit-speed search, one per entry speed; the search is
    ``run.found`` and its highest stable run's channels the ones kept."""
    procedure, vehicle = run.procedure, run.vehicle
    tuning = run.options["tuning"]

    def run_at(speed: float) -> SearchRun:
        event = procedure.event(vehicle, speed)
        end_time = procedure.end_distance_m / speed + 5.0
        output = run.drive(event, end_time, tuning)
        outcome = output.driver.outcome
        stable = bool(outcome and outcome.completed and not output.error)
        reason = output.error or (outcome.reason if outcome else "no outcome")
        if not stable:  # an abort ended it at a limit: what it would have reached is unknown
            return SearchRun(speed, stable, reason, output)
        stable, reason = _tracking(output, procedure, vehicle, reason)
        margins = stability_margins(output, procedure, event, vehicle)
        return SearchRun(speed, stable, reason, output, margins)

    def report(search_run: SearchRun) -> None:
        verdict = "stable" if search_run.stable else f"unstable ({search_run.reason})"
        if search_run.margins:
            verdict += f", margin {search_run.margin:.3f} ({search_run.criterion})"
        run.progress(f"skidpad: {search_run.speed_m_per_s / KPH:.2f} km/h {verdict}")

    start = (
        procedure.search_start_kph * KPH if procedure.search_start_kph else _grip_guess(procedure)
    )
    run.found = limit_speed_search(
        run_at,
        start,
        procedure.search_step_kph * KPH,
        procedure.search_resolution_kph * KPH,
        procedure.search_max_runs,
        on_run=report,
    )
    if run.found.best is not None:
        run.kept = run.found.best.result


#: The headline figures, None without a stable speed.
HEADLINE_KEYS = ("circle_time_s", "speed_kph", "lat_acc_g", "roll_deg", "max_steering_wheel_deg")


def figures(run: EventRun) -> dict:
    """The search and the figures at its limit (the headline ones None without a stable
    run): linear in entry speed through the two highest stable runs when the limit lies
    above the highest (by at most the resolution), else that run's; ``figures_at`` says
    which. The channels and the plot are the highest stable run's."""
    search = run.found
    values = {"search": _search_summary(search, run.procedure)}
    taken, speeds = at_limit(search, lambda r: _figures(r.result, run.procedure))
    if taken is None:
        return {**values, **dict.fromkeys(HEADLINE_KEYS)}
    return {**values, **taken, "figures_at": _figures_at(search, speeds)}


def _figures_at(search, speeds: tuple[float, ...]) -> str:
    """How the figures were taken, in words."""
    limit = search.limit_speed_m_per_s / KPH
    if len(speeds) == 1:
        return f"the run at {speeds[0] / KPH:.3f} km/h, the highest stable (limit {limit:.3f} km/h)"
    low, high = (speed / KPH for speed in speeds)
    return (
        f"the limit {limit:.3f} km/h: linear in entry speed through the stable runs at "
        f"{low:.3f} and {high:.3f} km/h ({limit - high:.3f} km/h beyond the higher)"
    )


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Passed with a stable speed whose first circle completed; without one failed, or
    error when every run was a model error (the search could not be done)."""
    search, runs = run.found, run.outputs
    if search.best is None:
        failed = Status.ERROR if runs and all(r.error for r in runs) else Status.FAILED
        return Verdict(failed, f"limit search: {search.reason}")
    verdict = Verdict(Status.PASSED, f"limit search {search.reason}")
    if summary["circle_time_s"] is None:
        verdict.fail("the first circle was not completed")
    return verdict


def _search_summary(search, procedure: Skidpad) -> dict:
    def kph(speed):
        return None if speed is None else speed / KPH

    best = search.best
    return {
        "limit_speed_kph": kph(search.limit_speed_m_per_s if best else None),
        "limit_speed_resolution_kph": kph(search.resolution_m_per_s if best else None),
        "resolution_target_kph": procedure.search_resolution_kph,
        "method": _method(search),
        "highest_stable_kph": kph(best.speed_m_per_s if best else None),
        "lowest_unstable_kph": kph(search.lowest_unstable_m_per_s),
        "runs": [_run_row(r, procedure) for r in search.runs],
        "reason": search.reason,
    }


def _method(search) -> str:
    """How the search found its limit, in words."""
    if search.method == MARGIN:
        fitted = search.fitted
        speeds = " and ".join(f"{run.speed_m_per_s / KPH:.3f}" for run in fitted)
        if not fitted[-1].stable:
            how = "linear between the highest stable and the lowest unstable run"
        else:
            shape = "linear" if len(fitted) == 2 else "parabolic"
            how = f"{shape} beyond the highest stable runs"
        return f"zero of the {search.criterion} margin, {how} ({speeds} km/h)"
    if search.method == BISECTION:
        return "highest stable run of a bracket no wider than the resolution (bisection)"
    return search.method


def _run_row(run: SearchRun, procedure: Skidpad) -> dict:
    """One run of the search: its entry speed, verdict, reason, margin and (when it
    completed) its first circle's time."""
    circle = None
    if run.margin is not None:
        trace = run.result.trace
        line = procedure.timing_line_x_m
        circle = analysis.skidpad_circle_time_s(trace["time_s"], trace["x_m"], line)[0]
    return {
        "entry_speed_kph": run.speed_m_per_s / KPH,
        "stable": run.stable,
        "reason": run.reason,
        "margin": run.margin,
        "margin_criterion": run.criterion,
        "circle_time_s": circle,
    }


def stability_margins(output: RunOutput, procedure: Skidpad, event, vehicle) -> dict:
    """Each tracking criterion's margin in a completed run: the fraction of its limit left
    unused by the steering wheel's largest angle against 95 % of lock, its spread over
    circle 1's steady part against the spread allowed, the largest path offset against
    the lane's and the largest side-slip against the spin abort's; dimensionless, > 0
    while the criterion holds, continuous in the speed and the set-up. Wheel lift has
    none (its criterion is a duration)."""
    trace = output.trace
    lock = procedure.max_steering_fraction * math.degrees(vehicle.steering.steering_wheel_limit_rad)
    offset = next(a.max_offset_m for a in event.aborts if isinstance(a, LeftPathAbort))
    slip = next(a.max_side_slip_deg for a in event.aborts if isinstance(a, SpinAbort))
    steady = _first_circle_mask(trace, procedure, 0.4, 0.95)
    used = {
        "steering lock": largest_steering_deg(trace, procedure.end_distance_m) / lock,
        "lane": np.max(np.abs(trace["path_offset_m"])) / offset,
        "spin": np.degrees(np.max(np.abs(trace["side_slip_rad"]))) / slip,
    }
    if np.any(steady):
        wobble = np.degrees(np.std(trace["steering_wheel_rad"][steady]))
        used["steering oscillation"] = wobble / procedure.max_steering_std_deg
    return {criterion: float(1.0 - share) for criterion, share in used.items()}


def _tracking(output: RunOutput, procedure: Skidpad, vehicle, reason: str):
    """Whether a completed run kept tracking the line: no steering oscillation in circle 1,
    and nowhere the steering wound to (nearly) full lock (terminal understeer, typically
    after the change of circle: the line is lost)."""
    figures = _figures(output, procedure)
    wobble = figures["steering_wheel_std_deg"]
    if not wobble <= procedure.max_steering_std_deg:
        limit = procedure.max_steering_std_deg
        return False, (f"oscillating: steering-wheel std {wobble:.1f} deg over the steady part "
                       f"of circle 1 (limit {limit:g} deg)")  # fmt: skip
    # the steering-lock abort ends a run whose applied steering winds that far; this
    # catches the driver's last outputs, which no step applied
    lock = math.degrees(vehicle.steering.steering_wheel_limit_rad)
    steer = largest_steering_deg(output.trace, procedure.end_distance_m)
    if steer >= procedure.max_steering_fraction * lock:
        return False, f"understeer: steering wheel at {steer:.0f} deg of {lock:.0f} deg lock"
    return True, reason


def largest_steering_deg(trace, end_distance_m: float) -> float:
    """The steering wheel's largest angle in a run, deg: over the driver's outputs, and at
    the end distance, where the output is carried on at its rate over the last step.

    The outputs are held a driver step each; a run that ends while the steering still
    winds on (the quick skidpad's, 10 m into circle 2) would otherwise give the angle of
    the last whole step, which jumps by one step's winding (about 1 deg) whenever the
    number of steps to the end changes with the speed."""
    steer = np.degrees(trace["steering_wheel_rad"])
    distance, time = trace["distance_m"], trace["time_s"]
    before = int(np.searchsorted(distance, end_distance_m, side="right"))  # samples <= end
    largest = float(np.max(np.abs(steer[: max(before, 1)])))
    if 2 <= before < distance.size:  # the run crossed the end distance
        last, previous = before - 1, before - 2
        crossed = np.interp(end_distance_m, distance[last : last + 2], time[last : last + 2])
        rate = (steer[last] - steer[previous]) / (time[last] - time[previous])
        largest = max(largest, abs(steer[last] + rate * (crossed - time[last])))
    return largest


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


def _figures(output: RunOutput, procedure: Skidpad) -> dict:
    trace = output.trace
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
    model = output.channels
    roll = ch.channel_at(model, ch.ROLL_DEG, time_steady)
    figures["roll_deg"] = None if roll is None else float(np.mean(roll))
    camber = ch.channels_at(model, ch.CAMBER_DEG, time_steady)
    figures["camber_deg"] = (
        None if camber is None else {k: float(np.mean(v)) for k, v in camber.items()}
    )
    arb = ch.channels_at(model, ch.ARB_TORQUE, time_steady)
    figures["arb_torque_nm"] = (
        None if arb is None else {k: float(np.mean(v)) for k, v in arb.items()}
    )
    return figures


def key_figures(summary: dict) -> str:
    """The skidpad's line of the events table."""
    return (
        f"{number(summary.get('circle_time_s'), '{:.3f}')} s, "
        f"{number(summary.get('speed_kph'), '{:.1f}')} km/h, "
        f"{number(summary.get('lat_acc_g'), '{:.2f}')} g, "
        f"roll {number(summary.get('roll_deg'), '{:.2f}')} deg"
    )


def write_plots(outcome: Outcome, folder: Path, procedure: Skidpad) -> list[Path]:
    """``skidpad.png``: the highest stable run against distance, and its track (none
    without a stable speed)."""
    trace = outcome.channels.get("driver_trace")
    search = outcome.summary["search"]
    if trace is None or search["limit_speed_kph"] is None:
        return []
    model = outcome.channels.get("result")
    time_s = trace["time_s"]
    series = {
        "speed [km/h]": trace["speed_m_per_s"] / KPH,
        "lat. acc. [g]": trace["ay_m_per_s2"] / G,
        "steering wheel [deg]": np.degrees(trace["steering_wheel_rad"]),
    }
    roll = ch.channel_at(model, ch.ROLL_DEG, time_s)
    if roll is not None:
        series["roll [deg]"] = roll
    camber = ch.channels_at(model, ch.CAMBER_DEG, time_s)
    if camber is not None:
        series["camber [deg]"] = camber
    path = procedure.path()
    figure = skidpad_plot(
        trace["distance_m"], series, Path(folder) / "skidpad.png",
        path_xy=(path.x_m, path.y_m), car_xy=(trace["x_m"], trace["y_m"]),
        title=(f"Skidpad, {outcome.summary['vehicle']} / {outcome.summary['setup']}:\nthe run "
               f"at {search['highest_stable_kph']:.2f} km/h entry "
               f"(limit {search['limit_speed_kph']:.2f} km/h)"),
    )  # fmt: skip
    return [figure]


def skidpad_plot(distance_m, series: Mapping[str, np.ndarray | Mapping[str, np.ndarray]],
                 file: Path, path_xy=None, car_xy=None, title="Skidpad") -> Path:  # fmt: skip
    """Speed, lateral acceleration, roll, camber per tyre and steering-wheel angle against
    distance (one panel each); with the driving line and the car's track when given."""
    panels = list(series.items())
    extra = 1 if path_xy is not None else 0
    figure, axes = plots.new_figure(
        len(panels) + extra, height=2.2, title_lines=title.count("\n") + 1
    )
    for axis, (label, values) in zip(axes, panels, strict=False):
        if isinstance(values, Mapping):
            for code, value in values.items():
                axis.plot(distance_m, value, plots.CORNER_STYLE.get(code, "-"), label=code)
            axis.legend(ncol=4, fontsize=8)
        elif values is not None:
            axis.plot(distance_m, values, "C0-")
        axis.set(ylabel=label)
        axis.grid(True, alpha=0.3)
    axes[len(panels) - 1].set_xlabel("distance [m]")
    axes[0].set_title(title)
    if path_xy is not None:
        axis = axes[-1]
        axis.plot(*path_xy, "k--", lw=0.8, label="driving line")
        if car_xy is not None:
            axis.plot(*car_xy, "C0-", lw=1.0, label="car")
        axis.set(xlabel="x [m]", ylabel="y [m]", aspect="equal")
        axis.legend(fontsize=8)
    return plots.save_figure(figure, file)


EVENT = EventDefinition(
    name="skidpad",
    title="limit speed and circle time",
    procedure=Skidpad,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    plot_arguments=lambda run: {"procedure": run.procedure},
    suite="fsae",
    order=50,
    options=("tuning",),
    drive=search_limit,
)
