"""The FSAE tests and manoeuvres: one module per event, declaring its procedure, analysis,
verdict, key figures and plots in ``EVENT`` (:mod:`~fsae_mbs.events.definition`); the one
runner that runs them (:mod:`~fsae_mbs.events.runner`), their registry (entry points), the
backends they run on and the limit-speed search.

Cheap to import (names load on first use): the full-vehicle model (Exudyn) loads only
when an event runs on it. ``run_event(name, vehicle, ...)`` and ``run_all(vehicle, ...)``
return :class:`~fsae_mbs.result.Outcome` objects; ``outcome.save(folder)`` writes them.
"""

from __future__ import annotations

from fsae_mbs._lazy import lazy_names

#: Public names and the module that holds each.
_LAZY = {
    "EVENTS": "fsae_mbs.events.registry",
    "NAMES": "fsae_mbs.events.registry",
    "run_event": "fsae_mbs.events.registry",
    "run_all": "fsae_mbs.events.registry",
    "EventDefinition": "fsae_mbs.events.definition",
    "Input": "fsae_mbs.events.definition",
    "FullModelBackend": "fsae_mbs.events.backend",
    "RunOutput": "fsae_mbs.events.backend",
    "TiltTest": "fsae_mbs.events.tilt",
    "BrakeTest": "fsae_mbs.events.brake",
    "AccelerationEvent": "fsae_mbs.events.acceleration",
    "Skidpad": "fsae_mbs.events.skidpad",
    "AckermannTest": "fsae_mbs.events.ackermann",
    "StepSteerSeries": "fsae_mbs.events.step_steer",
    "select_gear": "fsae_mbs.events.procedure",
    "SearchOutcome": "fsae_mbs.events.search",
    "SearchRun": "fsae_mbs.events.search",
    "limit_speed_search": "fsae_mbs.events.search",
}

__all__ = sorted(_LAZY)

__getattr__, __dir__ = lazy_names(__name__, _LAZY)
