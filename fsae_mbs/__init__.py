"""fsae_mbs: full-vehicle multibody simulation of Formula SAE cars on Exudyn.

The public API is flat and cheap to import: the vehicle data loads eagerly; everything
else (the tyre, the kinematics, the events, the multibody model, the lap simulation and
the optimal control)
loads on first use, so that ``import fsae_mbs`` never pays for Exudyn or CasADi.

Quick use::

    import fsae_mbs
    car = fsae_mbs.load_vehicle("vehicles/fsae_reference")
    fsae_mbs.axle_metrics(car, "front")["kpi_deg"]
    fsae_mbs.run_event("skidpad", car, quick=True).summary  # an Outcome: .status, .save()
    fsae_mbs.simulate_lap(car, fsae_mbs.load_track("tracks/fsae_autocross.csv")).lap_time_s
"""

from __future__ import annotations

from fsae_mbs._lazy import lazy_names
from fsae_mbs._version import __version__
from fsae_mbs.errors import AssemblyError, FsaeMbsError, InputError, SimulationError
from fsae_mbs.vehicle import Setup, Vehicle
from fsae_mbs.vehicle.folder import load_setup, load_vehicle

#: Names loaded on first use, and the module that holds each.
_LAZY = {
    "Pac2002Tyre": "fsae_mbs.tyre",
    "design_geometry": "fsae_mbs.kinematics",
    "axle_metrics": "fsae_mbs.kinematics",
    "CornerKinematics": "fsae_mbs.kinematics",
    "sweep_roll": "fsae_mbs.kinematics",
    "Simulation": "fsae_mbs.mbs",
    "SimulationSettings": "fsae_mbs.mbs",
    "solve_static": "fsae_mbs.mbs",
    "run_static": "fsae_mbs.mbs",
    "Result": "fsae_mbs.result",
    "Outcome": "fsae_mbs.result",
    "Status": "fsae_mbs.result",
    "run_event": "fsae_mbs.events.registry",
    "run_all": "fsae_mbs.events.registry",
    "load_track": "fsae_mbs.track",
    "simulate_lap": "fsae_mbs.lapsim",
    "build_envelope": "fsae_mbs.lapsim",
    "run_lap": "fsae_mbs.lapsim",
    "solve_min_lap_time": "fsae_mbs.ocp",
    "MinimumLapTimeProblem": "fsae_mbs.ocp",
    "run_ocp": "fsae_mbs.ocp",
}

__all__ = [
    "AssemblyError", "FsaeMbsError", "InputError", "Setup", "SimulationError", "Vehicle",
    "__version__", "load_setup", "load_vehicle", *sorted(_LAZY),
]  # fmt: skip


__getattr__, __dir__ = lazy_names(__name__, _LAZY)
