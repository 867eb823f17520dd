"""The mini-event driver playing events on the tests' bicycle plant (tests/plant.py).

Physics checked: the mini-events end exactly on their conditions, up-shifts happen at the
shift speed with the clutch open for the shift time, the path follower holds a
figure-of-eight near the plant's friction limit sqrt(mu g R) with lateral acceleration
v^2 / R and no steering oscillation, and leaves it (an abort) beyond that limit.
"""

import math

import numpy as np
import pytest
from plant import G, Plant, PlantParameters, simulate

from fsae_mbs.drivers import (
    Constant,
    EndCondition,
    Event,
    LeftPathAbort,
    Machine,
    MiniEvent,
    MiniEventDriver,
    Path,
    PathFollower,
    Segment,
    ShiftPlan,
    SpinAbort,
    SteeringLockAbort,
    Step,
    UpShifter,
    WheelLiftAbort,
    time_over,
)
from fsae_mbs.events import BrakeTest, Skidpad
from fsae_mbs.units import KPH

RADIUS = Skidpad().radius_m  # skidpad line (docs/procedures.md): 15.25 / 2 + 3.0 / 2 = 9.125
LIMIT_SPEED = math.sqrt(PlantParameters().friction * G * RADIUS)  # point-mass friction limit


def test_brake_test_mini_events_end_on_their_conditions():
    # the package's brake test (docs/procedures.md), mini-events 1-4: launch at 6450 rpm, the
    # run to 65.7 km/h, the brake 0.5 s after the throttle lifts, full in 0.2 s, stop 0.36 km/h
    driver = MiniEventDriver(BrakeTest(launch_speed_rpm=6450.0).event(vehicle=None))
    trace = simulate(Plant(), driver, 30.0)
    assert driver.outcome.completed, driver.outcome.reason
    clutch, release, accelerate, braking = driver.log
    time = trace["time_s"]
    rpm, speed_kph = trace["engine_speed_rpm"], trace["vx_m_per_s"] / KPH
    end = np.searchsorted(time, clutch.end_time_s)  # first state of "release"
    assert np.all(rpm[:end] <= 6450.0) and rpm[end] > 6450.0  # exact: the first sample above
    assert release.end_time_s - release.start_time_s == pytest.approx(0.11, abs=1e-6)
    end = np.searchsorted(time, accelerate.end_time_s)
    assert np.all(speed_kph[:end] <= 65.7) and driver.outcome.time_s > accelerate.end_time_s
    in_braking = time >= braking.start_time_s
    elapsed = time[in_braking] - braking.start_time_s
    brake = trace["brake"][in_braking]
    assert np.all(brake[elapsed < 0.5 - 1e-9] == 0.0)  # brake delayed by 0.5 s
    assert np.all(brake[elapsed > 0.7 + 1e-9] == 1.0)  # full after the 0.2 s step
    assert np.all(trace["throttle"][in_braking][elapsed > 0.5 + 1e-9] == 0.0)
    final = trace["vx_m_per_s"][-1]
    assert final < 0.36 * KPH + 0.2  # stopped within a driver step of the condition


def test_automatic_upshifts_at_the_shift_speed_with_the_clutch_open():
    plan = ShiftPlan(upshift_speed_rpm=11000.0, shift_time_s=0.05, top_gear=6)
    minis = [
        MiniEvent("launch", (EndCondition("speed_kph", ">", 10.0),), throttle=Constant(1.0),
                  clutch=Constant(0.0), gear=Constant(1)),
        MiniEvent("full", (EndCondition("distance_m", ">", 150.0),), throttle=Constant(1.0),
                  clutch=Machine(), gear=Machine()),
    ]  # fmt: skip
    plant = Plant.at_speed(3.0, gear=1)
    driver = MiniEventDriver(Event("acc", minis), shifter=UpShifter(plan))
    trace = simulate(plant, driver, 30.0, driver_dt_s=0.005)
    assert driver.outcome.completed, driver.outcome.reason
    shifts = driver.shift_times_s
    assert len(shifts) >= 2
    time, gear = trace["time_s"], trace["gear"]
    for number, shift in enumerate(shifts):
        index = np.searchsorted(time, shift)
        assert trace["engine_speed_rpm"][index] >= 11000.0  # started at the shift speed
        assert trace["engine_speed_rpm"][index - 1] < 11000.0
        during = (time >= shift) & (time < shift + 0.05 - 1e-9)
        assert np.all(trace["clutch"][during] == 1.0) and np.all(trace["throttle"][during] == 0.0)
        after = np.searchsorted(time, shift + 0.05 + 1e-9)
        assert gear[after] == number + 2
    assert np.all(np.diff(gear) >= 0.0)  # never a down-shift
    assert trace["engine_speed_rpm"].max() < 11500.0  # the limiter is never reached


