"""Designs of experiments: each turns the study's factors into a list of cases.

A case is ``{factor name: value}`` in the file units of the factor's set-up keys. The
sampled designs (Latin hypercube, Sobol) come from :mod:`scipy.stats.qmc` on the unit
cube, scaled to each factor's lowest and highest level.
"""

from __future__ import annotations

import csv
import itertools
from collections.abc import Callable

from fsae_mbs.errors import InputError
from fsae_mbs.studies.study_file import Factor, Study, check_setup_values
from fsae_mbs.vehicle import Setup

Case = dict[str, object]


def full_factorial(study: Study) -> list[Case]:
    """Every combination of every factor's levels (first factor slowest)."""
    names = [f.name for f in study.factors]
    return [
        dict(zip(names, combo, strict=True))
        for combo in itertools.product(*(f.levels for f in study.factors))
    ]


def one_at_a_time(study: Study) -> list[Case]:
    """The base set-up, then each factor's levels with the others at their base values.

    Levels equal to the base value are not repeated.
    """
    base = {f.name: study.base_value(f) for f in study.factors}
    cases = [dict(base)]
    for factor in study.factors:
        for level in factor.levels:
            if level != base[factor.name]:
                cases.append({**base, factor.name: level})
    return cases


def latin_hypercube(study: Study) -> list[Case]:
    """``samples`` points of a Latin hypercube (``scipy.stats.qmc.LatinHypercube``)."""
    from scipy.stats import qmc  # lazy: scipy

    sampler = qmc.LatinHypercube(d=len(study.factors), seed=study.design.seed)
    return _scaled(study.factors, sampler.random(study.design.samples))


def sobol(study: Study) -> list[Case]:
    """``samples`` (a power of two) points of a scrambled Sobol sequence."""
    from scipy.stats import qmc  # lazy: scipy

    sampler = qmc.Sobol(d=len(study.factors), scramble=True, seed=study.design.seed)
    return _scaled(study.factors, sampler.random(study.design.samples))


def _scaled(factors: tuple[Factor, ...], unit) -> list[Case]:
    columns = [factor.from_unit(unit[:, i]) for i, factor in enumerate(factors)]
    return [
        {factor.name: float(column[row]) for factor, column in zip(factors, columns, strict=True)}
        for row in range(len(unit))
    ]


def csv_cases(study: Study) -> list[Case]:
    """The cases of the design's CSV file: a header of factor names, one case a row.

    Raises
    ------
    InputError
        Naming the file and row, for an unknown column or a value outside its range.
    """
    path = study.design.file
    with path.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    known = {f.name for f in study.factors}
    cases = []
    for number, row in enumerate(rows, start=2):
        unknown = sorted(set(row) - known)
        if unknown:
            raise InputError(
                f"unknown factor (declared: {', '.join(sorted(known))})", file=path, key=unknown[0]
            )
        case = {name: _number_or_text(text) for name, text in row.items()}
        check_setup_values(study_base(study), study.setup_values(case), path, f"row {number}")
        cases.append(case)
    if not cases:
        raise InputError("no cases", file=path)
    return cases


def study_base(study: Study):
    """The study's base set-up as a :class:`~fsae_mbs.vehicle.Setup`."""
    return Setup.from_dict(study.base_setup, source=study.source)


def _number_or_text(text: str):
    try:
        return float(text)
    except ValueError:
        return text.strip()


#: Design type (the study file's ``[design] type``) -> the function making its cases.
DESIGN_FUNCTIONS: dict[str, Callable[[Study], list[Case]]] = {
    "full_factorial": full_factorial,
    "one_at_a_time": one_at_a_time,
    "latin_hypercube": latin_hypercube,
    "sobol": sobol,
    "csv": csv_cases,
}


def make_cases(study: Study) -> list[Case]:
    """The study's cases by its design."""
    return DESIGN_FUNCTIONS[study.design.kind](study)
