"""Minimum-lap-time optimal control: a double-track car model solved by CasADi and IPOPT.

The car is a :class:`~fsae_mbs.ocp.car.CarModel` (its numbers, tyre forces, suspension
meta-models and aero map as objects; :func:`~fsae_mbs.ocp.car.car_from_vehicle` builds the
one of an FSAE vehicle). Frames and units: as :mod:`fsae_mbs.ocp.problem`.

Quick use::

    from fsae_mbs import load_vehicle
    from fsae_mbs.ocp import run_ocp
    from fsae_mbs.track import load_track

    track = load_track("tests/data/tracks/amz_fssim_FSG_centreline.csv")
    outcome = run_ocp(load_vehicle("vehicles/fsae_reference"), track)
    outcome.status, outcome.summary["lap_time_s"]
"""

from fsae_mbs._lazy import lazy_names

#: Public names and their modules, loaded on first use (CasADi is heavy).
_EXPORTS = {
    "AeroMap": "fsae_mbs.ocp.aero",
    "load_aero_map": "fsae_mbs.ocp.aero",
    "AxleMetaModel": "fsae_mbs.ocp.metamodel",
    "QuadraticFit": "fsae_mbs.ocp.metamodel",
    "fit_axle_metamodel": "fsae_mbs.ocp.metamodel",
    "CarModel": "fsae_mbs.ocp.car",
    "DoubleTrackCar": "fsae_mbs.ocp.car",
    "Pac2002Forces": "fsae_mbs.ocp.car",
    "car_from_vehicle": "fsae_mbs.ocp.car",
    "fit_metamodels": "fsae_mbs.ocp.car",
    "MinimumLapTimeProblem": "fsae_mbs.ocp.problem",
    "OcpResult": "fsae_mbs.ocp.result",
    "OcpSettings": "fsae_mbs.ocp.settings",
    "OcpSolveError": "fsae_mbs.ocp.result",
    "StaticParameterBounds": "fsae_mbs.ocp.settings",
    "solve_min_lap_time": "fsae_mbs.ocp.problem",
    "run_ocp": "fsae_mbs.ocp.run",
}
__getattr__, __dir__ = lazy_names(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)
