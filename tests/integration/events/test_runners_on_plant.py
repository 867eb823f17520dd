"""The event runners end to end on the tests' bicycle plant (plant_backend.PlantBackend).

Physics checked on figures the plant fixes: the Ackermann test returns the plant's own
steering ratio (0.18), a higher front brake balance locks the fronts earlier, the skidpad
lateral acceleration is v^2 / R of its path and its circle time 2 pi R / v, the step-steer
K_us is its slope minus l g / v^2, the photocell time matches the trace. Failures report
passed: false and a status (failed: the criterion not met; error: the model could not run
the event) with a reason, and still save their summary.
"""

import dataclasses
import json
import math

import numpy as np
import pytest
from plant import PlantParameters
from plant_backend import DivergingPlant, NoTiltPlant, PlantBackend
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.events import Skidpad, StepSteerSeries
from fsae_mbs.events import skidpad as skidpad_module
from fsae_mbs.events.registry import run_all, run_event
from fsae_mbs.result import Status
from fsae_mbs.units import KPH, G

PLANT_STEERING_RATIO = PlantParameters().steering_ratio  # 0.18


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REFERENCE_CAR)


def test_ackermann_returns_the_plant_steering_ratio(vehicle, tmp_path):
    report = run_event("ackermann", vehicle, quick=True, backend=PlantBackend())
    report.save(tmp_path / "ackermann")
    assert report.summary["passed"] and report.status is Status.PASSED
    assert report.summary["tau_s"] == pytest.approx(PLANT_STEERING_RATIO, rel=0.01)
    written = json.loads((tmp_path / "ackermann" / "summary.json").read_text())
    assert written["tau_s"] == pytest.approx(report.summary["tau_s"])
    assert (tmp_path / "ackermann" / "ackermann.png").stat().st_size > 1000


def test_more_front_brake_balance_locks_the_fronts_earlier(vehicle, tmp_path):
    delays = {}
    for balance in (0.55, 0.75):
        setup = vehicle.setup.with_values({"brake_balance_front": balance})
        report = run_event("brake", vehicle.with_setup(setup), quick=True, backend=PlantBackend())
        report.save(tmp_path / str(balance) / "brake")
        summary = report.summary
        assert summary["all_locked"] and summary["passed"], summary["reason"]
        assert summary["initial_speed_kph"] == pytest.approx(65.7)  # docs/procedures.md, Brake test
        assert set(summary["lock_time_s"]) == {"fl", "fr", "rl", "rr"}
        delays[balance] = summary["lock_delay_s"]
    assert delays[0.75]["fl"] < delays[0.55]["fl"]
    assert delays[0.75]["rl"] > delays[0.55]["rl"]
    assert (tmp_path / "0.75" / "brake" / "wheel_speeds.png").exists()


def test_too_little_front_brake_leaves_the_fronts_rolling_and_fails(vehicle):
    # 600 N m of brake torque at 30 % front: about 770 N at the front axle against some
    # 1.6 kN of front grip (the plant's axle locks when the demand exceeds mu Fz), while the
    # rear asks for 1.8 kN of about 1.2 kN: the rears lock, the fronts roll to the stop.
    setup = vehicle.setup.with_values({"brake_balance_front": 0.30})
    backend = PlantBackend(brake_torque_nm=600.0)
    summary = run_event("brake", vehicle.with_setup(setup), quick=True, backend=backend).summary
    assert summary["stopped"], summary
    assert summary["lock_time_s"]["fl"] is None and summary["lock_time_s"]["fr"] is None
    assert summary["lock_time_s"]["rl"] is not None and summary["lock_time_s"]["rr"] is not None
    assert summary["all_locked"] is False and summary["passed"] is False
    assert "not every wheel locked (fl, fr did not)" in summary["reason"]


