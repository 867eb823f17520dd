"""The full multibody model of the car on Exudyn: the only package that imports Exudyn.

Importing this package is cheap: the names below load their modules (and Exudyn) on first
use. Frame: ground frame, ISO 8855 axes (see :mod:`fsae_mbs.mbs.road`). SI units.

Public API::

    build_model(vehicle, road=None, ...) -> Model
    solve_static(vehicle, road=None, speed_m_per_s=0.0, ...) -> StaticEquilibrium
    Simulation(vehicle, driver, settings=SimulationSettings()).run() -> Result
    SimulationSettings(step_s=..., end_time_s=..., road=..., initial_speed_m_per_s=...)
    FlatRoad(), TiltingPlatform(...), Kerb(...), Road (protocol)
    CHANNELS: every result channel name
"""

from __future__ import annotations

from fsae_mbs._lazy import lazy_names

_EXPORTS = {
    "build_model": "fsae_mbs.mbs.builder",
    "Model": "fsae_mbs.mbs.builder",
    "arb_coupling_rate": "fsae_mbs.mbs.builder",
    "solve_static": "fsae_mbs.mbs.static",
    "run_static": "fsae_mbs.mbs.static",
    "spring_preloads": "fsae_mbs.mbs.static",
    "StaticEquilibrium": "fsae_mbs.mbs.static",
    "Simulation": "fsae_mbs.mbs.simulation",
    "CHANNELS": "fsae_mbs.mbs.channels",
    "channel_names": "fsae_mbs.mbs.channels",
    "SimulationSettings": "fsae_mbs.mbs.settings",
    "FlatRoad": "fsae_mbs.mbs.road",
    "TiltingPlatform": "fsae_mbs.mbs.road",
    "Kerb": "fsae_mbs.mbs.road",
    "Road": "fsae_mbs.mbs.road",
}

__all__ = sorted(_EXPORTS)


__getattr__, __dir__ = lazy_names(__name__, _EXPORTS)
