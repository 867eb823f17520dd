"""Quasi-static lap simulation: the car's g-g-v envelope, forward and backward passes.

Nothing here imports Exudyn. Frame: ISO 8855 vehicle axes along a track centreline
(see :mod:`fsae_mbs.track`); SI units.

Quick use::

    from fsae_mbs import load_vehicle
    from fsae_mbs.lapsim import build_envelope, run_lap, simulate_lap
    from fsae_mbs.track import load_track

    car, track = load_vehicle("vehicles/fsae_reference"), load_track("tracks/fsae_autocross.csv")
    run_lap(car, track).summary["lap_time_s"]                  # the Outcome
    result = simulate_lap(build_envelope(car), track)          # the lower-level LapResult
    result.lap_time_s, result.speed_m_per_s, result.channels["fz_fl_n"]
"""

from fsae_mbs._lazy import lazy_names

#: Public names and their modules, loaded on first use (the envelope pulls in SciPy's
#: interpolation, which the ``fsae-mbs`` parser must not pay for).
_EXPORTS = {
    "GGVEnvelope": "fsae_mbs.lapsim.envelope",
    "build_envelope": "fsae_mbs.lapsim.envelope",
    "LapResult": "fsae_mbs.lapsim.lap",
    "run_lap": "fsae_mbs.lapsim.lap",
    "simulate_lap": "fsae_mbs.lapsim.lap",
    "steady_state_cornering_speed": "fsae_mbs.lapsim.lap",
    "QuasiStaticCar": "fsae_mbs.lapsim.car",
    "AxleSummary": "fsae_mbs.lapsim.suspension",
    "SuspensionSummary": "fsae_mbs.lapsim.suspension",
}
__getattr__, __dir__ = lazy_names(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)
