"""The understeer report's figures: each function takes the set-ups' runs (overlaid, one
colour per set-up) and returns ``(name, figure, caption)``; the caption says what a
reviewer needs without the text. Degrees, g and km/h at this edge; ISO 8855 signs (the
tests turn left: a_y and steer > 0).
"""

from __future__ import annotations

import math

import numpy as np

from fsae_mbs.events import steady_state_analysis as understeer
from fsae_mbs.figures import pyplot
from fsae_mbs.report.runs import measured_yaw_rate_gain
from fsae_mbs.units import KPH, G

WIDTH_IN = 10.0
MARKERS = "os^Dv<>"


def _colour(index: int) -> str:
    return f"C{index % 10}"


def _points(run, key: str) -> list[dict]:
    return run.outcomes[key].summary.get("points") or []


def _method(run, key: str) -> dict:
    return run.numbers["constant_radius" if key == "constant-radius" else "step_steer"]


def _panels(columns: int, height: float = 4.2):
    figure, axes = pyplot().subplots(1, columns, figsize=(WIDTH_IN, height), squeeze=False)
    for axis in axes[0]:
        axis.grid(True, alpha=0.3)
    return figure, axes[0]


def _legend(axis, **options) -> None:
    """A legend, where the panel has labelled lines (a model without a channel has none)."""
    if axis.get_legend_handles_labels()[0]:
        axis.legend(**options)


def _fit_line(axis, x_max: float, slope: float, intercept: float, colour: str, label=None):
    line = np.linspace(0.0, x_max, 20)
    axis.plot(line, intercept + slope * line, "-", color=colour, lw=1.2, label=label)


def steer_figure(runs) -> tuple:
    """Steer angle tau_s x SWA against a_y / g, both methods, Ackermann lines and fits."""
    figure, (circle, step) = _panels(2)
    for index, run in enumerate(runs):
        colour, tau_s, wheelbase = _colour(index), run.numbers["tau_s"], run.numbers["wheelbase_m"]
        for axis, key in ((circle, "constant-radius"), (step, "step-steer")):
            points, method = _points(run, key), _method(run, key)
            if not points:
                continue
            ay = understeer.column(points, "lat_acc_g")
            steer = tau_s * understeer.column(points, "steering_wheel_deg")
            axis.plot(
                ay,
                steer,
                MARKERS[index % 7],
                color=colour,
                ms=4,
                mfc="none",
                label=f"{run.label}: steady states",
            )
            if method["k_us_rad_per_g"] is None:
                continue
            fit = _steer_fit(points, method, tau_s)
            _fit_line(
                axis,
                method["linear_limit_g"],
                fit.value,
                fit.intercept,
                colour,
                f"{run.label}: linear fit",
            )
            axis.axvline(method["linear_limit_g"], color=colour, ls=":", lw=1.0)
        radius = run.numbers["constant_radius"].get("radius_m")
        if radius and index == 0:
            circle.axhline(
                math.degrees(wheelbase / radius),
                color="0.4",
                ls="--",
                label=f"Ackermann steer l/R ({radius:g} m)",
            )
        speed = run.numbers["step_steer"].get("speed_kph")
        if speed and index == 0:
            line = np.linspace(0.0, step.get_xlim()[1] if step.lines else 1.0, 20)
            ackermann = np.degrees(wheelbase * line * G / (speed * KPH) ** 2)
            step.plot(
                line,
                ackermann,
                "--",
                color="0.4",
                label=f"Ackermann steer l a_y/v^2 ({speed:.0f} km/h)",
            )
    circle.set(
        title="Constant radius, speed rising (ISO 4138)",
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="steer angle tau_s x steering-wheel angle [deg]",
    )
    step.set(
        title="Step-steer series at constant speed",
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="steer angle tau_s x steering-wheel angle [deg]",
    )
    for axis in (circle, step):
        _legend(axis, fontsize=7, loc="upper left")
    figure.tight_layout()
    caption = (
        "Steer angle (steering-wheel angle x the steering ratio tau_s of the Ackermann test) "
        "against lateral acceleration. Left: constant-radius test, where the Ackermann steer "
        "l/R (dashed) is constant and the slope is K_us. Right: step-steer series at constant "
        "speed, where the Ackermann line l a_y/v^2 rises and K_us is the slope above it. "
        "Solid: least-squares fit over the linear range; dotted vertical: the linear limit, "
        "the highest a_y before the curve leaves the fit."
    )
    return "steer_vs_lateral_acceleration", figure, caption


