"""Designs: the cases each makes from the factors."""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.studies.designs import make_cases
from fsae_mbs.studies.study_file import load_study

CLICKS = '[[factors]]\nkey = "front.damper_clicks"\nlevels = ["C13 R13", "C22 R22"]\n'


def test_full_factorial_is_every_combination(write_study):
    cases = make_cases(load_study(write_study()))
    assert len(cases) == 3 * 3 * 2
    assert len({tuple(c.values()) for c in cases}) == len(cases)


def test_one_at_a_time_varies_one_factor_from_the_base(write_study):
    study = load_study(
        write_study(('"C22 R22"]', '"C22 R22"]\n\n[design]\ntype = "one_at_a_time"'))
    )
    cases = make_cases(study)
    base = cases[0]
    # baseline.toml: camber 0.0, lever 0.05, clicks "C13 R13": each base level appears once
    assert base == {
        "static_camber_deg": 0.0,
        "front.arb_rocker_lever_m": 0.05,
        "front.damper_clicks": "C13 R13",
    }
    assert len(cases) == 1 + 2 + 2 + 1
    for case in cases[1:]:
        assert sum(case[k] != base[k] for k in base) == 1


@pytest.mark.parametrize("kind,samples", [("latin_hypercube", 10), ("sobol", 16)])
def test_sampled_designs_stay_inside_the_levels(write_study, kind, samples):
    design = f'[design]\ntype = "{kind}"\nsamples = {samples}\nseed = 3\n'
    study = load_study(write_study((CLICKS, design)))  # numeric factors only
    cases = make_cases(study)
    assert len(cases) == samples
    levers = np.array([c["front.arb_rocker_lever_m"] for c in cases])
    assert levers.min() >= 0.03 and levers.max() <= 0.07
    if kind == "latin_hypercube":  # one sample in each of the n equal strata
        strata = np.floor((levers - 0.03) / 0.04 * samples).astype(int)
        assert sorted(strata) == list(range(samples))


def test_csv_cases_are_read_and_checked(write_study, tmp_path):
    from fsae_mbs.errors import InputError

    table = tmp_path / "cases.csv"
    table.write_text(
        "static_camber_deg,front.arb_rocker_lever_m,front.damper_clicks\n"
        "-1.0,0.04,C13 R13\n-0.5,0.06,C22 R22\n"
    )
    study = load_study(
        write_study(('"C22 R22"]', '"C22 R22"]\n\n[design]\ntype = "csv"\nfile = "cases.csv"'))
    )
    assert make_cases(study)[1] == {
        "static_camber_deg": -0.5,
        "front.arb_rocker_lever_m": 0.06,
        "front.damper_clicks": "C22 R22",
    }
    table.write_text(
        "static_camber_deg,front.arb_rocker_lever_m,front.damper_clicks\n-1.0,0.5,C13 R13\n"
    )
    with pytest.raises(InputError, match="row 2") as caught:
        make_cases(study)
    assert caught.value.file == table
