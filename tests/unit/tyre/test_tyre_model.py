"""Both tyre classes satisfy the tyre protocol (fsae_mbs.tyre.model.TyreModel).

Structural checks (the members and the keyword names the layers call) and the ISO sign
the protocol states: a normal tyre gives Fy < 0 for alpha > 0, both models.
"""

from __future__ import annotations

import inspect

import numpy as np
import pytest
from support import REFERENCE_CAR, reference_data

from fsae_mbs.errors import InputError
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.tyre.model import (
    TYRE_MEMBERS,
    SteadyStateForces,
    TyreModel,
    checked_tyre,
    model_of_property_file,
)
from fsae_mbs.tyre.simple_pacejka import SimplePacejkaTyre

REFERENCE_TIR = REFERENCE_CAR / "tyre" / "fsae_r25b_18x6-10.tir"
#: The F1 car's tyre, vehicles/f1_limebeer2014/vehicle.toml [tyre].
F1_TYRE = dict(radius_m=0.33, fz1_n=2000.0, fz2_n=6000.0, mu_x1=1.75, mu_x2=1.40,
               mu_y1=1.80, mu_y2=1.45, kappa_max1=0.11, kappa_max2=0.10,
               alpha_max1_deg=9.0, alpha_max2_deg=8.0)  # fmt: skip
EVALUATE_KEYWORDS = ("fz", "kappa", "alpha", "gamma", "vx", "pressure")


@pytest.fixture(params=["PAC2002", "simple_pacejka"])
def tyre(request):
    if request.param == "PAC2002":
        return Pac2002Tyre.from_file(REFERENCE_TIR)
    return SimplePacejkaTyre.from_dict(F1_TYRE)


def test_both_tyres_satisfy_the_protocol(tyre):
    assert isinstance(tyre, TyreModel)
    assert checked_tyre(tyre, "test") is tyre
    keywords = tuple(inspect.signature(tyre.evaluate).parameters)
    assert keywords == EVALUATE_KEYWORDS
    assert isinstance(tyre.with_road_friction(0.8), type(tyre))


def test_steady_state_forces_have_the_protocol_fields_and_iso_signs(tyre):
    fz = np.array([1500.0, 3000.0])
    out = tyre.evaluate(fz=fz, kappa=0.0, alpha=0.05, gamma=0.0, vx=15.0, pressure=None)
    assert isinstance(out, SteadyStateForces)
    assert np.all(out.fy < 0.0) and np.array_equal(out.fz, fz)
    assert np.all(out.muy > 0.0) and np.shape(out.mz) == fz.shape
    low = tyre.with_road_friction(0.5).evaluate(fz=fz, kappa=0.0, alpha=0.05)
    assert np.allclose(low.muy, 0.5 * out.muy)


def test_unloaded_radius_is_the_files_radius(tyre):
    # the .tir's UNLOADED_RADIUS; the F1 tyre's radius_m (no vertical compliance)
    expected = 0.239192 if isinstance(tyre, Pac2002Tyre) else 0.33
    assert tyre.unloaded_radius == expected


def test_from_file_reads_the_same_tyre_as_from_tir():
    assert Pac2002Tyre.from_file(REFERENCE_TIR).coefficients == (
        Pac2002Tyre.from_tir(REFERENCE_TIR).coefficients
    )


@pytest.mark.parametrize(
    ("path", "model"),
    [
        (REFERENCE_TIR, "PAC2002"),  # PROPERTY_FILE_FORMAT = 'PAC2002'
        (reference_data("tyre", "MFeval_FSAE_Defaults_MF61.tir"), "PAC2002"),  # 'USER'
    ],
)
def test_the_default_model_follows_the_property_file_format(path, model):
    assert model_of_property_file(path) == model


def test_an_object_without_the_protocol_is_named_with_what_it_lacks():
    class Half:
        def evaluate(self, fz, kappa=0.0, alpha=0.0, gamma=0.0, vx=None, pressure=None):
            return None

    with pytest.raises(InputError, match="with_road_friction, unloaded_radius"):
        checked_tyre(Half(), "half", key="tyre.model")
    assert set(TYRE_MEMBERS) == {"evaluate", "with_road_friction", "unloaded_radius"}


def test_a_pac2002_subclass_keeps_its_class_and_forces():
    # a plug-in tyre model subclassing PAC2002 stays itself on another road and side
    class TeamTyre(Pac2002Tyre):
        pass

    team, base = TeamTyre.from_file(REFERENCE_TIR), Pac2002Tyre.from_file(REFERENCE_TIR)
    for tyre in (team.with_road_friction(0.75), team.for_side("left"), team):
        assert type(tyre) is TeamTyre
    out, ref = team.evaluate(1000.0, 0.05, 0.05), base.evaluate(1000.0, 0.05, 0.05)
    assert (out.fx, out.fy, out.mz) == (ref.fx, ref.fy, ref.mz)
    assert repr(team).startswith("TeamTyre(")
