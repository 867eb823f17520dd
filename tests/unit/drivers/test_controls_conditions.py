"""Channel controls and end conditions, checked against their definitions (docs/procedures.md,
Mini-events; Adams/Car semantics: step, ramp, relative values, grouped end conditions)."""

import math

import pytest

from fsae_mbs.drivers import Constant, DriverInputs, EndCondition, Ramp, Step, VehicleState
from fsae_mbs.drivers.conditions import ConditionMonitor
from fsae_mbs.errors import InputError


def state(time_s=0.0, speed=0.0, rpm=0.0, distance=0.0, channels=None, steering=0.0):
    return VehicleState(
        time_s=time_s, x_m=0.0, y_m=0.0, yaw_rad=0.0, vx_m_per_s=speed, vy_m_per_s=0.0,
        yaw_rate_rad_per_s=0.0, ax_m_per_s2=0.0, ay_m_per_s2=0.0, distance_m=distance,
        engine_speed_rpm=rpm, gear=1, inputs=DriverInputs(steering_wheel_rad=steering),
        channels=channels or {},
    )  # fmt: skip


def test_step_goes_from_the_start_value_to_the_target_over_its_duration():
    step = Step(1.0, duration_s=3.0, start_s=0.5)
    assert step.evaluate(0.4, 0.2) == 0.2  # before its start: the start value
    assert step.evaluate(2.0, 0.2) == pytest.approx(0.6)  # half way: cubic STEP is symmetric
    assert step.evaluate(3.5, 0.2) == 1.0
    assert step.evaluate(9.0, 0.2) == 1.0


def test_relative_values_start_from_the_channel_value():
    assert Step(0.5, 1.0, relative=True).evaluate(2.0, 0.3) == pytest.approx(0.8)
    assert Constant(0.0, relative=True).evaluate(5.0, 0.7) == 0.7
    assert Ramp(0.1).evaluate(3.0, 0.2) == pytest.approx(0.5)
    assert Ramp(0.1, start_s=1.0, value=1.0, relative=False).evaluate(3.0, 0.2) == pytest.approx(
        1.2
    )


def test_condition_must_hold_for_its_hold_time():
    monitor = ConditionMonitor(
        [EndCondition("engine_speed_rpm", ">", 6450.0, hold_s=0.1)], 0.0, 0.0
    )
    assert monitor.update(state(0.00, rpm=6500)) is None
    assert monitor.update(state(0.05, rpm=6500)) is None
    assert monitor.update(state(0.08, rpm=6400)) is None  # broken: the hold starts again
    assert monitor.update(state(0.10, rpm=6500)) is None
    assert monitor.update(state(0.15, rpm=6500)) is None
    assert monitor.update(state(0.20, rpm=6500)) is not None


def test_time_and_distance_count_from_the_mini_event_start():
    monitor = ConditionMonitor(
        [EndCondition("time_s", ">", 0.1), EndCondition("mini_event_distance_m", ">", 5.0)],
        start_time_s=2.0, start_distance_m=10.0,
    )  # fmt: skip
    assert monitor.update(state(2.05, distance=14.0)) is None
    assert monitor.update(state(2.06, distance=15.5)).signal == "mini_event_distance_m"
    monitor = ConditionMonitor([EndCondition("time_s", ">", 0.1)], 2.0, 0.0)
    assert monitor.update(state(2.11)) is not None


def test_conditions_of_a_group_must_hold_together():
    conditions = [
        EndCondition("speed_kph", ">", 36.0, group="a"),
        EndCondition("engine_speed_rpm", ">", 5000.0, group="a"),
        EndCondition("time_s", ">", 10.0, group="b"),
    ]
    monitor = ConditionMonitor(conditions, 0.0, 0.0)
    assert monitor.update(state(1.0, speed=11.0, rpm=4000)) is None  # only one of group a
    assert monitor.update(state(1.1, speed=11.0, rpm=5100)).group == "a"
    monitor = ConditionMonitor(conditions, 0.0, 0.0)
    assert monitor.update(state(10.5, speed=1.0, rpm=1000)).group == "b"


def test_equality_within_tolerance_and_any_result_channel():
    monitor = ConditionMonitor([EndCondition("fz_fl_n", "==", 500.0, tolerance=5.0)], 0.0, 0.0)
    assert monitor.update(state(0.0, channels={"fz_fl_n": 510.0})) is None
    assert monitor.update(state(0.1, channels={"fz_fl_n": 504.0})) is not None


def test_steady_means_small_spread_over_the_window():
    condition = EndCondition("steering_wheel_deg", "steady", tolerance=0.1, hold_s=1.0)
    monitor = ConditionMonitor([condition], 0.0, 0.0)
    results = []
    for i in range(300):
        t = i * 0.01
        angle = 10.0 * (1.0 - math.exp(-t / 0.3))  # settles towards 10 deg
        results.append(monitor.update(state(t, steering=math.radians(angle))) is not None)
    first = results.index(True) * 0.01
    # spread over [t - 1, t] of 10 (1 - e^(-t/0.3)) is 10 e^(-t/0.3) (e^(1/0.3) - 1) <= 0.1
    expected = 0.3 * math.log(10.0 * (math.exp(1.0 / 0.3) - 1.0) / 0.1)
    assert first == pytest.approx(expected, abs=0.02)


def test_unknown_signal_names_itself_and_the_known_ones():
    monitor = ConditionMonitor([EndCondition("engine_rpm", ">", 1.0)], 0.0, 0.0)
    with pytest.raises(InputError, match="engine_rpm.*engine_speed_rpm"):
        monitor.update(state(0.0))


def test_bad_test_is_refused():
    with pytest.raises(InputError, match="not one of"):
        EndCondition("speed_kph", ">=", 1.0)
