"""How an event reaches a vehicle model: a backend runs one event with one driver.

A backend is any callable ``backend(vehicle, event, driver, end_time_s,
output_interval_s=None) -> RunOutput`` (the interval: how often the model records),
and may say which result channels its model gives (``channel_names()``; an event file's
signals are checked against them when it loads).
The default, :class:`FullModelBackend`, runs the full-vehicle Exudyn model
(:mod:`fsae_mbs.mbs`, imported only when a run starts); tests pass their own. The driver's
trace carries the motion (from the :class:`~fsae_mbs.drivers.VehicleState` contract); the
model's result channels carry the rest (normal forces, wheel spin, roll, camber ...).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fsae_mbs import mbs
from fsae_mbs.drivers import Event, MiniEventDriver
from fsae_mbs.errors import SimulationError
from fsae_mbs.mbs import SimulationSettings


@dataclass
class RunOutput:
    """One run of an event.

    Attributes
    ----------
    channels : dict of str -> ndarray
        The model's result channels by unit-bearing name (``time_s`` included).
    driver : MiniEventDriver
        The driver after the run: outcome, mini-event log, shift times, trace.
    result : object
        The model's own result object (saved with the event's files), if any.
    error : str, optional
        Why the model had to stop early (a diverging or failing run), if it did.
    wall_time_s : float
    """

    channels: dict[str, np.ndarray]
    driver: MiniEventDriver
    result: object = None
    error: str | None = None
    wall_time_s: float = 0.0

    @property
    def trace(self) -> dict[str, np.ndarray]:
        """The driver's trace as arrays."""
        return self.driver.trace_arrays()

    @property
    def simulated_time_s(self) -> float:
        time_s = self.channels.get("time_s")
        if time_s is not None and len(time_s):
            return float(time_s[-1] - time_s[0])
        trace_time = self.driver.trace["time_s"]
        return float(trace_time[-1] - trace_time[0]) if trace_time else 0.0

    def channel(self, name: str, default=None):
        """A model channel, or ``default`` when the model has none of that name."""
        return self.channels.get(name, default)


Backend = Callable[..., RunOutput]
#: Driver step on the full model, s (the controllers were tuned at this rate).
DRIVER_INTERVAL_S = 0.01


class FullModelBackend:
    """Runs events on the full-vehicle multibody model of :mod:`fsae_mbs.mbs`.

    Parameters
    ----------
    **settings
        Extra :class:`fsae_mbs.mbs.SimulationSettings` fields (step, ...); the driver runs
        every ``driver_interval_s`` (default :data:`DRIVER_INTERVAL_S`).
    """

    def __init__(self, **settings):
        self.settings = {"driver_interval_s": DRIVER_INTERVAL_S, **settings}

    @staticmethod
    def channel_names() -> tuple[str, ...]:
        """The model's result channels (:data:`fsae_mbs.mbs.channels.CHANNELS`): the names
        an event file's signals may take beside the driver's."""
        from fsae_mbs.mbs.channels import CHANNELS  # lazy: exudyn

        return CHANNELS

    def __call__(
        self, vehicle, event: Event, driver: MiniEventDriver, end_time_s: float,
        output_interval_s: float | None = None,
    ):  # fmt: skip
        from fsae_mbs.mbs import Simulation  # lazy: exudyn

        settings = self.simulation_settings(event, end_time_s)
        if output_interval_s is not None:  # recording finer than the step integrates finer
            settings = settings.replace(
                output_interval_s=output_interval_s,
                step_s=min(settings.step_s, output_interval_s),
            )
        start = time.perf_counter()
        error, result = None, None
        try:
            result = Simulation(vehicle, driver, settings).run()
        except SimulationError as failure:
            error, result = str(failure), failure.partial
        wall = time.perf_counter() - start
        return RunOutput(result_channels(result), driver, result, error, wall)

    def simulation_settings(self, event: Event, end_time_s: float):
        """The model's settings for ``event``: road, friction, start speed and gear."""
        return SimulationSettings(
            end_time_s=end_time_s,
            initial_speed_m_per_s=event.initial_speed_m_per_s,
            initial_gear=event.initial_gear,
            road_friction_scale=event.road.friction_scale,
            road=road_of(event),
            **self.settings,
        )


def road_of(event: Event):
    """The model's road description for the event's :class:`~fsae_mbs.drivers.Road`."""
    parameters = dict(event.road.parameters)
    if event.road.kind == "tilt":
        return mbs.TiltingPlatform(**parameters)
    if event.road.kind == "kerb":
        return mbs.Kerb(**parameters)
    return mbs.FlatRoad()


def result_channels(result) -> dict[str, np.ndarray]:
    """Channels of a model :class:`~fsae_mbs.result.Result` as a dict of arrays."""
    if result is None:
        return {}
    return {name: np.asarray(result[name], dtype=float) for name in result.channels}
