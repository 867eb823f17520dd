"""The runtime's bulk state read against Exudyn's own outputs; channel names carry units."""

from __future__ import annotations

import re

import numpy as np
import pytest

from fsae_mbs.mbs import CHANNELS, build_model
from fsae_mbs.mbs._exudyn import exu
from fsae_mbs.mbs.runtime import ModelRuntime

UNITS = ("_s", "_m", "_mm", "_deg", "_n", "_nm", "_rpm", "_m_per_s", "_m_per_s2",
         "_rad_per_s", "_deg_per_s")  # fmt: skip
UNITLESS = re.compile(r"^(slip_ratio_(fl|fr|rl|rr)|gear|throttle|brake|clutch)$")


def test_every_channel_name_has_a_unit_or_is_unitless():
    assert len(set(CHANNELS)) == len(CHANNELS)
    for name in CHANNELS:
        assert name.endswith(UNITS) or UNITLESS.match(name), name
    for code in ("fl", "fr", "rl", "rr"):
        for stem in ("fx", "fy", "fz"):
            assert f"{stem}_{code}_n" in CHANNELS
        assert f"camber_{code}_deg" in CHANNELS and f"wheel_travel_{code}_mm" in CHANNELS
    for name in ("time_s", "chassis_roll_deg", "engine_speed_rpm", "arb_torque_front_nm"):
        assert name in CHANNELS


def test_euler_parameter_state_matches_exudyn_outputs(reference_vehicle):
    model = build_model(reference_vehicle)
    mbs = model.mbs
    runtime = ModelRuntime(model)
    rng = np.random.default_rng(1)
    q = mbs.systemData.GetODE2Coordinates()
    v = rng.normal(size=q.size)
    for node in [model.chassis_node] + [c.upright_node for c in model.corners]:
        i = mbs.GetNodeODE2Index(node)
        p = rng.normal(size=4)
        p /= np.linalg.norm(p)
        q[i : i + 3] = rng.normal(scale=0.1, size=3)
        q[i + 3 : i + 7] = p - np.array([1.0, 0.0, 0.0, 0.0])
        v[i + 3 : i + 7] -= p * (p @ v[i + 3 : i + 7])  # consistent Euler-parameter rates
    mbs.systemData.SetODE2Coordinates(q)
    mbs.systemData.SetODE2Coordinates_t(v)
    state, spins = runtime.read_state()
    ov = exu.OutputVariableType
    for (pos, vel, rot, omega), node in zip(
        state, [model.chassis_node] + [c.upright_node for c in model.corners], strict=True
    ):
        np.testing.assert_allclose(pos, mbs.GetNodeOutput(node, ov.Position), atol=1e-14)
        np.testing.assert_allclose(vel, mbs.GetNodeOutput(node, ov.Velocity), atol=1e-14)
        np.testing.assert_allclose(rot, mbs.GetNodeOutput(node, ov.RotationMatrix), atol=1e-14)
        np.testing.assert_allclose(omega, mbs.GetNodeOutput(node, ov.AngularVelocity), atol=1e-13)
    drive = mbs.GetNodeODE2Index(model.drive_node)
    assert spins == pytest.approx(v[drive : drive + 6].tolist())