def test_a_wheel_slowed_to_a_stop_with_the_car_is_not_locked(vehicle):
    # 300 N m of brake torque stays below the grip of both axles: every wheel rolls
    # (spin = v / R) down to the stop, and its slowing with the car is no lock.
    backend = PlantBackend(brake_torque_nm=300.0)
    summary = run_event("brake", vehicle, quick=True, backend=backend).summary
    assert summary["stopped"], summary
    assert summary["lock_time_s"] == dict.fromkeys(("fl", "fr", "rl", "rr"))


def test_acceleration_time_is_taken_between_the_photocells(vehicle):
    backend = PlantBackend()
    report = run_event("acceleration", vehicle, backend=backend)
    (run,) = backend.outputs
    summary, trace = report.summary, run.trace
    assert summary["passed"], summary["reason"]
    assert summary["shift_times_s"] == pytest.approx(run.driver.shift_times_s, abs=1e-4)
    start = trace["time_s"][trace["distance_m"] >= 0.3][0]
    finish = trace["time_s"][trace["distance_m"] >= 75.0][0]
    assert summary["time_s"] == pytest.approx(finish - start, abs=0.011)  # one driver step
    assert summary["peak_long_acc_raw_g"] * G == pytest.approx(trace["ax_m_per_s2"].max())
    assert 0.0 < summary["peak_long_acc_g"] <= summary["peak_long_acc_raw_g"]


@pytest.mark.slow  # the skidpad speed search on the plant
def test_skidpad_lateral_acceleration_is_v2_over_r(vehicle, tmp_path, monkeypatch):
    """The plant's steady circle, and the figure's title names the car and its set-up."""
    titles = []
    draw = skidpad_module.skidpad_plot
    monkeypatch.setattr(skidpad_module, "skidpad_plot",
                        lambda *a, **k: titles.append(k["title"]) or draw(*a, **k))  # fmt: skip
    report = run_event("skidpad", vehicle, quick=True, backend=PlantBackend())
    report.save(tmp_path / "skidpad")
    assert titles and titles[0].startswith(f"Skidpad, {vehicle.name} / {vehicle.setup.name}:\n")
    summary = report.summary
    assert summary["passed"], summary["reason"]
    radius = Skidpad().radius_m
    speed = summary["speed_kph"] * KPH
    assert summary["lat_acc_g"] == pytest.approx(summary["v2_over_r_g"], rel=0.02)
    assert summary["lat_acc_g"] * G == pytest.approx(speed**2 / radius, rel=0.02)
    assert summary["circle_time_s"] == pytest.approx(2 * math.pi * radius / speed, rel=0.02)
    runs = summary["search"]["runs"]
    assert any(not run["stable"] for run in runs) and any(run["stable"] for run in runs)
    limit = summary["search"]["limit_speed_kph"]
    assert all(run["stable"] == (run["entry_speed_kph"] <= limit) for run in runs)
    assert (tmp_path / "skidpad" / "skidpad.png").exists()


def test_skidpad_without_grip_reports_no_stable_speed(vehicle, tmp_path):
    report = run_event("skidpad", vehicle, quick=True, backend=PlantBackend(friction=0.2))
    report.save(tmp_path / "skidpad")
    summary = json.loads((tmp_path / "skidpad" / "summary.json").read_text())
    assert summary["passed"] is False and "no stable speed" in summary["reason"]
    assert summary["circle_time_s"] is None and summary["search"]["runs"]
    assert report.summary["passed"] is False
    # the car ran and lost the line at every speed: failed, not an error
    assert report.status is Status.FAILED and summary["status"] == "failed"


