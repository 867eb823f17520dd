"""A user's event file run as an event (docs/event_files.md): ``fsae-mbs event FILE.toml``.

The file (read by :func:`fsae_mbs.drivers.load_event`) gives the manoeuvre; its
``analysis`` key says what reads the run:

- ``"generic"`` (the default): passed when the event completed; the summary holds the end
  reason, the times and distance, the peaks of speed, accelerations, yaw rate, side-slip
  and steering, the steady end values (means over the last second of the last mini-event
  played), the mini-event log and, from the model, the extreme normal forces; one plot of
  speed and the main channels against time.
- the name of a registered event of one drive (``"brake"``, ``"j-turn"``, ...): that
  event run with its default procedure (or quick variant) and analysis, the file's event
  played in place of the event's own. Its analysis finds the phases by mini-event name,
  so the file keeps the names of the shipped file it was copied from (``events/*.toml``).

Either way the file is checked whole before anything runs (its signals against the
model's channels, its analysis against :func:`analyses`), and the run goes through the
one event runner (:mod:`fsae_mbs.events.runner`): the generic analysis is
:data:`GENERIC`, with the file's event as its procedure.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import Event, MiniEventDriver, load_event
from fsae_mbs.drivers.event_file import run_options
from fsae_mbs.errors import InputError, did_you_mean
from fsae_mbs.events import bend, registry
from fsae_mbs.events import channels as ch
from fsae_mbs.events.backend import FullModelBackend
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.runner import EventRun, Progress, quiet
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH, G

#: The generic summary's steady end values: means over this long at the end of the last
#: mini-event played (all of it when shorter), s.
STEADY_WINDOW_S = 1.0


def run_file(
    file: str | Path,
    vehicle,
    *,
    quick: bool = False,
    backend=None,
    progress: Progress = quiet,
    road_friction: float | None = None,
) -> Outcome:
    """Run the event of ``file`` on ``vehicle`` and analyse it as the file says.

    Parameters
    ----------
    road_friction : float, optional
        Replaces the file's ``[road] friction_scale`` (the CLI's ``--road-friction``).
    quick : bool
        Only for a registered analysis: its quick variant's numbers (the file's event
        is played as written).
    """
    file = Path(file)
    backend = backend or FullModelBackend()
    event = load_event(file, vehicle, model_channels(backend))
    options = run_options(file)
    analysis = checked_analysis(options["analysis"], file)
    if road_friction is not None:
        road = dataclasses.replace(event.road, friction_scale=road_friction)
        event = dataclasses.replace(event, road=road)
    end_time_s = options["end_time_s"] or sum(m.max_duration_s for m in event.mini_events)
    progress(f"{event.name}: from {file.name}, analysis {analysis}")
    if analysis == "generic":
        outcome = run_generic(event, vehicle, end_time_s, backend, quick)
    else:
        played = PlayFileEvent(event, backend, end_time_s)
        outcome = registry.run_event(analysis, vehicle, quick=quick, backend=played,
                                     progress=progress)  # fmt: skip
    outcome.summary.update(event_file=str(file), event_name=event.name,
                           description=event.description)  # fmt: skip
    return outcome


def model_channels(backend) -> tuple[str, ...]:
    """The result channels of the model ``backend`` runs: its ``channel_names()``, else
    the full model's (the event files are written for it; a stand-in gives fewer)."""
    names = getattr(backend, "channel_names", None)
    return tuple(names() if names is not None else FullModelBackend.channel_names())


def analyses() -> tuple[str, ...]:
    """Every ``analysis`` an event file may name: ``"generic"`` and each registered event
    of one drive (a plug-in's too; not the skidpad, whose limit search is several)."""
    own = (name for name in registry.NAMES if registry.definition(name).takes_event_files)
    return ("generic", *own)


def checked_analysis(name: str, file: Path) -> str:
    """``name`` when it is one of :func:`analyses`, else the InputError of the file's key
    ``analysis`` with the nearest name."""
    known = analyses()
    if name in known:
        return name
    why = "its drives are several: no file replaces them; " if name in registry.NAMES else ""
    hint = did_you_mean(name, known)
    raise InputError(f"'{name}' is not an analysis{hint} ({why}known: {', '.join(known)})",
                     file=file, key="analysis")  # fmt: skip


class PlayFileEvent:
    """A backend that plays the file's event in place of the one a registered event built
    (same vehicle and backend; the driver is made afresh for the file's event)."""

    def __init__(self, event: Event, backend, end_time_s: float):
        self.event, self.backend, self.end_time_s = event, backend, end_time_s

    def __call__(self, vehicle, event, driver, end_time_s, output_interval_s=None):
        """Play the file's event for the file's end time (the registered event's ``event``,
        ``driver`` and ``end_time_s`` are not used)."""
        own = MiniEventDriver.for_vehicle(self.event, vehicle)
        return self.backend(vehicle, self.event, own, self.end_time_s,
                            output_interval_s=output_interval_s)  # fmt: skip