def _steer_fit(points, method: dict, tau_s: float):
    """The line of the steer angle (deg) over the method's linear range."""
    ay = understeer.column(points, "lat_acc_g")
    steer = tau_s * understeer.column(points, "steering_wheel_deg")
    inside = ay <= method["linear_limit_g"] + 1e-12
    return understeer.fit_slope(ay[inside], steer[inside])


def understeer_angle_figure(runs) -> tuple:
    """The understeer angle delta - l r / v against a_y / g: its slope is K_us, both methods."""
    figure, (axis,) = _panels(1, height=4.2)
    inside = []  # the understeer angles of the linear ranges, deg (the axis shows them)
    for index, run in enumerate(runs):
        colour, tau_s, wheelbase = _colour(index), run.numbers["tau_s"], run.numbers["wheelbase_m"]
        for key, style, marker in (("constant-radius", "-", "o"), ("step-steer", "--", "s")):
            points, method = _points(run, key), _method(run, key)
            if not points:
                continue
            ay = understeer.column(points, "lat_acc_g")
            angle = np.degrees(understeer.understeer_angle_rad(points, wheelbase, tau_s))
            axis.plot(
                ay, angle, marker, color=colour, ms=4 if key == "step-steer" else 3, mfc="none"
            )
            fit = method.get("k_us_fit")
            if method.get("linear_limit_g") is not None:
                inside += list(angle[ay <= method["linear_limit_g"] + 1e-12])
            if fit:
                line = np.linspace(0.0, method["linear_limit_g"], 20)
                label = (
                    f"{run.label}, {key}: K_us {fit['value']:.4f} "
                    f"[{fit['low']:.4f}, {fit['high']:.4f}] rad/g"
                )
                axis.plot(
                    line,
                    np.degrees(fit["intercept"] + fit["value"] * line),
                    style,
                    color=colour,
                    lw=1.4,
                    label=label,
                )
    axis.axhline(0.0, color="0.4", lw=0.8)
    if inside:
        low, high = min(inside), max(inside)
        margin = max(0.5 * (high - low), 0.1)
        axis.set_ylim(low - margin, high + 2.0 * margin)
    axis.set(
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="understeer angle delta - l r/v [deg]",
        title="Understeer angle: K_us by both methods",
    )
    _legend(axis, fontsize=8, loc="upper left")
    figure.tight_layout()
    caption = (
        "Understeer angle, the steer angle less the kinematic steer l r/v of the curvature "
        "the car drives, against lateral acceleration: circles, the constant-radius test; "
        "squares, the step-steer series at 50 km/h. Lines: least-squares fits over each "
        "linear range, whose slopes are K_us (legend: value and 95 % interval, rad/g; > 0 "
        "understeer). Points past the line's end lie beyond the linear limit; the axis shows "
        "the linear ranges (points far beyond them are off the plot)."
    )
    return "understeer_angle", figure, caption


def steering_wheel_figure(runs) -> tuple:
    """Steering-wheel angle against a_y / g, both methods."""
    figure, (axis,) = _panels(1, height=4.0)
    for index, run in enumerate(runs):
        for key, style in (("constant-radius", "-"), ("step-steer", "--")):
            points = _points(run, key)
            if points:
                axis.plot(
                    understeer.column(points, "lat_acc_g"),
                    understeer.column(points, "steering_wheel_deg"),
                    style + MARKERS[index % 7],
                    color=_colour(index),
                    ms=3,
                    label=f"{run.label}: {key}",
                )
    axis.set(
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="steering-wheel angle [deg]",
        title="Steering-wheel angle",
    )
    _legend(axis, fontsize=8)
    figure.tight_layout()
    caption = (
        "Steering-wheel angle of the steady states against lateral acceleration: solid, the "
        "constant-radius test (15 m); dashed, the step-steer series (50 km/h). A rising "
        "curve on the constant radius means understeer; a flat one, neutral steer."
    )
    return "steering_wheel_vs_lateral_acceleration", figure, caption


