"""The understeer-gradient report (docs/understeer_report.md): the set-ups' runs as one
document (tables and figures), written as ``report.html``, ``report.pdf``,
``understeer.csv`` (one row per quantity, one column per set-up) and ``understeer.json``
(every number of every set-up).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

from fsae_mbs.report import document as doc
from fsae_mbs.report.understeer_figures import BUDGET_LABELS, all_figures
from fsae_mbs.result import json_text

#: How each part of the budget is found (the document says so beside its number).
BUDGET_METHODS = {
    "tyres_and_load_transfer": "channels of the camber-free rerun: d(alpha_f - alpha_r)/d(a_y/g)",
    "camber": "rerun: K_us minus K_us on a tyre without camber sensitivity",
    "roll_steer": "channels: d(delta_rear - delta_front,roll)/d(a_y/g)",
    "compliance_steer": "rerun: K_us minus K_us with a rigid steering (joints are rigid)",
}


def setup_values(setup) -> dict[str, object]:
    """A set-up's parameters by dotted file key (``front.arb_rocker_lever_m``)."""
    data = setup.to_dict()
    values = {"brake_balance_front": data["brake_balance_front"]}
    for axle in ("front", "rear"):
        values.update({f"{axle}.{key}": value for key, value in data[axle].items()})
    return values


def setup_table(runs) -> doc.Table:
    """The set-up values that differ between the set-ups (all of them for one set-up)."""
    values = [setup_values(run.vehicle.setup) for run in runs]
    keys = [k for k in values[0] if len(runs) == 1 or len({str(v[k]) for v in values}) > 1]
    rows = tuple((key, *(_cell(v[key]) for v in values)) for key in keys)
    caption = "Set-up" if len(runs) == 1 else "Set-up values that differ"
    if not rows:
        rows = (("(no difference)", *("" for _ in runs)),)
    return doc.Table(caption, ("parameter", *(run.label for run in runs)), rows)


