"""Vehicle data: frozen dataclasses, no Exudyn. Frame ISO 8855, SI units."""

from fsae_mbs.vehicle.differential import Differential
from fsae_mbs.vehicle.setup import AxleSetup, DamperClicks, Setup
from fsae_mbs.vehicle.vehicle import (
    AXLES,
    CORNER_CODES,
    CORNERS,
    SIDES,
    Aero,
    AntiRollBar,
    AxleSuspension,
    Brakes,
    DamperCurves,
    EndStops,
    FourSlopeDamper,
    Hardpoint,
    MassProperties,
    Powertrain,
    Steering,
    Vehicle,
)

__all__ = [
    "AXLES", "CORNERS", "CORNER_CODES", "SIDES", "Aero", "AntiRollBar", "AxleSetup",
    "AxleSuspension", "Brakes", "DamperClicks", "DamperCurves", "Differential", "EndStops",
    "FourSlopeDamper", "Hardpoint", "MassProperties", "Powertrain", "Setup", "Steering",
    "Vehicle",
]  # fmt: skip
