"""FSAE events on the full-vehicle multibody model (quick variants), checking physics.

- tilt: the normal forces sum to m g cos(theta) (quasi-static platform; docs/procedures.md),
  and the lowest load is the same at half the step;
- brake: a higher front brake balance locks the front wheels earlier; too little front
  brake leaves the fronts unlocked and fails the test;
- acceleration: the photocell time matches the driver's trace, up-shifts at the shift speed;
- skidpad: lateral acceleration = v^2 / R of the driving line;
- Ackermann: tau_s = l / R / steering-wheel angle agrees with the model's own road-wheel
  angles (steer_fl/fr_deg channels) once the differential's preload is taken off, and
  with the assumed ratio of about 0.18 (docs/fsae_reference.md);
- step steer: K_us = slope - l g / v^2 of its own points (tau_s x steering-wheel angle),
  and the road-wheel channels' K_us beside it.
"""

import dataclasses
import math

import numpy as np
import pytest
from support import REFERENCE_CAR, REPO

from fsae_mbs import load_vehicle
from fsae_mbs.events import Skidpad, run_event, skidpad
from fsae_mbs.units import KPH, G

mbs = pytest.importorskip("fsae_mbs.mbs")
if not hasattr(mbs, "Simulation"):
    pytest.skip("the full-vehicle model (fsae_mbs.mbs.Simulation) is not available yet",
                allow_module_level=True)  # fmt: skip


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REFERENCE_CAR)


def test_tilt_normal_forces_sum_to_m_g_cos_theta(vehicle, tmp_path):
    report = run_event("tilt", vehicle, quick=True)
    report.save(tmp_path / "tilt")
    summary, model = report.summary, report.channels["result"]
    weight = vehicle.mass.total_mass_kg * G
    assert summary["max_fz_sum_error_n"] < 0.01 * weight, summary
    assert summary["lowest_wheel"] in ("fl", "rl")  # left side uphill (positive tilt)
    assert (tmp_path / "tilt" / "normal_forces.png").exists()
    fz = {code: model[f"fz_{code}_n"] for code in ("fl", "rl", "fr", "rr")}
    end = -1
    assert fz["fl"][end] + fz["rl"][end] < fz["fr"][end] + fz["rr"][end]


def test_tilt_lowest_load_does_not_depend_on_the_step(vehicle):
    # the platform comes to rest over its ramp: with an instant stop, read in the jolt,
    # the front left's minimum was 30.3 N at 5 ms and 24.7 N at 2.5 ms (full test)
    from fsae_mbs.events.backend import FullModelBackend

    lowest = [
        run_event("tilt", vehicle, quick=True, backend=FullModelBackend(step_s=step)).summary
        for step in (0.005, 0.0025)
    ]
    assert lowest[0]["lowest_wheel"] == lowest[1]["lowest_wheel"] == "fl"
    # the model's step-size tolerance for end values (tests/integration/mbs): 0.5 %
    assert lowest[0]["min_fz_n"]["fl"] == pytest.approx(lowest[1]["min_fz_n"]["fl"], rel=0.005)


def test_brake_more_front_balance_locks_the_fronts_earlier(vehicle):
    delays = {}
    for balance in (0.55, 0.75):
        setup = vehicle.setup.with_values({"brake_balance_front": balance})
        summary = run_event("brake", vehicle.with_setup(setup), quick=True).summary
        delays[balance] = summary["lock_delay_s"]
        assert summary["initial_speed_kph"] == pytest.approx(65.7, abs=0.5)
    assert delays[0.75]["fl"] is not None and delays[0.75]["fr"] is not None
    # a front pair that never locks counts as locking at infinity: with the calibrated brakes
    # (1250 N m, docs/calibration.md) the fronts do not lock at the baseline's 62 % or below
    front_lock = lambda d: min(  # noqa: E731
        [v for k, v in d.items() if k[0] == "f" and v is not None], default=math.inf
    )
    assert front_lock(delays[0.75]) < front_lock(delays[0.55])


def test_brake_too_little_front_brake_leaves_the_fronts_unlocked_and_fails(vehicle):
    # 30 % of the brake torque at the front, whose axle carries about half the weight and
    # more under braking: the fronts cannot reach the lock slip, the rears lock
    setup = vehicle.setup.with_values({"brake_balance_front": 0.30})
    summary = run_event("brake", vehicle.with_setup(setup), quick=True).summary
    locks = summary["lock_time_s"]
    assert locks["fl"] is None and locks["fr"] is None, locks
    assert locks["rl"] is not None and locks["rr"] is not None, locks
    assert summary["passed"] is False
    assert "not every wheel locked (fl, fr did not)" in summary["reason"]


def test_acceleration_photocells_and_upshifts(vehicle):
    report = run_event("acceleration", vehicle)
    summary, trace = report.summary, report.channels["driver_trace"]
    assert summary["passed"], summary["reason"]
    start = np.interp(0.3, trace["distance_m"], trace["time_s"])
    finish = np.interp(75.0, trace["distance_m"], trace["time_s"])
    assert summary["time_s"] == pytest.approx(finish - start, abs=0.01)
    assert summary["shift_times_s"], "no up-shift in 75 m"
    rpm = np.interp(summary["shift_times_s"][0], trace["time_s"], trace["engine_speed_rpm"])
    assert rpm >= vehicle.powertrain.upshift_speed_rpm - 50.0