def _cell(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _number(value, fmt: str = "{:.4f}") -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return fmt.format(value)


def _interval(method: dict) -> str:
    if method.get("k_us_rad_per_g") is None:
        return "-"
    return (
        f"{method['k_us_rad_per_g']:.4f} [{_number(method['k_us_low_rad_per_g'])}, "
        f"{_number(method['k_us_high_rad_per_g'])}]"
    )


def _speed(method: dict) -> str:
    speed = method.get("speed") or {}
    if not speed.get("speed_kph"):
        return "-" if not speed else "neutral"
    return f"{speed['speed_kph']:.0f} ({speed['kind']})"


def _agreement(numbers: dict) -> str:
    agreement = numbers.get("agreement")
    if not agreement:
        return "-"
    return (
        f"{agreement['difference_rad_per_g']:+.4f} "
        f"({_number(agreement['difference_in_stderr'], '{:+.1f}')} s.e.): "
        f"{agreement['verdict']}"
    )


def _degrees(value):
    return None if value is None else math.degrees(value)


def quantities(numbers: dict) -> list[tuple[str, str, object, str]]:
    """The headline quantities of one set-up: (name, unit, value, formatted value)."""
    circle, step = numbers["constant_radius"], numbers["step_steer"]
    budget = numbers.get("budget") or {}
    parts = budget.get("parts_rad_per_g", {})
    rows = [
        ("steering ratio tau_s (Ackermann test)", "-", numbers["tau_s"], "{:.4f}"),
        ("K_us constant radius", "rad/g", circle["k_us_rad_per_g"], None),
        ("K_us step-steer", "rad/g", step["k_us_rad_per_g"], None),
        ("K_us constant radius", "deg/g", _degrees(circle["k_us_rad_per_g"]), "{:.3f}"),
        ("K_us step-steer", "deg/g", _degrees(step["k_us_rad_per_g"]), "{:.3f}"),
        (
            "K_us step-steer from the front road-wheel angle channels",
            "rad/g",
            step.get("k_us_road_wheel_rad_per_g"),
            None,
        ),
        (
            "K_us change per 1 % of tau_s, constant radius",
            "rad/g",
            circle.get("k_us_per_percent_tau_s_rad_per_g"),
            "{:.5f}",
        ),
        (
            "K_us change per 1 % of tau_s, step-steer",
            "rad/g",
            step.get("k_us_per_percent_tau_s_rad_per_g"),
            "{:.5f}",
        ),
        (
            "K_us difference, constant radius - step-steer",
            "rad/g",
            (numbers.get("agreement") or {}).get("difference_rad_per_g"),
            None,
        ),
        ("linear limit, constant radius", "g", circle["linear_limit_g"], "{:.2f}"),
        ("linear limit, step-steer", "g", step["linear_limit_g"], "{:.2f}"),
        (
            "steering-wheel gradient, constant radius",
            "deg/g",
            circle["steering_wheel_gradient_deg_per_g"],
            "{:.2f}",
        ),
        (
            "side-slip gradient, constant radius",
            "deg/g",
            circle["beta_gradient_deg_per_g"],
            "{:.3f}",
        ),
        ("side-slip gradient, step-steer", "deg/g", step["beta_gradient_deg_per_g"], "{:.3f}"),
        ("roll gradient", "deg/g", circle["roll_gradient_deg_per_g"], "{:.3f}"),
        (
            "slip-angle difference gradient d(alpha_f - alpha_r)/d(a_y/g)",
            "rad/g",
            circle["slip_difference_gradient_rad_per_g"],
            None,
        ),
        (
            "LLTD front share",
            "%",
            None if circle["lltd_front"] is None else 100 * circle["lltd_front"],
            "{:.1f}",
        ),
        ("highest quasi-steady a_y, constant radius", "g", circle["max_lat_acc_g"], "{:.2f}"),
        ("step-steer speed", "km/h", step.get("speed_kph"), "{:.1f}"),
        (
            "constant-radius mean speed over the linear range",
            "km/h",
            circle["mean_speed_kph"],
            "{:.1f}",
        ),
    ]
    for key, label in BUDGET_LABELS.items():
        rows.append((f"budget: {label}", "rad/g", parts.get(key), None))
    rows.append(("budget: residual", "rad/g", budget.get("residual_rad_per_g"), None))
    share = budget.get("residual_of_parts")
    rows.append(
        (
            "budget: residual against the sum of |parts|",
            "%",
            None if share is None else 100 * share,
            "{:.1f}",
        )
    )
    return [(name, unit, value, _number(value, fmt or "{:.4f}")) for name, unit, value, fmt in rows]


def results_table(runs) -> doc.Table:
    """Every set-up's headline numbers, with the K_us intervals, the methods' agreement and
    (several set-ups) each one's difference from the first."""
    per_setup = [quantities(run.numbers) for run in runs]
    header = ["quantity", "unit", *(run.label for run in runs)]
    if len(runs) > 1:
        header += [f"{run.label} - {runs[0].label}" for run in runs[1:]]
    rows = []
    for index, (name, unit, _, _) in enumerate(per_setup[0]):
        cells = [name, unit, *(values[index][3] for values in per_setup)]
        base = per_setup[0][index][2]
        for values in per_setup[1:]:
            value = values[index][2]
            both = value is not None and base is not None
            cells.append(_number(value - base, "{:+.4f}") if both else "-")
        rows.append(tuple(cells))
    extra = [
        (
            "K_us constant radius, 95 % interval",
            "rad/g",
            *(_interval(r.numbers["constant_radius"]) for r in runs),
        ),
        (
            "K_us step-steer, 95 % interval",
            "rad/g",
            *(_interval(r.numbers["step_steer"]) for r in runs),
        ),
        ("agreement of the two methods", "rad/g", *(_agreement(r.numbers) for r in runs)),
        (
            "characteristic / critical speed (constant radius)",
            "km/h",
            *(_speed(r.numbers["constant_radius"]) for r in runs),
        ),
        (
            "characteristic / critical speed (step-steer)",
            "km/h",
            *(_speed(r.numbers["step_steer"]) for r in runs),
        ),
    ]
    pad = ("",) * (len(header) - 2 - len(runs))
    rows[3:3] = [(*row, *pad) for row in extra]
    return doc.Table("Results", tuple(header), tuple(rows))


def budget_table(runs) -> doc.Table:
    """The understeer budget of each set-up with how each part is found."""
    header = ("part", *(run.label for run in runs), "how")
    rows = []
    for key, label in BUDGET_LABELS.items():
        cells = [label]
        for run in runs:
            budget = run.numbers.get("budget")
            cells.append("-" if not budget else _number(budget["parts_rad_per_g"][key]))
        rows.append((*cells, BUDGET_METHODS[key]))
    for key, label, how in (
        (
            "residual_rad_per_g",
            "residual",
            "total minus the parts (see the Results table for its share of the parts' sizes)",
        ),
        ("total_rad_per_g", "total K_us", "constant-radius test"),
    ):
        cells = [_number((run.numbers.get("budget") or {}).get(key)) for run in runs]
        rows.append((label, *cells, how))
    return doc.Table("Understeer budget, rad/g (> 0 understeer)", header, tuple(rows))


def runs_table(runs) -> doc.Table:
    """Each run's status and reason."""
    rows = []
    for run in runs:
        for key, outcome in run.outcomes.items():
            summary = outcome.summary
            simulated = summary.get("simulated_time_s")
            rows.append(
                (
                    f"{run.label}: {key}",
                    outcome.status.value,
                    _number(simulated, "{:.1f}"),
                    _number(summary.get("wall_time_s"), "{:.1f}"),
                    outcome.reason,
                )
            )
    return doc.Table(
        "Runs on the model", ("run", "status", "simulated s", "wall s", "reason"), tuple(rows)
    )


def build(runs, quick: bool = False) -> doc.Document:
    """The report document of the set-ups' runs (the first is the reference)."""
    vehicle = runs[0].vehicle
    circle = runs[0].numbers["constant_radius"]
    notes = [
        f"Car: {vehicle.name} ({vehicle.description}); wheelbase {vehicle.wheelbase_m:.3f} m; "
        f"road friction {vehicle.road_friction:g} of the tyre file's surface.",
        "K_us = d(delta - l r/v)/d(a_y/g) over the linear range, delta = tau_s x steering-wheel "
        "angle with tau_s from the Ackermann test (R = 50 m, 4 km/h); intervals are 95 % "
        "Student-t intervals of the least-squares slope.",
        "Constant-radius test (ISO 4138 constant-radius method): "
        f"R = {circle.get('radius_m') or 0:g} m, speed rising slowly, quasi-steady points in "
        "time bins. Step-steer series: constant "
        "speed 50 km/h, steering-wheel steps held until steady.",
        "The two methods agree when each K_us lies inside the other's interval. They need "
        "not: the constant-radius points span speeds (aerodynamic load), and at constant speed "
        "K_us is the steer slope less l g/v^2, so an error of the steering ratio tau_s moves "
        "it by the steer slope per unit error (see 'K_us change per 1 % of tau_s'); on the "
        "constant radius the steering-wheel angle barely changes and tau_s hardly matters.",
        "Understeer budget: camber by rerun (tyre without camber sensitivity), compliance "
        "steer by rerun (rigid steering), roll steer and tyres/load transfer from the model's "
        "channels; the residual is stated.",
    ]
    if quick:
        notes.insert(0, "QUICK variants of the events (for checks): shorter runs, coarser numbers.")
    labels = ", ".join(run.label for run in runs)
    document = doc.Document(
        f"Understeer report: {vehicle.name}",
        f"set-ups: {labels}",
        notes,
        [setup_table(runs), results_table(runs), budget_table(runs), runs_table(runs)],
    )
    for name, figure, caption in all_figures(runs):
        document.figures.append(doc.Figure(name, doc.png_bytes(figure), caption))
    return document


def write_csv(runs, path: Path) -> Path:
    """``quantity, unit, <set-up> ...``: the headline numbers, full precision."""
    per_setup = [quantities(run.numbers) for run in runs]
    with Path(path).open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["quantity", "unit", *(run.label for run in runs)])
        for index, (name, unit, _, _) in enumerate(per_setup[0]):
            values = [values[index][2] for values in per_setup]
            writer.writerow([name, unit, *("" if v is None else repr(float(v)) for v in values)])
    return Path(path)