def test_step_steer_k_us_is_the_slope_minus_l_g_over_v2(vehicle):
    report = run_event("step-steer", vehicle, quick=True, backend=PlantBackend(),
                       tau_s=PLANT_STEERING_RATIO)  # fmt: skip
    summary = report.summary
    assert summary["passed"], summary["reason"]
    points = summary["points"]
    assert len(points) == 5  # the quick series
    speed = summary["fit_speed_kph"] * KPH
    l_g_v2 = vehicle.wheelbase_m * G / speed**2
    assert summary["k_us_rad_per_g"] == pytest.approx(summary["slope_rad_per_g"] - l_g_v2)
    # its own points: the least-squares line over the linear points
    linear = points[: summary["linear_points"]]
    xs = np.array([p["lat_acc_g"] for p in linear])
    ys = np.radians([p["steer_deg"] for p in linear])
    slope = np.sum((xs - xs.mean()) * (ys - ys.mean())) / np.sum((xs - xs.mean()) ** 2)
    assert summary["slope_rad_per_g"] == pytest.approx(slope)
    assert summary["k_us_rad_per_g"] > 0.0  # the plant's stiffer rear axle: understeer
    assert all(p["speed_kph"] == pytest.approx(50.0, abs=0.5) for p in points)  # held speed


def test_step_steer_front_steer_is_tau_s_times_the_steering_wheel_angle(vehicle):
    # docs/procedures.md: delta_p = tau_s x steering-wheel angle, so the fitted slope scales
    # with the tau_s given (the same steady states); the plant gives no road-wheel angles
    slopes = {}
    for tau_s in (PLANT_STEERING_RATIO, 1.1 * PLANT_STEERING_RATIO):
        summary = run_event("step-steer", vehicle, quick=True, backend=PlantBackend(),
                            tau_s=tau_s).summary  # fmt: skip
        assert summary["tau_s"] == tau_s
        assert summary["k_us_road_wheel_rad_per_g"] is None
        point = summary["points"][0]
        assert point["steer_deg"] == pytest.approx(tau_s * point["steering_wheel_deg"])
        slopes[tau_s] = summary["slope_rad_per_g"]
    assert slopes[1.1 * PLANT_STEERING_RATIO] == pytest.approx(1.1 * slopes[PLANT_STEERING_RATIO])


def test_step_steer_keeps_only_steps_that_reached_a_steady_state(vehicle):
    # A yaw-rate band no real response settles into: every step ends on its time limit,
    # so none of them is a steady state and no gradient may be fitted from them.
    unsettled = dataclasses.replace(
        StepSteerSeries().quick(), steady_tolerance_deg_per_s=1e-9, max_time_s=2.5
    )
    report = run_event("step-steer", vehicle, procedure=unsettled, backend=PlantBackend(),
                       tau_s=PLANT_STEERING_RATIO)  # fmt: skip
    assert report.summary["points"] == []
    assert report.summary["passed"] is False
    assert report.summary["k_us_rad_per_g"] is None


@pytest.mark.slow  # every event on the plant
def test_events_run_all_in_order_and_write_every_summary(vehicle, tmp_path):
    messages = []
    reports = run_all(vehicle, quick=True, backend=NoTiltPlant(), progress=messages.append,
                      on_outcome=lambda name, outcome: outcome.save(tmp_path / name))  # fmt: skip
    assert list(reports) == ["tilt", "brake", "acceleration", "ackermann", "skidpad",
                             "step-steer"]  # fmt: skip
    for name in reports:
        assert (tmp_path / name / "summary.json").exists()
    assert reports["tilt"].summary["passed"] is False  # the plant has no tilting platform
    assert reports["tilt"].status is Status.ERROR  # nor normal forces: the test cannot run
    tau = reports["ackermann"].summary["tau_s"]
    assert reports["step-steer"].summary["steer_source"].startswith(f"tau_s = {tau:.4f}")
    assert any("skidpad" in m for m in messages)


def test_a_model_failure_is_reported_and_what_was_computed_still_written(vehicle, tmp_path):
    backend = DivergingPlant()
    report = run_event("brake", vehicle, quick=True, backend=backend)
    report.save(tmp_path / "brake")
    summary = json.loads((tmp_path / "brake" / "summary.json").read_text())
    assert summary["passed"] is False and "diverged" in summary["reason"]
    assert report.status is Status.ERROR and summary["status"] == "error"
    assert summary["model_errors"] == [backend.outputs[0].error]
    assert (tmp_path / "brake" / "driver_trace.csv").exists()
    assert summary["all_locked"] is False  # the stop was never reached
