"""What an event declares: one :class:`EventDefinition` per event module, named ``EVENT``.

An event module holds what is its own - its procedure (a frozen dataclass), its analysis
(summary figures from the run), its verdict, its key figures and plots - and declares them
in ``EVENT``; :mod:`fsae_mbs.events.runner` does the rest for every event alike (procedure
choice and quick variant, road friction, driving on the backend, base summary, Outcome).
The package's events and a team's own are registered the same way, by an entry point of
group ``fsae_mbs.events`` naming the module (docs/event_files.md, Your own event package).

The procedure class offers ``quick()`` (its quick variant), ``event(vehicle)`` (the
:class:`~fsae_mbs.drivers.Event` to drive), ``end_time_s`` (how long the model may run, s)
and the field ``road_friction`` (None: the vehicle's road).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from fsae_mbs.errors import InputError
from fsae_mbs.events import runner

if TYPE_CHECKING:
    from fsae_mbs.events.runner import EventRun, Verdict
    from fsae_mbs.result import Outcome

#: The suites: the FSAE tests (``fsae-mbs events`` runs them) and the extra manoeuvres.
SUITES = ("fsae", "manoeuvre")
#: Order of an event that declares none: after every event of the package.
LAST = 1000


@dataclass(frozen=True)
class Input:
    """A run option of an event taken from an earlier event's summary."""

    option: str  #: keyword of the event's run options
    event: str  #: the earlier event
    key: str  #: the key of its summary


@dataclass(frozen=True)
class EventDefinition:
    """One event: its name, its procedure and the parts of its analysis.

    Parameters
    ----------
    name : str
        The event's name on the command line (``fsae-mbs event NAME``).
    title : str
        One line for ``fsae-mbs event --help``.
    procedure : type
        The procedure's frozen dataclass; ``procedure()`` is the default.
    analysis : callable
        ``analysis(run) -> dict``: the summary figures from the :class:`EventRun`'s
        outputs, in the order the summary lists them.
    key_figures : callable
        ``key_figures(summary) -> str``: the event's line of the events table.
    verdict : callable, optional
        ``verdict(verdict, summary, run) -> Verdict``: the event's status and reason from
        its figures, given how the drive ended (default: how the drive ended).
    plots : callable, optional
        ``plots(outcome, folder, **plot_arguments) -> list of Path``, a module-level
        function (it travels with the Outcome).
    plot_arguments : callable, optional
        ``plot_arguments(run) -> dict``: the keywords of ``plots`` taken from the run.
    progress_line : callable, optional
        ``progress_line(procedure) -> str``: what the event says as it starts.
    suite : str
        ``"fsae"`` (run by ``fsae-mbs events``) or ``"manoeuvre"`` (run one by one).
    order : int
        Place in the listings and in the FSAE run, ascending (the package's FSAE tests
        hold 10-60, its manoeuvres 110-160; an event without one comes after them, so
        that a plug-in's event never moves them).
    inputs : tuple of Input
        Run options taken from earlier events of the run (step-steer's tau_s).
    options : tuple of str
        The event's own run options (``tau_s``, ``tuning``), None unless given.
    drive : callable, optional
        ``drive(run)``: the drives of a procedure that is more than one run (the
        skidpad's limit search), each through ``run.drive``; default one drive of
        ``procedure.event(vehicle)`` for ``procedure.end_time_s``.
    tuning : callable, optional
        ``tuning(procedure) -> DriverTuning`` of the drivers (default their own).
    output_interval_s : float, optional
        How often the model records, s (default the backend's).
    """

    name: str
    title: str
    procedure: type
    analysis: Callable[[EventRun], dict]
    key_figures: Callable[[dict], str]
    verdict: Callable[[Verdict, dict, EventRun], Verdict] | None = None
    plots: Callable[..., list] | None = None
    plot_arguments: Callable[[EventRun], dict] | None = None
    progress_line: Callable[[object], str] | None = None
    suite: str = "manoeuvre"
    order: int = LAST
    inputs: tuple[Input, ...] = ()
    options: tuple[str, ...] = ()
    drive: Callable[[EventRun], None] | None = None
    tuning: Callable[[object], object] | None = None
    output_interval_s: float | None = None

    def __post_init__(self):
        if self.suite not in SUITES:
            raise InputError(f"suite {self.suite!r} is none of {SUITES}", key=self.name)
        missing = [needed.option for needed in self.inputs if needed.option not in self.options]
        if missing:
            raise InputError(f"inputs {missing} are not among its options", key=self.name)

    @property
    def takes_event_files(self) -> bool:
        """Whether an event file can replace its event (one drive, no drive hook)."""
        return self.drive is None

    def run(
        self,
        vehicle,
        procedure=None,
        *,
        quick: bool = False,
        backend=None,
        progress: runner.Progress = runner.quiet,
        **options,
    ) -> Outcome:
        """Run the event on ``vehicle`` (see :func:`fsae_mbs.events.runner.run`)."""
        return runner.run(
            self, vehicle, procedure, quick=quick, backend=backend, progress=progress, **options
        )