def slip_and_roll_figure(runs) -> tuple:
    """Side-slip (both methods) and roll (constant radius) against a_y / g."""
    figure, (slip, roll) = _panels(2)
    for index, run in enumerate(runs):
        colour = _colour(index)
        for key, style in (("constant-radius", "-"), ("step-steer", "--")):
            points = _points(run, key)
            if points:
                slip.plot(
                    understeer.column(points, "lat_acc_g"),
                    understeer.column(points, "side_slip_deg"),
                    style,
                    color=colour,
                    label=f"{run.label}: {key}",
                )
        points = _points(run, "constant-radius")
        values = understeer.column(points, "roll_deg") if points else None
        if values is not None:
            gradient = run.numbers["constant_radius"]["roll_gradient_deg_per_g"]
            roll.plot(
                understeer.column(points, "lat_acc_g"),
                values,
                "-",
                color=colour,
                label=f"{run.label}: {gradient:.2f} deg/g",
            )
    slip.set(
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="side-slip angle beta [deg]",
        title="Side-slip at the centre of mass",
    )
    roll.set(
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="chassis roll [deg]",
        title="Roll (constant-radius test)",
    )
    for axis in (slip, roll):
        _legend(axis, fontsize=7)
    figure.tight_layout()
    caption = (
        "Left: side-slip angle beta = atan(v_y/v_x) at the centre of mass (ISO 8855, > 0 "
        "with the velocity to the left of the heading). On the constant radius beta falls "
        "with a_y (the rear tyres' slip grows); at constant speed it also carries the "
        "kinematic b/R, which grows with a_y. Right: chassis roll (> 0 right side down, "
        "outwards in this left turn) on the constant radius; the legend gives the roll "
        "gradient over the linear range."
    )
    return "side_slip_and_roll", figure, caption


def handling_diagram_figure(runs) -> tuple:
    """Front and rear axle slip angles against a_y / g (constant radius)."""
    figure, (axles, difference) = _panels(2)
    for index, run in enumerate(runs):
        points = _points(run, "constant-radius")
        slips = understeer.axle_slip_angles_deg(points) if points else None
        if slips is None:
            continue
        ay, colour = understeer.column(points, "lat_acc_g"), _colour(index)
        axles.plot(ay, slips["front"], "-", color=colour, label=f"{run.label}: front")
        axles.plot(ay, slips["rear"], "--", color=colour, label=f"{run.label}: rear")
        difference.plot(ay, slips["front"] - slips["rear"], "-", color=colour, label=run.label)
    axles.set(
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="axle slip angle [deg]",
        title="Axle slip angles (handling diagram)",
    )
    difference.set(
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="alpha_front - alpha_rear [deg]",
        title="Slip-angle difference",
    )
    for axis in (axles, difference):
        _legend(axis, fontsize=7)
    figure.tight_layout()
    caption = (
        "Handling diagram of the constant-radius test: the mean slip angle of each axle's "
        "two tyres (sign of the lateral force, so > 0 in this left turn) against lateral "
        "acceleration, and their difference. A difference rising with a_y is what the "
        "tyres on their loads add to K_us (its slope in rad/g is the 'tyres and load "
        "transfer' part of the budget when taken without camber sensitivity)."
    )
    return "handling_diagram", figure, caption


def yaw_rate_gain_figure(runs) -> tuple:
    """r / delta against speed: the formula with each method's K_us and the measured points."""
    figure, (axis,) = _panels(1, height=4.0)
    speed = np.linspace(1.0, 40.0, 200)
    for index, run in enumerate(runs):
        colour, wheelbase = _colour(index), run.numbers["wheelbase_m"]
        for name, style in (("constant_radius", "-"), ("step_steer", "--")):
            k_us = run.numbers[name]["k_us_rad_per_g"]
            if k_us is None:
                continue
            gain = understeer.yaw_rate_gain(speed, k_us, wheelbase)
            gain[gain < 0] = np.nan
            label = f"{run.label}: K_us {k_us:.4f} rad/g ({name.replace('_', ' ')})"
            axis.plot(speed / KPH, gain, style, color=colour, label=label)
            marked = run.numbers[name].get("speed") or {}
            if marked.get("speed_kph") and marked["speed_kph"] < 150 and name == "constant_radius":
                axis.axvline(marked["speed_kph"], color=colour, ls=":", lw=1.0)
        points = _points(run, "constant-radius")
        if points:
            limit = run.numbers["constant_radius"]["linear_limit_g"] or math.inf
            inside = [p for p in points if p["lat_acc_g"] <= limit]
            measured_speed, gain = measured_yaw_rate_gain(inside, run.numbers["tau_s"])
            axis.plot(
                measured_speed / KPH,
                gain,
                MARKERS[index % 7],
                color=colour,
                ms=3,
                mfc="none",
                label=f"{run.label}: constant-radius points",
            )
    axis.plot(
        speed / KPH,
        speed / runs[0].numbers["wheelbase_m"],
        ":",
        color="0.5",
        label="neutral steer v/l",
    )
    axis.set(
        xlabel="speed [km/h]",
        ylabel="yaw-rate gain r/delta [1/s]",
        xlim=(0, 150),
        ylim=(0, None),
        title="Steady-state yaw-rate gain",
    )
    _legend(axis, fontsize=7)
    figure.tight_layout()
    caption = (
        "Steady-state yaw-rate gain r/delta (delta: road-wheel steer, tau_s x steering-wheel "
        "angle) against speed: lines from v/(l + K_us v^2/g) with the K_us of each method, "
        "markers the constant-radius test's linear-range points, dotted grey the neutral car "
        "v/l. A vertical dotted line marks the characteristic speed sqrt(l g/K_us) where the "
        "gain peaks (when below 150 km/h)."
    )
    return "yaw_rate_gain", figure, caption


