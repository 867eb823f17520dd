"""The one event runner: what every event does alike, around what its module declares.

:func:`run` takes an event's :class:`~fsae_mbs.events.definition.EventDefinition` and a
vehicle: it chooses the procedure (the given one or the default, its quick variant if
asked, on its own road or else the vehicle's), drives it with a
:class:`~fsae_mbs.drivers.MiniEventDriver` on a backend (the full model by default; once,
or through the event's drive hook), starts the summary with the keys every event has
(wall time included), adds the event's figures and verdict, and returns the
:class:`~fsae_mbs.result.Outcome`: status (passed / failed / error) with the reason beside
it, the JSON summary, the channel sets ``"driver_trace"`` and ``"result"`` (the model's)
and the plot writer. Computing writes no files; ``outcome.save(folder)`` does. Frames
ISO 8855; SI inside, units in key names.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial

from fsae_mbs.drivers import MiniEventDriver
from fsae_mbs.events.backend import FullModelBackend, RunOutput
from fsae_mbs.events.procedure import road_friction
from fsae_mbs.result import Outcome, Result, Status

Progress = Callable[[str], None]


def quiet(message: str) -> None:
    """The default progress reporter: says nothing."""


@dataclass
class EventRun:
    """One event being run: what its hooks read, and the drives so far.

    Attributes
    ----------
    procedure : object
        The procedure chosen (quick variant and road friction applied).
    options : dict
        The event's own run options by name (None where not given).
    outputs : list of RunOutput
        Every drive, in order.
    kept : RunOutput, optional
        The drive whose channels the Outcome keeps (None: the last).
    found : object
        What a drive hook found beyond its drives, for the analysis (the skidpad: its
        limit-speed search).
    """

    vehicle: object
    procedure: object
    quick: bool
    backend: object
    progress: Progress
    options: dict
    outputs: list[RunOutput] = field(default_factory=list)
    kept: RunOutput | None = None
    found: object = None

    @property
    def output(self) -> RunOutput | None:
        """The drive the Outcome keeps: ``kept``, else the last one (None before any)."""
        if self.kept is not None:
            return self.kept
        return self.outputs[-1] if self.outputs else None

    def drive(self, event, end_time_s: float, tuning=None, **backend_options) -> RunOutput:
        """Drive ``event`` once on the run's backend (see :func:`drive`) and keep the output."""
        output = drive(self.vehicle, event, end_time_s, self.backend, tuning, **backend_options)
        self.outputs.append(output)
        return output


def run(
    definition,
    vehicle,
    procedure=None,
    *,
    quick: bool = False,
    backend=None,
    progress: Progress = quiet,
    **options,
) -> Outcome:
    """Run the event ``definition`` declares on ``vehicle``.

    Parameters
    ----------
    procedure : object, optional
        The procedure to run (default ``definition.procedure()``).
    quick : bool
        Its quick variant (shorter, for checks).
    backend : callable, optional
        Runs one drive (:mod:`fsae_mbs.events.backend`); default the full model.
    progress : callable
        Gets the event's progress lines.
    **options
        The event's own run options (``definition.options``, e.g. ``tau_s``).

    Raises
    ------
    TypeError
        For an option the event does not take.
    """
    unknown = sorted(set(options) - set(definition.options))
    if unknown:
        own = ", ".join(definition.options) or "none"
        raise TypeError(f"event {definition.name!r} takes no option {unknown} (its own: {own})")
    procedure = chosen(procedure, definition.procedure, quick, vehicle)
    if definition.progress_line is not None:
        progress(definition.progress_line(procedure))
    given = {name: options.get(name) for name in definition.options}
    event_run = EventRun(vehicle, procedure, quick, backend, progress, given)
    if definition.drive is None:
        drive_once(event_run, definition)
    else:
        definition.drive(event_run)
    summary = base_summary(
        definition.name, vehicle, quick, event_run.outputs, procedure.road_friction
    )
    summary.update(definition.analysis(event_run))
    verdict = run_verdict(event_run.output)
    if definition.verdict is not None:
        verdict = definition.verdict(verdict, summary, event_run)
    return finish(
        definition.name, vehicle, summary, verdict, event_run.outputs,
        result_run=event_run.kept, plots=plot_writer(definition, event_run),
    )  # fmt: skip


def chosen(procedure, default: type, quick: bool, vehicle):
    """The procedure to run: ``procedure`` (``default()`` when None), quick variant if asked,
    on its own road or else the vehicle's."""
    procedure = procedure or default()
    procedure = dataclasses.replace(procedure, road_friction=road_friction(procedure, vehicle))
    return procedure.quick() if quick else procedure


def drive_once(event_run: EventRun, definition) -> None:
    """The one drive of a procedure: its event for its end time, with the definition's
    driver tuning and recording interval."""
    procedure = event_run.procedure
    tuning = None if definition.tuning is None else definition.tuning(procedure)
    interval = definition.output_interval_s
    recording = {} if interval is None else {"output_interval_s": interval}
    event_run.drive(procedure.event(event_run.vehicle), procedure.end_time_s, tuning, **recording)


def drive(vehicle, event, end_time_s, backend, tuning=None, **options) -> RunOutput:
    """One run of ``event`` on ``backend`` (the full model when None) by a mini-event driver."""
    driver = MiniEventDriver.for_vehicle(event, vehicle, tuning)
    return (backend or FullModelBackend())(vehicle, event, driver, end_time_s, **options)


def plot_writer(definition, event_run: EventRun):
    """The event's plot writer, with its arguments from the run bound (picklable)."""
    if definition.plots is None or definition.plot_arguments is None:
        return definition.plots
    return partial(definition.plots, **definition.plot_arguments(event_run))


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


# -- summary and outcome ---------------------------------------------------------------------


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
