"""Drivers: mini-event controls, end conditions, aborts, path and speed controllers.

No Exudyn here: a driver sees only :class:`~fsae_mbs.drivers.interface.VehicleState`.
"""

from fsae_mbs.drivers.aborts import (
    Abort,
    LeftPathAbort,
    SignalAbort,
    SpinAbort,
    SteeringLockAbort,
    WheelLiftAbort,
)
from fsae_mbs.drivers.conditions import EndCondition, time_over
from fsae_mbs.drivers.controls import CHANNELS, Constant, Machine, Ramp, Step
from fsae_mbs.drivers.driver import (
    DriverTuning,
    MiniEventDriver,
    MiniEventRecord,
    Outcome,
    steering_ratio_estimate,
)
from fsae_mbs.drivers.event_file import load_event
from fsae_mbs.drivers.interface import Driver, DriverInputs, VehicleState
from fsae_mbs.drivers.mini_event import HOLD, Event, MiniEvent, Road
from fsae_mbs.drivers.path import Path, Projection, Segment
from fsae_mbs.drivers.path_follower import PathFollower, PathFollowerTuning
from fsae_mbs.drivers.shifting import ShiftPlan, UpShifter
from fsae_mbs.drivers.speed_controller import SpeedController, SpeedControllerTuning

__all__ = [
    "CHANNELS", "HOLD", "Abort", "Constant", "Driver", "DriverInputs", "DriverTuning",
    "EndCondition", "Event", "LeftPathAbort", "Machine", "MiniEvent", "MiniEventDriver",
    "MiniEventRecord", "Outcome", "Path", "PathFollower", "PathFollowerTuning", "Projection",
    "Ramp", "Road", "Segment", "ShiftPlan", "SignalAbort", "SpeedController",
    "SpeedControllerTuning", "SpinAbort", "SteeringLockAbort", "Step", "UpShifter",
    "VehicleState", "WheelLiftAbort",
    "load_event", "steering_ratio_estimate", "time_over",
]  # fmt: skip