@dataclass(frozen=True)
class FileEvent:
    """A file's event as a procedure: played as written (also in the quick variant), on
    the file's road, for the file's end time."""

    played: Event
    end_time_s: float
    road_friction: float | None = None  #: None: the vehicle's road

    def quick(self) -> FileEvent:
        return self

    def event(self, vehicle=None) -> Event:
        return self.played


def run_generic(event: Event, vehicle, end_time_s: float, backend, quick: bool) -> Outcome:
    """Drive ``event``; passed when it completed; the generic summary and plot."""
    procedure = FileEvent(event, end_time_s, event.road.friction_scale)
    generic = dataclasses.replace(GENERIC, name=event.name)
    return generic.run(vehicle, procedure, quick=quick, backend=backend)


def generic_analysis(run: EventRun) -> dict:
    """The analysis's name, the file's description and :func:`generic_figures`."""
    description = run.procedure.played.description
    return {"analysis": "generic", "description": description, **generic_figures(run.output)}


def generic_figures(output) -> dict:
    """End reason and time, distance, peaks of the motion and inputs, the steady end
    values (:func:`steady_end`), the mini-event log and the extreme normal forces (units
    in the keys)."""
    trace = output.trace
    outcome = output.driver.outcome
    peak = lambda key, factor=1.0: float(np.max(np.abs(trace[key])) * factor)  # noqa: E731
    values = {
        "end_reason": None if outcome is None else outcome.reason,
        "completed": bool(outcome and outcome.completed),
        "end_time_s": float(trace["time_s"][-1]),
        "distance_m": float(trace["distance_m"][-1] - trace["distance_m"][0]),
        "max_speed_kph": peak("speed_m_per_s") / KPH,
        "end_speed_kph": float(trace["speed_m_per_s"][-1] / KPH),
        "max_lat_acc_g": peak("ay_m_per_s2") / G,
        "max_long_acc_g": float(np.max(trace["ax_m_per_s2"]) / G),
        "max_deceleration_g": float(-np.min(trace["ax_m_per_s2"]) / G),
        "max_yaw_rate_deg_per_s": peak("yaw_rate_rad_per_s", 180.0 / np.pi),
        "max_side_slip_deg": peak("side_slip_rad", 180.0 / np.pi),
        "max_steering_wheel_deg": peak("steering_wheel_rad", 180.0 / np.pi),
        "max_path_offset_m": peak("path_offset_m"),
        **steady_end(trace, output.driver.log),
        "mini_events": [
            {
                "name": r.name,
                "start_time_s": r.start_time_s,
                "end_time_s": r.end_time_s,
                "end_reason": r.end_reason,
            }
            for r in output.driver.log
        ],  # fmt: skip
    }
    model = output.channels
    loads = None if not model or ch.TIME not in model else bend.normal_loads(model, model[ch.TIME])
    for code in ch.CODES:
        values[f"max_fz_{code}_n"] = None if loads is None else float(np.max(loads[code]))
        values[f"min_fz_{code}_n"] = None if loads is None else float(np.min(loads[code]))
    return values


def steady_end(trace, log) -> dict:
    """Means over the last :data:`STEADY_WINDOW_S` of the last mini-event played (all of it
    when shorter) of speed, lateral acceleration, yaw rate, side-slip and steering-wheel
    angle (:func:`fsae_mbs.events.bend.steady_figures`), with the window they cover:
    ``steady_from_s``, ``steady_to_s`` and ``steady_over`` in words.

    Parameters
    ----------
    trace : mapping of str -> ndarray
        The driver's trace (SI).
    log : list of MiniEventRecord
        The mini-events played, in order.
    """
    end_s = float(trace["time_s"][-1])
    last = log[-1] if log else None
    start_s = float(trace["time_s"][0]) if last is None else last.start_time_s
    window_s = min(STEADY_WINDOW_S, end_s - start_s)
    where = "the run" if last is None else f"mini-event '{last.name}'"
    return {
        "steady_over": f"the last {window_s:.2f} s of {where}",
        "steady_from_s": end_s - window_s,
        "steady_to_s": end_s,
        **bend.steady_figures(trace, end_s, window_s),
    }


def key_figures(summary: dict) -> str:
    """A user event's line of a table."""
    return (
        f"{number(summary.get('end_time_s'), '{:.2f}')} s, "
        f"{number(summary.get('distance_m'), '{:.1f}')} m, "
        f"max a_y {number(summary.get('max_lat_acc_g'), '{:.2f}')} g"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``event.png``: speed, inputs, yaw rate, side-slip, lateral acceleration (and the
    normal forces where the model gives them) against time, the mini-event starts marked."""
    log = outcome.summary.get("mini_events") or []
    marks = [record["start_time_s"] for record in log[1:]]
    return bend.motion_plot(outcome, folder, "event.png", outcome.name, marks, loads=True,
                            speed=True)  # fmt: skip


#: The generic analysis of an event file (named after the file's event when it runs).
GENERIC = EventDefinition(
    name="generic",
    title="a user's event file: end reason, times, peaks",
    procedure=FileEvent,
    analysis=generic_analysis,
    key_figures=key_figures,
    plots=write_plots,
)
