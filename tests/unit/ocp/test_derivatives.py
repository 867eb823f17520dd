"""The assembled NLP derivatives equal CasADi's own automatic differentiation of the NLP."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

ca = pytest.importorskip("casadi")

from fsae_mbs.ocp.car import car_from_vehicle, fit_metamodels  # noqa: E402
from fsae_mbs.ocp.problem import MinimumLapTimeProblem  # noqa: E402
from fsae_mbs.ocp.settings import OcpSettings  # noqa: E402
from fsae_mbs.track import Track  # noqa: E402
from fsae_mbs.vehicle.folder import load_vehicle  # noqa: E402

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def vehicle_and_models():
    vehicle = load_vehicle(REPO / "vehicles" / "fsae_reference")
    # a coarse sample (4 x 4 loads, 3 spring rates): the derivatives are checked, not the fit
    return vehicle, fit_metamodels(vehicle, loads_per_side=4, stiffnesses=3)


def _derivatives(problem, w, lam_f, lam_g):
    solver = problem._solver
    jac = ca.DM(solver.get_function("nlp_jac_g")(w, [])[1]).full()
    grad = np.array(solver.get_function("nlp_grad_f")(w, [])[1]).ravel()
    hess = ca.DM(solver.get_function("nlp_hess_l")(w, [], lam_f, lam_g)).full()
    return jac, grad, np.triu(hess)


@pytest.mark.slow  # four NLPs built with their derivatives (and the meta-model fit)
@pytest.mark.parametrize("scheme", ["trapezoidal", "radau"])
def test_assembled_equals_casadi_derivatives(vehicle_and_models, scheme):
    vehicle, models = vehicle_and_models
    track = Track.from_curvature(
        [0.0, 30.0, 60.0], [0.0, 0.08, -0.05], [2.0] * 3, [2.0] * 3, closed=False, step_m=3.0
    )
    results = []
    for mode in ("assembled", "casadi"):
        # in CasADi's virtual machine: the compiled functions give its numbers (test_compiled)
        settings = OcpSettings(
            step_m=3.0, scheme=scheme, radau_degree=2, derivatives=mode, compile_to_c=False
        )
        problem = MinimumLapTimeProblem(
            car_from_vehicle(vehicle, metamodels=models), track, settings
        )
        rng = np.random.default_rng(3)
        w = problem._initial_vector(_Speed(track), None, np.zeros(4))
        w = w * (1.0 + 0.05 * rng.standard_normal(w.size))
        w[-4:] = [0.4, -0.3, 0.6, -0.5]  # static parameters away from zero
        lam_g = rng.standard_normal(sum(problem.transcription.g_sizes))
        results.append(_derivatives(problem, w, 0.7, lam_g))
    for mine, reference in zip(*results, strict=True):
        assert np.max(np.abs(mine - reference)) <= 1e-10 * max(np.max(np.abs(reference)), 1.0)


class _Speed:
    """A constant 15 m/s speed trace (initial guess without the lap simulation)."""

    def __init__(self, track):
        self.s_m = track.s_m
        self.speed_m_per_s = np.full(track.s_m.shape, 15.0)