def skidpad_event(speed):
    turn = 2 * math.pi
    segments = [Segment.straight(30.0), Segment.arc(-RADIUS, turn), Segment.arc(RADIUS, turn)]
    path = Path.from_segments([*segments, Segment.straight(20.0)])
    drive = MiniEvent("skidpad", (EndCondition("distance_m", ">", path.length_m - 10.0),),
                      steering=Machine(), throttle=Machine(), brake=Machine(),
                      gear=Constant(1), clutch=Constant(0.0))  # fmt: skip
    event = Event("skidpad", (drive,), aborts=(SpinAbort(), LeftPathAbort(1.5)), path=path,
                  initial_speed_m_per_s=speed)  # fmt: skip
    # the driver's steering ratio is 10 % off the plant's 0.18: the feedback must cope
    follower = PathFollower(path, wheelbase_m=1.55, steering_ratio=0.2)
    return event, follower


def run_skidpad(fraction):
    speed = fraction * LIMIT_SPEED
    event, follower = skidpad_event(speed)
    driver = MiniEventDriver(event, path_follower=follower)
    trace = simulate(Plant.at_speed(speed, gear=1), driver, 60.0)
    return speed, driver, trace


def test_path_follower_holds_the_figure_of_eight_near_the_limit_without_oscillation():
    speed, driver, _ = run_skidpad(0.9)
    assert driver.outcome.completed, driver.outcome.reason
    trace = driver.trace_arrays()  # what the driver saw, step by step
    s, offset = trace["path_s_m"], trace["path_offset_m"]
    steer = np.degrees(trace["steering_wheel_rad"])
    assert np.abs(offset).max() < 0.5  # within the 3 m lane with a wide margin
    circle = 2 * math.pi * RADIUS
    steady = (s > 30.0 + 0.4 * circle) & (s < 30.0 + 0.9 * circle)  # second half, circle 1
    assert np.abs(offset[steady]).max() < 0.05
    assert np.std(steer[steady]) < 0.3  # no oscillation
    lateral = -trace["ay_m_per_s2"][steady]  # right circle: negative a_y
    v = np.hypot(trace["vx_m_per_s"], trace["vy_m_per_s"])[steady]
    assert np.mean(lateral) == pytest.approx(np.mean(v**2) / RADIUS, rel=0.02)
    assert np.mean(v) == pytest.approx(speed, rel=0.01)  # the speed controller held it
    second = (s > 30.0 + 1.4 * circle) & (s < 30.0 + 1.9 * circle)  # left circle mirrors
    assert np.mean(trace["ay_m_per_s2"][second]) == pytest.approx(np.mean(lateral), rel=0.02)


def test_beyond_the_friction_limit_the_car_leaves_the_line_and_the_event_aborts():
    _, driver, _ = run_skidpad(1.08)
    assert not driver.outcome.completed
    assert "left the road" in driver.outcome.reason or "spin" in driver.outcome.reason


