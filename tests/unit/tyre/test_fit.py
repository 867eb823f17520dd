"""PAC2002 fitting (fsae_mbs.tyre.fit): known coefficients are recovered, targets met."""

from __future__ import annotations

import math

import numpy as np
import pytest
from tyre_fixtures import OWN_TIR

from fsae_mbs.cli import main
from fsae_mbs.errors import InputError
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.tyre.fit import (
    QUANTITIES,
    ForceData,
    Target,
    TyreModel,
    fit_forces,
    least_squares_fit,
    load_problem,
    measure,
)

PROBLEM = OWN_TIR.parent / "fit_targets.toml"
FITTED = ("PCY1", "PDY1", "PDY2", "PDY3", "PEY1", "PKY1", "PKY2", "PHY3", "PVY3")
FITTED += ("PCX1", "PDX1", "PDX2", "PEX1", "PKX1")


def _force_data(tyre: Pac2002Tyre) -> ForceData:
    """Pure-slip sweeps at three loads and three inclinations, as a test rig gives them."""
    fz, gamma, slip = np.meshgrid(
        [700.0, 1000.0, 1500.0], np.radians([-2.0, 0.0, 2.0]), np.linspace(-1.0, 1.0, 41)
    )
    alpha = np.radians(14.0) * slip
    kappa = 0.3 * slip
    zero = np.zeros_like(slip)
    lateral = tyre.evaluate(fz, zero, alpha, gamma)
    longitudinal = tyre.evaluate(fz, kappa, zero, gamma)
    both = np.concatenate
    return ForceData(
        fz=both([fz.ravel(), fz.ravel()]),
        kappa=both([zero.ravel(), kappa.ravel()]),
        alpha=both([alpha.ravel(), zero.ravel()]),
        gamma=both([gamma.ravel(), gamma.ravel()]),
        fx=both([lateral.fx.ravel(), longitudinal.fx.ravel()]),
        fy=both([lateral.fy.ravel(), longitudinal.fy.ravel()]),
    )


def test_force_fit_recovers_the_coefficients_of_a_known_tyre(fsae):
    """Forces of the reference tyre, fit started 10-20 % off: the file's values come back."""
    truth = {k: fsae.coefficients[k] for k in FITTED}
    fixed = {k: v for k, v in fsae.coefficients.items() if k not in truth}
    start = {k: v * (1.1 if i % 2 else 0.85) for i, (k, v) in enumerate(truth.items())}
    model = TyreModel(fsae.fittyp, fsae.use_mode, fsae.tyre_side)
    result = fit_forces(_force_data(fsae), fixed, start, model=model, digits=None)
    assert result.success
    for name, value in truth.items():
        assert result.fitted[name] == pytest.approx(value, rel=1e-6, abs=1e-9), name


def test_target_fit_meets_its_targets(fsae):
    """Two friction targets and the two coefficients they pin: met to their tolerance."""
    targets = (
        Target("lateral_peak_mu", 700.0, value=2.6, tolerance=0.001),
        Target("lateral_peak_mu", 1500.0, value=2.1, tolerance=0.001),
    )
    fixed = {k: v for k, v in fsae.coefficients.items() if k not in ("PDY1", "PDY2")}
    result = least_squares_fit(
        lambda tyre: np.array([t.residual(measure(tyre, t)) for t in targets]),
        fixed,
        {"PDY1": 2.4, "PDY2": -0.3},
        model=TyreModel(6, 14),
    )
    for target in targets:
        assert abs(target.residual(measure(result.tyre, target))) < 1.0


def test_grid_measures_agree_with_the_metrics_module(fsae):
    """The fit's quick grid measures match fsae_mbs.tyre.metrics (the precise search)."""
    from fsae_mbs.tyre import metrics

    lateral = metrics.lateral_peak(fsae, 1000.0)
    assert measure(fsae, Target("lateral_peak_mu")) == pytest.approx(lateral.mu, abs=1e-4)
    slip = measure(fsae, Target("lateral_peak_slip_deg"))
    assert slip == pytest.approx(math.degrees(lateral.slip), abs=0.02)
    best = measure(fsae, Target("best_inclination_deg"))
    assert best == pytest.approx(math.degrees(metrics.best_inclination(fsae, 1000.0)), abs=0.02)


def test_shipped_tyre_meets_the_targets_of_its_fit_file(fsae):
    """fit_targets.toml and the .tir beside it agree: every target within its tolerance."""
    problem = load_problem(PROBLEM)
    assert problem.output == OWN_TIR
    assert {t.quantity for t in problem.targets} <= set(QUANTITIES)
    misfits = {t.wording: t.residual(measure(fsae, t)) for t in problem.targets}
    assert all(abs(m) < 1.0 for m in misfits.values()), misfits


def test_cli_writes_the_start_values(tmp_path, capsys):
    """``fsae-mbs tyre-fit --no-fit --out``: the start values land in a readable file."""
    out = tmp_path / "start.tir"
    assert main(["tyre-fit", str(PROBLEM), "--no-fit", "--out", str(out)]) == 0
    written = Pac2002Tyre.from_tir(out)
    problem = load_problem(PROBLEM)
    for name, value in {**problem.fixed, **problem.start}.items():
        assert written.coefficients[name] == value
    assert written.use_mode == 14 and written.has_pressure_model
    assert "| target | value | achieved |" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ('quantity = "no_such_quantity"\nvalue = 1.0\ntolerance = 1.0', "quantity must be one of"),
        (
            'quantity = "lateral_peak_mu"\nvalue = 2.5\ntolerance = 0.01\nrange = [2.4, 2.6]',
            "either value and tolerance",
        ),
        ('quantity = "lateral_peak_mu"\nvalue = 2.5\ntolerance = 0.0', "tolerance must be > 0"),
    ],
)
def test_bad_targets_are_named(tmp_path, entry, message):
    """A bad [[targets]] entry: the error names the file, the entry and the problem."""
    text = PROBLEM.read_text()
    first = text.index("[[targets]]")
    path = tmp_path / "bad.toml"
    path.write_text(f"{text[:first]}[[targets]]\n{entry}\n\n{text[first:]}")
    with pytest.raises(InputError, match=message) as error:
        load_problem(path)
    assert "targets[0]" in str(error.value) and "bad.toml" in str(error.value)
