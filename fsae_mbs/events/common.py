"""What every event module shares: choosing the procedure, driving it on a backend, the
verdict and base summary, model channels resampled, and the :class:`~fsae_mbs.result.Outcome`
an event returns.

An event's ``run`` plays its mini-events with a :class:`~fsae_mbs.drivers.MiniEventDriver`
on a backend (the full model by default), computes its figures and returns an Outcome:
status (passed / failed / error) with the reason beside it, the JSON summary, the channel
sets ``"driver_trace"`` and ``"result"`` (the model's) and a plot writer. Computing writes
no files; ``outcome.save(folder)`` does. Frames ISO 8855; SI inside, units in key names.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fsae_mbs.drivers import MiniEventDriver
from fsae_mbs.events import channels as ch
from fsae_mbs.events.backend import FullModelBackend, RunOutput
from fsae_mbs.events.procedure import road_friction
from fsae_mbs.result import Outcome, Result, Status

Progress = Callable[[str], None]


def quiet(message: str) -> None:
    """The default progress reporter: says nothing."""


def chosen(procedure, default: type, quick: bool, vehicle):
    """The procedure to run: ``procedure`` (``default()`` when None), quick variant if asked,
    on its own road or else the vehicle's."""
    procedure = procedure or default()
    procedure = dataclasses.replace(procedure, road_friction=road_friction(procedure, vehicle))
    return procedure.quick() if quick else procedure


def drive(vehicle, event, end_time_s, backend, tuning=None, **options) -> RunOutput:
    """One run of ``event`` on ``backend`` (the full model when None) by a mini-event driver."""
    driver = MiniEventDriver.for_vehicle(event, vehicle, tuning)
    return (backend or FullModelBackend())(vehicle, event, driver, end_time_s, **options)


# -- verdict ---------------------------------------------------------------------------------


@dataclass
class Verdict:
    """An event's status and the reason for it, as the analysis finds them."""

    status: Status
    reason: str

    @property
    def passed(self) -> bool:
        return self.status is Status.PASSED

    def fail(self, reason: str) -> None:
        """The criterion is not met: a passed event fails for ``reason`` (a failed or
        errored one keeps its first reason)."""
        if self.passed:
            self.status, self.reason = Status.FAILED, reason

    def error(self, reason: str) -> None:
        """The analysis cannot be done (the model lacks what it needs): status error, with
        ``reason`` unless an earlier one stands."""
        if self.passed:
            self.reason = reason
        self.status = Status.ERROR


def run_verdict(run: RunOutput | None) -> Verdict:
    """How a run ended: error for a model error or a run that stopped before the event's
    end, failed for an event abort (the car spun, lifted a wheel, left the path), else
    passed; with the run's reason."""
    if run is None:
        return Verdict(Status.ERROR, "no run")
    outcome = run.driver.outcome
    if run.error:
        return Verdict(Status.ERROR, run.error)
    if outcome is None:
        why = f"the run ended at {run.simulated_time_s:.2f} s before the event completed"
        return Verdict(Status.ERROR, why)
    return Verdict(Status.PASSED if outcome.completed else Status.FAILED, outcome.reason)


def base_summary(name: str, vehicle, quick: bool, runs: list[RunOutput], road: float) -> dict:
    """The keys every event's summary starts with; ``status``, ``passed`` and ``reason`` are
    filled in by :func:`finish`."""
    return {
        "event": name,
        "vehicle": vehicle.name,
        "setup": vehicle.setup.name,
        "quick": quick,
        "road_friction": road,
        "status": None,
        "passed": None,
        "reason": None,
        "simulated_time_s": float(sum(run.simulated_time_s for run in runs)),
        "wall_time_s": float(sum(run.wall_time_s for run in runs)),
        "runs": len(runs),
    }


def finish(
    name: str,
    vehicle,
    summary: dict,
    verdict: Verdict,
    runs: list[RunOutput],
    *,
    result_run: RunOutput | None = None,
    plots=None,
) -> Outcome:
    """The event's Outcome: the verdict written into the summary, the model errors of every
    run, the channels of ``result_run`` (default: the last run)."""
    errors = [r.error for r in runs if r.error]
    if errors:
        summary["model_errors"] = errors
    summary.update(status=verdict.status.value, passed=verdict.passed, reason=verdict.reason)
    run = result_run or (runs[-1] if runs else None)
    return Outcome.for_vehicle(
        name, vehicle, verdict.status, verdict.reason,
        summary=summary, channels=channel_sets(run), plots=plots,
    )  # fmt: skip


def channel_sets(run: RunOutput | None) -> dict[str, Result]:
    """The run's channels as the files ``driver_trace.csv`` (the driver's trace) and
    ``result.csv`` (the model's result, with its metadata where the model gives one)."""
    if run is None:
        return {}
    sets = {"driver_trace": Result(run.trace)}
    if isinstance(run.result, Result):
        sets["result"] = run.result
    elif run.channels:
        sets["result"] = Result(run.channels)
    return sets


# -- channels ----------------------------------------------------------------------------------


def channels_at(model, names: dict[str, str], time_s: np.ndarray):
    """Model channels ``{key: name}`` resampled on ``time_s``; None when one is missing.

    ``model`` is the model's channels by name (a run's ``channels`` or an outcome's
    ``"result"`` set), or None.
    """
    if model is None or ch.TIME not in model or not all(n in model for n in names.values()):
        return None
    model_time = model[ch.TIME]
    return {key: np.interp(time_s, model_time, model[name]) for key, name in names.items()}


def channel_at(model, name: str, time_s: np.ndarray):
    """One model channel resampled on ``time_s``; None when the model has none of that name."""
    values = channels_at(model, {name: name}, time_s)
    return None if values is None else values[name]


def front_steer_deg(model, time_s: np.ndarray):
    """Mean front road-wheel angle (model channels) on ``time_s``, deg; None without them."""
    steer = channels_at(model, {code: ch.STEER_DEG[code] for code in ("fl", "fr")}, time_s)
    return None if steer is None else 0.5 * (steer["fl"] + steer["fr"])


def ms(time_s: float | None) -> float | None:
    """A time rounded to 0.1 ms (drops the float noise of summed steps)."""
    return None if time_s is None else round(float(time_s), 4)
