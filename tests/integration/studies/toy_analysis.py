"""A toy analysis for the study-engine tests: an analytic function of the set-up, with
switches that make a case raise, hang or kill its own worker process."""

from __future__ import annotations

import math
import os
import signal
import time

from fsae_mbs.errors import SimulationError
from fsae_mbs.result import Outcome, Status


def score(camber_deg: float, pressure_kpa: float) -> float:
    """The toy's metric: a bowl with its minimum at -1.2 deg and 83 kPa (of the test levels
    camber -1 deg and 90 kPa come closest)."""
    return (camber_deg + 1.2) ** 2 + ((pressure_kpa - 83.0) / 10.0) ** 2


def toy(vehicle, fail_at=None, hang_at=None, kill_at=None, kill_once_file=None, sleep_s=0.0):
    """``score`` of the front camber and pressure; ``*_at`` a camber (deg) where the case
    raises, hangs or kills its process (once only, with ``kill_once_file``)."""
    camber = math.degrees(vehicle.setup.front.static_camber_rad)
    pressure = vehicle.setup.front.tyre_pressure_pa / 1000.0
    time.sleep(sleep_s)
    if fail_at is not None and math.isclose(camber, fail_at):
        raise SimulationError("toy solver diverged", time_s=0.25)
    if hang_at is not None and math.isclose(camber, hang_at):
        time.sleep(600)
    if kill_at is not None and math.isclose(camber, kill_at) and _first(kill_once_file):
        os.kill(os.getpid(), signal.SIGKILL)
    summary = {"score": score(camber, pressure), "camber_deg": camber, "ok": True}
    return Outcome.for_vehicle("toy", vehicle, Status.PASSED, "toy done", summary=summary)


def _first(marker) -> bool:
    """True for the first caller to claim ``marker`` (a file created atomically: two
    workers reaching a kill case at once must not both die), or without a marker."""
    if marker is None:
        return True
    try:
        os.close(os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
    except FileExistsError:
        return False
    return True


def trade_off(camber_deg: float, pressure_kpa: float, lever_m: float, clicks: int):
    """Two smooth objectives that trade off (the optimisation tests): ``grip`` is best at
    -2 deg and 60 kPa, ``wear`` at 0 deg and 100 kPa; the lever and the clicks add a
    small smooth term and a step; ``grip_copy`` is a monotone function of ``grip``."""
    grip = (camber_deg + 2.0) ** 2 + ((pressure_kpa - 60.0) / 20.0) ** 2 + 40.0 * lever_m
    wear = camber_deg**2 + ((pressure_kpa - 100.0) / 20.0) ** 2 + 0.05 * clicks
    return {"grip": 1.0 + grip, "wear": 1.0 + wear, "grip_copy": (1.0 + grip) ** 3}


def toy_trade_off(vehicle):
    """``trade_off`` of the front camber, pressure, anti-roll lever and bump clicks."""
    front = vehicle.setup.front
    summary = trade_off(
        math.degrees(front.static_camber_rad),
        front.tyre_pressure_pa / 1000.0,
        front.arb_rocker_lever_m,
        front.damper_clicks.bump_low,
    )
    return Outcome.for_vehicle("toy", vehicle, Status.PASSED, "toy done", summary=summary)
