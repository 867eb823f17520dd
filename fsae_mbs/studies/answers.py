"""The answers of a study: the best case per objective, and its set-up as a file.

The best set-up file has the form of ``vehicles/*/setups/*.toml``, so
``--setup best_min_lap_time_s.toml`` runs any command on the winning set-up.
"""

from __future__ import annotations

import math
from pathlib import Path

from fsae_mbs.studies.designs import study_base
from fsae_mbs.studies.study_file import Objective, Study, resolve_clicks

_AXLE_ORDER = (
    "tyre_pressure_kpa",
    "static_camber_deg",
    "static_toe_deg",
    "arb_rocker_lever_m",
    "spring_rate_n_per_m",
    "damper_clicks",
)


def best_cases(study: Study, table) -> dict[str, object]:
    """``{objective name: the best feasible row}`` (a pandas Series); objectives without a
    feasible case are left out."""
    best = {}
    feasible = table[table["feasible"].astype(bool)] if len(table) else table
    for objective in study.objectives:
        values = feasible[objective.name].astype(float)
        values = values[values.map(math.isfinite)]
        if values.empty:
            continue
        scores = values.map(objective.score)
        best[objective.name] = feasible.loc[scores.idxmin()]
    return best


def case_setup(study: Study, case_row) -> dict:
    """The full set-up (file form) of a stored case."""
    values = {}
    for factor in study.factors:
        value = case_row[factor.name]
        values.update(factor.setup_values(value if isinstance(value, str) else float(value)))
    return study_base(study).with_values(resolve_clicks(values, study.base_setup)).to_dict()


def setup_toml(setup: dict, comment: str) -> str:
    """A set-up (file form, :meth:`Setup.to_dict`) as TOML text that ``load_setup`` reads."""
    lines = [f"# {line}" for line in comment.splitlines()]
    lines += [
        "",
        f"schema_version = {int(setup.get('schema_version', 1))}",
        f"name = {_toml_value(setup['name'])}",
        f"brake_balance_front = {_toml_value(setup['brake_balance_front'])}",
    ]
    for axle in ("front", "rear"):
        lines += ["", f"[{axle}]"]
        table = setup[axle]
        keys = [k for k in _AXLE_ORDER if k in table] + [k for k in table if k not in _AXLE_ORDER]
        lines += [f"{key} = {_toml_value(table[key])}" for key in keys]
    return "\n".join(lines) + "\n"


def _toml_value(value) -> str:
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    return repr(float(value))


def best_setup_name(objective: Objective) -> str:
    """File stem of an objective's best set-up: ``best_min_lap_time_s``."""
    safe = "".join(c if c.isalnum() or c in "_-" else "_" for c in objective.name)
    return f"best_{safe}"


def write_best_setups(study: Study, table, folder) -> list[Path]:
    """Write ``best_<objective>.toml`` for each objective with a feasible case."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    best = best_cases(study, table)
    for objective in study.objectives:
        if objective.name not in best:
            continue
        case = best[objective.name]
        setup = case_setup(study, case)
        stem = best_setup_name(objective)
        setup["name"] = f"{study.name}_{stem}"
        comment = (
            f"Best set-up of study '{study.name}' for {objective.name} = "
            f"{float(case[objective.name]):.6g}\n(case {case['case_id']}, analysis "
            f"{study.analysis.label}; written by fsae-mbs study)."
        )
        path = folder / f"{stem}.toml"
        path.write_text(setup_toml(setup, comment))
        written.append(path)
    return written