def test_steering_lock_abort_ends_the_run_at_the_first_state_past_the_limit():
    # at 0.9 of the limit the follower holds about 6 deg of steering wheel on the circle
    # (tau_s 0.18, plant steering ratio): a 3 deg limit trips on the way into circle 1
    speed = 0.9 * LIMIT_SPEED
    event, follower = skidpad_event(speed)
    event = Event(event.name, event.mini_events, aborts=(SteeringLockAbort(3.0, 120.0),),
                  path=event.path, initial_speed_m_per_s=speed)  # fmt: skip
    driver = MiniEventDriver(event, path_follower=follower)
    trace = simulate(Plant.at_speed(speed, gear=1), driver, 60.0)
    assert not driver.outcome.completed
    reason = driver.outcome.reason
    assert reason.startswith("understeer: steering wheel at 3 deg of 120 deg lock"), reason
    # the trace's last output is the first beyond the limit, in force at the abort's state
    steer = np.degrees(np.abs(trace["steering_wheel_rad"]))
    assert steer[-1] > 3.0 and np.all(steer[:-1] <= 3.0)
    assert driver.outcome.time_s == pytest.approx(trace["time_s"][-1] + 0.01, abs=1e-9)
    assert driver.outcome.time_s < 30.0 / speed + 0.25 * 2 * math.pi * RADIUS / speed


def test_speed_controller_reaches_a_new_target_without_pedal_overlap():
    minis = [
        MiniEvent("faster", (time_over(8.0),), throttle=Machine(14.0), brake=Machine(14.0),
                  gear=Constant(1), clutch=Constant(0.0)),
        MiniEvent("slower", (time_over(8.0),), throttle=Machine(8.0), brake=Machine(8.0)),
    ]  # fmt: skip
    driver = MiniEventDriver(Event("speed", minis))
    trace = simulate(Plant.at_speed(10.0, gear=1), driver, 30.0)
    time, v = trace["time_s"], trace["vx_m_per_s"]
    first = (time > 5.0) & (time < 8.0)
    assert np.abs(v[first] - 14.0).max() < 0.1
    assert v[time < 8.0].max() < 14.0 + 0.4  # small overshoot
    second = time > 14.0  # 6 s after the change of target (a 3 s reference ramp)
    assert np.abs(v[second] - 8.0).max() < 0.1
    assert v[time > 8.0].min() > 8.0 - 0.5  # undershoot (engine braking) stays small
    assert trace["brake"][(time > 8.0) & (time < 10.0)].max() > 0.0  # it braked
    assert np.all((trace["throttle"] == 0.0) | (trace["brake"] == 0.0))


def test_wheel_lift_abort_names_the_inside_wheels_of_the_turn():
    speed = 0.8 * LIMIT_SPEED
    event, follower = skidpad_event(speed)
    lift = WheelLiftAbort(min_normal_force_n=450.0)  # plant: 674 N static, 287 N transfer
    event = Event(event.name, event.mini_events, aborts=(lift,), path=event.path,
                  initial_speed_m_per_s=speed)  # fmt: skip
    driver = MiniEventDriver(event, path_follower=follower)
    simulate(Plant.at_speed(speed, gear=1), driver, 60.0)
    assert not driver.outcome.completed
    reason = driver.outcome.reason
    assert reason.startswith("wheel lift") and ("fr" in reason or "rr" in reason)
    assert "fl" not in reason and "rl" not in reason  # right-hand circle: left wheels outside


def test_spin_abort_on_a_loose_rear():
    minis = [MiniEvent("step", (time_over(5.0),), steering=Step(math.radians(90.0), 0.1),
                       throttle=Constant(0.3), gear=Constant(1))]  # fmt: skip
    driver = MiniEventDriver(Event("spin", minis, aborts=(SpinAbort(25.0),)))
    plant = Plant.at_speed(14.0, gear=1, rear_friction_factor=0.6)
    simulate(plant, driver, 10.0)
    assert not driver.outcome.completed and driver.outcome.reason.startswith("spin")


def test_a_mini_event_that_never_ends_aborts_with_its_name():
    minis = [MiniEvent("forever", (EndCondition("speed_kph", ">", 500.0),), max_duration_s=1.0)]
    driver = MiniEventDriver(Event("stuck", minis))
    simulate(Plant.at_speed(5.0), driver, 5.0)
    assert not driver.outcome.completed
    assert "forever" in driver.outcome.reason
    assert driver.outcome.time_s == pytest.approx(1.0, abs=0.011)
