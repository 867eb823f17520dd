"""The driver's per-step shortcuts answer as the plain computations they replace, bit for
bit: the path search in plain Python (against the numpy search over the same window), the
signal readers and the copy of the vehicle state."""

import dataclasses
import math
import pickle

import numpy as np
import pytest

from fsae_mbs.drivers import DriverInputs, EndCondition, Path, Segment, VehicleState
from fsae_mbs.drivers.conditions import ConditionMonitor
from fsae_mbs.drivers.driver import _with_channels
from fsae_mbs.drivers.signals import signal_reader, signal_value


def _bits(*values) -> list[str]:
    return [float(value).hex() for value in values]


def _numpy_projection(path: Path, x: float, y: float, hint: float | None, window: float):
    """The projection as numpy finds it: every segment of the window at once."""
    lo, hi, last = 0, path.s_m.size - 1, path.s_m.size - 1
    if hint is not None:
        lo = min(max(int(np.searchsorted(path.s_m, hint - window)) - 1, 0), last - 1)
        hi = max(min(int(np.searchsorted(path.s_m, hint + window)) + 1, last), lo + 1)
    x0, y0 = path.x_m[lo:hi], path.y_m[lo:hi]
    dx, dy = path.x_m[lo + 1 : hi + 1] - x0, path.y_m[lo + 1 : hi + 1] - y0
    fraction = np.clip(((x - x0) * dx + (y - y0) * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    px, py = x0 + fraction * dx, y0 + fraction * dy
    best = int(np.argmin((x - px) ** 2 + (y - py) ** 2))
    index = lo + best
    s = float(path.s_m[index] + fraction[best] * (path.s_m[index + 1] - path.s_m[index]))
    heading = float(path._segment_heading[index])
    cross = math.cos(heading) * (y - py[best]) - math.sin(heading) * (x - px[best])
    if index == last - 1 and fraction[best] >= 1.0:  # beyond the end
        along = (x - path.x_m[-1]) * math.cos(heading) + (y - path.y_m[-1]) * math.sin(heading)
        s = path.length_m + max(along, 0.0)
    curvature = 0.0
    if s <= path.length_m:
        at = min(max(int(np.searchsorted(path.s_m, s, side="right")), 1), last)
        curvature = path.curvature_per_m[at]
    return s, cross, np.interp(s, path.s_m, path.heading_rad), curvature


def _paths():
    radius = 9.125
    yield Path.from_segments([
        Segment.straight(10.0), Segment.arc(-radius, 2 * math.pi),
        Segment.arc(radius, 2 * math.pi), Segment.straight(10.0),
    ])  # fmt: skip
    yield Path.from_segments([Segment.arc(1.0, 12 * math.pi)], spacing_m=0.2)  # loops in a window
    yield Path(np.arange(40.0), np.arange(40) % 2.0, name="zigzag")  # equidistant segments: ties
    rng = np.random.default_rng(5)
    t = np.cumsum(rng.uniform(0.01, 0.3, 400))
    yield Path(np.cos(t / 7) * t + rng.normal(0, 0.02, t.size), np.sin(t / 5) * 3, name="noisy")


@pytest.mark.parametrize("path", list(_paths()), ids=lambda path: path.name)
def test_windowed_projection_matches_the_numpy_search_bit_for_bit(path):
    rng = np.random.default_rng(0)
    for trial in range(400):
        s = rng.uniform(-3.0, path.length_m + 3.0)
        x, y = path.point_at(s)
        x, y = x + rng.normal() * rng.choice([0.0, 0.01, 0.5, 3.0]), y + rng.normal() * 0.3
        if trial % 5 == 0:  # on a point of the path: two segments equally near
            i = int(rng.integers(0, path.s_m.size))
            x, y = float(path.x_m[i]), float(path.y_m[i])
        hint = s + rng.normal() * rng.choice([0.0, 0.2, 15.0])
        window = float(rng.choice([10.0, 0.5, 1e6]))
        expected = _numpy_projection(path, x, y, hint, window)
        assert _bits(*dataclasses.astuple(path.project(x, y, hint, window))) == _bits(*expected)


def test_a_hint_over_the_whole_path_finds_what_the_search_without_one_does():
    path = next(_paths())
    rng = np.random.default_rng(1)
    for _ in range(200):
        x, y = rng.uniform(-12.0, 30.0), rng.uniform(-20.0, 20.0)
        hint = rng.uniform(0.0, path.length_m)
        assert _bits(*dataclasses.astuple(path.project(x, y, hint, 1e6))) == _bits(
            *dataclasses.astuple(path.project(x, y))
        )


def test_a_pickled_path_projects_as_the_original():
    path = next(_paths())
    copy = pickle.loads(pickle.dumps(path))
    assert copy == path and repr(copy) == repr(path)
    assert copy.project(20.0, -3.0, 25.0) == path.project(20.0, -3.0, 25.0)


def _state(time_s=1.0, channels=None):
    return VehicleState(
        time_s=time_s, x_m=1.5, y_m=-2.0, yaw_rad=0.1, vx_m_per_s=12.0, vy_m_per_s=-0.3,
        yaw_rate_rad_per_s=0.4, ax_m_per_s2=0.5, ay_m_per_s2=6.0, distance_m=30.0,
        engine_speed_rpm=7000.0, gear=3, inputs=DriverInputs(0.2, 0.5, 0.0, 0.0, 3),
        channels=channels or {"fz_fl_n": 650.0},
    )  # fmt: skip


def test_signal_readers_read_as_signal_value_and_pickle():
    state = _state()
    for name in ("time_s", "mini_event_distance_m", "speed_kph", "gear", "fz_fl_n"):
        reader = pickle.loads(pickle.dumps(signal_reader(name, 0.25, 10.0)))
        assert reader(state) == signal_value(name, state, 0.25, 10.0)
    with pytest.raises(Exception, match="unknown signal.*fz_fl_n"):
        signal_reader("fz_fr_n")(state)


def test_a_monitor_pickled_half_way_ends_as_the_original():
    conditions = [EndCondition("yaw_rate_rad_per_s", "steady", tolerance=0.01, hold_s=0.05),
                  EndCondition("speed_m_per_s", ">", 5.0, hold_s=0.02)]  # fmt: skip
    monitor = ConditionMonitor(conditions, 0.0, 0.0)
    assert monitor.update(_state(0.0)) is None
    copy = pickle.loads(pickle.dumps(monitor))
    ends = [(m.update(_state(0.01 * i)), c.update(_state(0.01 * i))) for i, (m, c) in
            enumerate([(monitor, copy)] * 10, start=1)]  # fmt: skip
    assert all(a == b for a, b in ends) and ends[-1][0] is not None


def test_the_driver_state_copy_equals_dataclasses_replace():
    state, channels = _state(), {"path_s_m": 3.0}
    copy = _with_channels(state, channels)
    assert copy == dataclasses.replace(state, channels=channels) and type(copy) is type(state)
    assert copy.channels is channels and state.channels is not channels
    assert not hasattr(VehicleState, "__post_init__")  # nothing the copy would skip
