"""One name for the side-slip angle (ISO 8855): ``side_slip_deg`` / ``side_slip_rad`` in the
model's channels, the driver's signals and trace; the spin abort, now testing the signed
angle both ways, trips exactly where the size of the side-slip first passes its limit
for its hold (the numbers of every event stay as they were). Also: the driver adds the
signals the event-file check knows, and each road kind's parameters are the model road's
fields (fsae_mbs/mbs/road.py)."""

import dataclasses
import math

import numpy as np
from plant import Plant, simulate

from fsae_mbs.drivers import Constant, Event, MiniEvent, MiniEventDriver, SpinAbort, Step, time_over
from fsae_mbs.drivers.mini_event import ROAD_PARAMETERS
from fsae_mbs.drivers.signals import DRIVER_SIGNALS


def spin_run(max_side_slip_deg: float, hold_s: float):
    """The loose-rear spin of the driver tests: 90 deg of steering at 14 m/s."""
    minis = [MiniEvent("step", (time_over(5.0),), steering=Step(math.radians(90.0), 0.1),
                       throttle=Constant(0.3), gear=Constant(1))]  # fmt: skip
    abort = SpinAbort(max_side_slip_deg, hold_s=hold_s)
    driver = MiniEventDriver(Event("spin", minis, aborts=(abort,)))
    simulate(Plant.at_speed(14.0, gear=1, rear_friction_factor=0.6), driver, 10.0)
    return driver


def first_held(time_s, over, hold_s: float) -> float | None:
    """First time ``over`` has been true without a break for ``hold_s`` (per sample)."""
    since = None
    for t, flag in zip(time_s, over, strict=True):
        since = (since if since is not None else t) if flag else None
        if since is not None and t - since >= hold_s - 1e-12:
            return float(t)
    return None


def test_the_spin_abort_trips_where_the_size_of_the_side_slip_passes_its_limit():
    """Guards the numbers through the rename: the abort tested |beta| (the driver's former
    abs_side_slip_deg); the signed tests either way must trip on the same driver step."""
    for limit_deg, hold_s in ((25.0, 0.05), (10.0, 0.2)):
        driver = spin_run(limit_deg, hold_s)
        assert driver.outcome.reason.startswith("spin"), driver.outcome.reason
        trace = driver.trace_arrays()
        over = (np.abs(np.degrees(trace["side_slip_rad"])) > limit_deg) & (
            trace["speed_m_per_s"] > 2.0
        )
        assert driver.outcome.time_s == first_held(trace["time_s"], over, hold_s)


def test_the_driver_adds_the_signals_the_file_check_knows():
    """The driver's own signals are exactly DRIVER_SIGNALS (the event-file check and the
    docs list them): side_slip_deg among them, abs_side_slip_deg not."""
    driver = spin_run(25.0, 0.05)
    state = Plant.at_speed(14.0).vehicle_state()
    extended = driver._with_driver_signals(state)
    assert list(extended.channels)[: len(DRIVER_SIGNALS)] == list(DRIVER_SIGNALS)
    assert "side_slip_deg" in DRIVER_SIGNALS and "abs_side_slip_deg" not in DRIVER_SIGNALS
    beta = math.atan2(state.vy_m_per_s, state.vx_m_per_s)
    assert extended.channels["side_slip_deg"] == math.degrees(beta)


def test_the_model_names_its_side_slip_channel_side_slip_deg():
    """Guards the model's channel: it was ``sideslip_deg``."""
    from fsae_mbs.mbs.channels import CHANNELS  # lazy: exudyn

    assert "side_slip_deg" in CHANNELS and "sideslip_deg" not in CHANNELS


def test_each_road_kind_takes_the_fields_of_the_model_road():
    """The event file checks a road's parameters against ROAD_PARAMETERS: they must be
    the fields of the road the model builds (events/backend.py, road_of)."""
    from fsae_mbs.mbs.road import Kerb, TiltingPlatform  # lazy: exudyn

    for kind, road in (("tilt", TiltingPlatform), ("kerb", Kerb)):
        assert ROAD_PARAMETERS[kind] == tuple(f.name for f in dataclasses.fields(road))