def test_skidpad_lateral_acceleration_is_v2_over_r(vehicle):
    # one run below the limit, no search
    procedure = dataclasses.replace(Skidpad().quick(), search_start_kph=36.0, search_max_runs=1)
    report = skidpad.EVENT.run(vehicle, procedure)
    summary = report.summary
    assert summary["passed"], summary["reason"]
    speed = summary["speed_kph"] * KPH
    assert summary["lat_acc_g"] * G == pytest.approx(speed**2 / procedure.radius_m, rel=0.03)
    assert summary["max_path_offset_m"] < 0.75


def test_ackermann_steering_ratio(vehicle):
    """At 4 km/h the road wheels steer l / R, the kinematic angle (tau_s from it and the
    measured road-wheel ratio agree to 1 %), except for what the limited-slip
    differential's preload asks: on the circle it holds the rear wheels together, and the
    front tyres need a slip angle against the yaw moment of the rears' Fx difference
    (measured: 0.06 deg more steer with the car's 20 N m preload, none without)."""
    summary = run_event("ackermann", vehicle, quick=True).summary
    assert summary["passed"], summary["reason"]
    assert summary["tau_s"] == pytest.approx(0.18, rel=0.1)  # assumed steering: about 0.18
    assert summary["tau_s_measured"] > summary["tau_s"]
    free = dataclasses.replace(vehicle.powertrain, differential_preload_nm=0.0)
    summary = run_event("ackermann", dataclasses.replace(vehicle, powertrain=free), quick=True)
    assert summary.summary["tau_s"] == pytest.approx(summary.summary["tau_s_measured"], rel=0.01)


def test_step_steer_k_us_is_its_slope_minus_l_g_over_v2(vehicle):
    summary = run_event("step-steer", vehicle, quick=True).summary
    assert len(summary["points"]) >= 3, summary["reason"]
    speed = summary["fit_speed_kph"] * KPH
    expected = summary["slope_rad_per_g"] - vehicle.wheelbase_m * G / speed**2
    assert summary["k_us_rad_per_g"] == pytest.approx(expected)
    # the road-wheel channels' gradient beside it; the two differ by what the steering
    # gives way and by tau_s against the model's own ratio (a few thousandths of a rad/g)
    assert summary["k_us_road_wheel_rad_per_g"] == pytest.approx(expected, abs=0.01)
    lat = [p["lat_acc_g"] for p in summary["points"]]
    assert all(b > a for a, b in zip(lat, lat[1:], strict=False))  # more steer, more a_y
    assert math.isfinite(summary["beta_gradient_deg_per_g"])


@pytest.mark.slow
def test_skidpad_limit_search_full(vehicle, tmp_path):
    report = run_event("skidpad", vehicle)
    report.save(tmp_path / "skidpad")
    summary = report.summary
    assert summary["passed"], summary["reason"]
    assert summary["lat_acc_g"] == pytest.approx(summary["v2_over_r_g"], rel=0.03)
    assert (tmp_path / "skidpad" / "summary.json").exists()


@pytest.mark.parametrize(
    "script", ["tilt", "brake", "acceleration", "skidpad", "ackermann", "step_steer"]
)
def test_event_scripts_run_quick_and_write_their_summary(script, tmp_path):
    import json
    import subprocess
    import sys

    result = subprocess.run(
        [sys.executable, str(REPO / "events" / f"{script}.py"), "--quick", "--json",
         "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=600, check=False,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr[-2000:]
    name = script.replace("_", "-")
    written = json.loads((tmp_path / name / "summary.json").read_text())
    printed = json.loads(result.stdout)
    assert printed["event"] == written["event"] == name
    assert "passed" in written and "reason" in written
    assert list((tmp_path / name).glob("*.png")), "no plot written"


def test_left_and_right_circles_mirror(vehicle):
    """The driver and the car are symmetric: a left circle mirrors a right one."""
    from fsae_mbs.drivers import (
        Constant,
        EndCondition,
        Event,
        LeftPathAbort,
        Machine,
        MiniEvent,
        MiniEventDriver,
        Path,
        Road,
        Segment,
    )  # fmt: skip
    from fsae_mbs.events.backend import FullModelBackend

    figures = {}
    radius = Skidpad().radius_m
    for sign in (1.0, -1.0):
        path = Path.from_segments([Segment.straight(15.0), Segment.arc(sign * radius, math.pi)])
        speed = 40.0 * KPH
        drive = MiniEvent(
            "circle", (EndCondition("distance_m", ">", 15.0 + 0.9 * math.pi * radius),),
            steering=Machine(), throttle=Machine(speed), brake=Machine(speed),
            clutch=Constant(0.0), gear=Constant(1),
        )  # fmt: skip
        event = Event("circle", (drive,), aborts=(LeftPathAbort(1.5),), path=path,
                      initial_speed_m_per_s=speed, road=Road(friction_scale=0.75))  # fmt: skip
        driver = MiniEventDriver.for_vehicle(event, vehicle)
        run = FullModelBackend()(vehicle, event, driver, 10.0)
        assert driver.outcome.completed, run.error or driver.outcome.reason
        trace = run.trace
        figures[sign] = (
            trace["steering_wheel_rad"][-50:].mean(),
            trace["ay_m_per_s2"][-50:].mean(),
        )
    left, right = figures[1.0], figures[-1.0]
    assert left[0] > 0.0 and left[1] > 0.0
    assert right[0] == pytest.approx(-left[0], rel=0.01)
    assert right[1] == pytest.approx(-left[1], rel=0.01)