def write_points(runs, folder: Path) -> list[Path]:
    """``points_<set-up>_<run>.csv``: every steady point of each set-up's runs."""
    files = []
    for run in runs:
        for key, outcome in run.outcomes.items():
            points = outcome.summary.get("points") or []
            if not points:
                continue
            names = list(dict.fromkeys(name for point in points for name in point))
            path = Path(folder) / f"points_{_stem(run.label)}_{key}.csv"
            with path.open("w", newline="") as handle:
                writer = csv.writer(handle)
                writer.writerow(names)
                for point in points:
                    writer.writerow(["" if point.get(n) is None else repr(point[n]) for n in names])
            files.append(path)
    return files


def _stem(label: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in label)


def write(runs, folder, quick: bool = False, figures_folder=None) -> dict[str, Path]:
    """Write ``report.html``, ``report.pdf``, ``understeer.csv``, ``understeer.json`` and
    the steady points (``points_<set-up>_<run>.csv``) into ``folder``, and each figure as
    PNG into ``figures_folder`` when given. Returns the files by kind."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    document = build(runs, quick)
    files = {
        "html": doc.write_html(document, folder / "report.html"),
        "pdf": doc.write_pdf(document, folder / "report.pdf"),
        "csv": write_csv(runs, folder / "understeer.csv"),
    }
    data = {
        "vehicle": runs[0].vehicle.name,
        "quick": quick,
        "setups": {run.label: run.numbers for run in runs},
    }
    files["json"] = folder / "understeer.json"
    files["json"].write_text(json_text(data))
    files["points"] = write_points(runs, folder)
    if figures_folder is not None:
        Path(figures_folder).mkdir(parents=True, exist_ok=True)
        for figure in document.figures:
            (Path(figures_folder) / f"{figure.name}.png").write_bytes(figure.png)
    return files