def load_transfer_figure(runs) -> tuple:
    """Each axle's lateral load transfer against a_y / g (constant radius)."""
    figure, (axis,) = _panels(1, height=4.0)
    for index, run in enumerate(runs):
        points = _points(run, "constant-radius")
        transfer = understeer.lateral_transfer_n(points) if points else None
        if transfer is None:
            continue
        ay, colour = understeer.column(points, "lat_acc_g"), _colour(index)
        share = run.numbers["constant_radius"]["lltd_front"]
        axis.plot(
            ay,
            transfer["front"],
            "-",
            color=colour,
            label=f"{run.label}: front (LLTD {100 * share:.1f} % front)",
        )
        axis.plot(ay, transfer["rear"], "--", color=colour, label=f"{run.label}: rear")
    axis.set(
        xlabel="lateral acceleration a_y/g [-]",
        ylabel="lateral load transfer (Fz_out - Fz_in)/2 [N]",
        title="Lateral load transfer per axle (constant-radius test)",
    )
    _legend(axis, fontsize=8)
    figure.tight_layout()
    caption = (
        "Lateral load transfer of each axle, half the difference of the outer and inner "
        "tyres' normal loads from the model, against lateral acceleration. The lateral load "
        "transfer distribution (LLTD, in the legend) is the front axle's share of the total, "
        "the ratio of the slopes over the linear range."
    )
    return "lateral_load_transfer", figure, caption


BUDGET_LABELS = {
    "tyres_and_load_transfer": "tyres and load transfer",
    "camber": "camber",
    "roll_steer": "roll steer",
    "compliance_steer": "compliance steer",
}


def budget_figure(runs) -> tuple | None:
    """The understeer budget of each set-up as bars (None when no set-up has one)."""
    budgets = [(run.label, run.numbers.get("budget")) for run in runs]
    budgets = [(label, budget) for label, budget in budgets if budget]
    if not budgets:
        return None
    figure, (axis,) = _panels(1, height=3.2 + 0.4 * len(budgets))
    names = [*BUDGET_LABELS, "residual", "total"]
    height = 0.8 / len(budgets)
    for index, (label, budget) in enumerate(budgets):
        values = [
            *(budget["parts_rad_per_g"][n] for n in BUDGET_LABELS),
            budget["residual_rad_per_g"],
            budget["total_rad_per_g"],
        ]
        rows = np.arange(len(names)) + index * height
        axis.barh(rows, values, height, color=_colour(index), label=label)
    axis.set_yticks(
        np.arange(len(names)) + 0.4 - height / 2,
        [*BUDGET_LABELS.values(), "residual", "total K_us"],
    )
    axis.invert_yaxis()
    axis.axvline(0.0, color="k", lw=0.8)
    axis.set(
        xlabel="contribution to K_us [rad/g] (> 0 understeer)",
        title="Understeer budget (constant-radius test)",
    )
    _legend(axis, fontsize=8)
    figure.tight_layout()
    caption = (
        "K_us of the constant-radius test split into its parts, rad/g (> 0 adds understeer). "
        "Camber: by rerun, the total minus the K_us of the car on a tyre without camber "
        "sensitivity. Roll steer: from the steer channels, d(delta_rear - delta_front,roll)"
        "/d(a_y/g), delta_front,roll the front steer beyond the rack's own. Compliance steer: "
        "0, the model's steering and joints are rigid. Tyres and load transfer: the slip-"
        "angle difference d(alpha_f - alpha_r)/d(a_y/g) of the camber-free rerun. Residual: "
        "total minus the parts."
    )
    return "understeer_budget", figure, caption


FIGURES = (
    steer_figure,
    understeer_angle_figure,
    steering_wheel_figure,
    slip_and_roll_figure,
    handling_diagram_figure,
    yaw_rate_gain_figure,
    load_transfer_figure,
    budget_figure,
)


def all_figures(runs) -> list[tuple]:
    """Every figure of the report that the runs can give: ``(name, figure, caption)``."""
    return [item for item in (make(runs) for make in FIGURES) if item is not None]
