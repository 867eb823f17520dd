"""A backend that runs events on the tests' bicycle plant (tests/plant.py).

It plays the role of fsae_mbs.events.backend.FullModelBackend: start at the event's speed
and gear, drive until the driver finishes, return the plant's channels under the model's
channel names (normal forces fz_<corner>_n, wheel spin spin_<corner>_rad_per_s).
"""

import time

from plant import Plant, simulate

from fsae_mbs.events.backend import RunOutput


class PlantBackend:
    def __init__(self, **parameters):
        self.parameters = parameters
        self.runs = 0
        self.outputs = []  #: every RunOutput, in order (the driver's own record of a run)

    def __call__(self, vehicle, event, driver, end_time_s, output_interval_s=None):
        plant = Plant.at_speed(event.initial_speed_m_per_s, max(event.initial_gear, 1),
                               **self.parameters)  # fmt: skip
        plant.p.friction *= event.road.friction_scale
        plant.p.brake_balance_front = vehicle.setup.brake_balance_front
        start = time.perf_counter()
        trace = simulate(plant, driver, end_time_s)
        self.runs += 1
        names = [k for k in trace if k.startswith(("fz_", "spin_"))]
        channels = {"time_s": trace["time_s"], **{name: trace[name] for name in names}}
        output = RunOutput(channels, driver, None, None, time.perf_counter() - start)
        self.outputs.append(output)
        return output


class NoTiltPlant(PlantBackend):
    """The plant cannot tilt: it returns no normal forces for the tilt test (an ERROR)."""

    def __call__(self, vehicle, event, driver, end_time_s, output_interval_s=None):
        if event.road.kind != "tilt":
            return super().__call__(vehicle, event, driver, end_time_s)
        run = super().__call__(vehicle, event, driver, 1.0)
        run.channels = {"time_s": run.channels["time_s"]}
        return run


class DivergingPlant(PlantBackend):
    """A model that stops part way with an error (as SimulationError reports it)."""

    def __call__(self, vehicle, event, driver, end_time_s, output_interval_s=None):
        run = super().__call__(vehicle, event, driver, 0.3)
        run.error = "simulation stopped at t = 0.3000 s: the step diverged"
        return run
