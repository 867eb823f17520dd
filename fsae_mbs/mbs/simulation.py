"""Run the full-vehicle model with a driver: ``Simulation(vehicle, driver, settings).run()``.

Frame: ground frame of :mod:`fsae_mbs.mbs.road` (ISO 8855 axes; the car starts with its
centre of mass above the origin, heading +x). SI units; channel names carry units.

Each integration step Exudyn calls two Python functions, and only two:

- before the step (state at its start, time ``t``): evaluate tyres and aerodynamics,
  record the result row if one is due, call ``driver.synchronize(state)`` at the driver
  rate, then set brakes, driveline, steering and coil-over segments for the step;
- after the step is accepted: keep the tyres' slip states and the brake lag, advance the
  travelled distance.

The run ends at ``settings.end_time_s`` or when ``driver.finished()`` gives a reason
(stored in ``result.metadata["stop_reason"]``). Anything that goes wrong (a diverging step,
a wheel leaving the road, a non-finite state, an error in the driver) ends it with
:class:`~fsae_mbs.errors.SimulationError` naming the cause and the time, with the rows
recorded so far in ``error.partial``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

from fsae_mbs._version import __version__
from fsae_mbs.drivers.interface import DriverInputs, VehicleState
from fsae_mbs.errors import AssemblyError, FsaeMbsError, SimulationError
from fsae_mbs.mbs._exudyn import exu
from fsae_mbs.mbs.builder import CARRIER, CRANK, build_model
from fsae_mbs.mbs.channels import CHANNELS, ChannelRecorder
from fsae_mbs.mbs.powertrain import gear_ratio
from fsae_mbs.mbs.runtime import ModelRuntime
from fsae_mbs.mbs.settings import SimulationSettings
from fsae_mbs.mbs.static import quiet, solve_static
from fsae_mbs.result import Result, vehicle_hashes
from fsae_mbs.units import RPM

#: Modified Newton renews its Jacobian when a step's residual shrinks by less than this
#: factor per iteration (Exudyn's default 0.5). The chassis turns the stored Jacobian stale
#: within a few steps in a turn; renewing it sooner cut the benchmark turn from 4.61 to
#: 3.08 iterations a step (49 Jacobians in 5000 steps instead of 14) and its solve time
#: by 11 %, the steady lateral acceleration moving by 5e-6 (benchmarks/bench_mbs.py).
MODIFIED_NEWTON_CONTRACTIVITY = 0.1


class _LazyChannels(Mapping):
    """The channel mapping a driver sees: the row of the state, computed only if the
    driver reads a channel (``compute()`` returns it, in the order of :data:`CHANNELS`)."""

    def __init__(self, compute):
        self._compute = compute
        self._row = None

    def __getitem__(self, key):
        if self._row is None:
            self._row = self._compute()
        return self._row[_CHANNEL_INDEX[key]]

    def __contains__(self, key) -> bool:
        return key in _CHANNEL_INDEX

    def __iter__(self):
        return iter(CHANNELS)

    def __len__(self):
        return len(CHANNELS)


_CHANNEL_INDEX = {name: index for index, name in enumerate(CHANNELS)}


def vehicle_metadata(vehicle) -> dict:
    """Vehicle name and hashes of its data and its set-up (for result metadata)."""
    return {
        "vehicle_name": vehicle.name,
        **vehicle_hashes(vehicle),
        "setup_name": vehicle.setup.name,
        "setup": vehicle.setup.to_dict(),
    }


class Simulation:
    """A run of the multibody model of ``vehicle`` driven by ``driver``.

    Parameters
    ----------
    vehicle : Vehicle
        The car with its set-up.
    driver : Driver
        Any object with ``synchronize(state: VehicleState) -> DriverInputs`` and
        ``finished() -> str | None`` (:mod:`fsae_mbs.drivers.interface`).
    settings : SimulationSettings, optional

    Attributes
    ----------
    static : StaticEquilibrium or None
        The equilibrium the run started from (after :meth:`run`).
    statistics : dict
        Wall time, steps, Newton iterations (after :meth:`run`).
    """

    def __init__(self, vehicle, driver, settings: SimulationSettings | None = None):
        self.vehicle = vehicle
        self.driver = driver
        self.settings = settings or SimulationSettings()
        self.static = None
        self.statistics: dict = {}
        self.model = None
        self.runtime = None
        self.recorder = None
        self.notes: list[str] = []

    # -- set-up --------------------------------------------------------------------
    def _initial_state(self, model) -> None:
        """Static coordinates (or design) and velocities of a car moving at the start speed."""
        settings = self.settings
        mbs = model.mbs
        if settings.start_from_static:
            kwargs = {"gravity_m_per_s2": settings.gravity_m_per_s2}
            try:
                self.static = solve_static(
                    self.vehicle,
                    settings.road,
                    speed_m_per_s=settings.initial_speed_m_per_s,
                    **kwargs,
                )
            except AssemblyError as error:
                if settings.initial_speed_m_per_s == 0.0:
                    raise
                # no equilibrium with the full downforce: start parked-level, let it settle
                self.static = solve_static(self.vehicle, settings.road, **kwargs)
                self.notes.append(
                    f"static equilibrium at speed not found ({error}); started "
                    "from the parked equilibrium without downforce"
                )
            model.preloads_n = list(self.static.preloads_n)
            coordinates = self.static.coordinates
        else:
            coordinates = np.zeros(mbs.systemData.ODE2Size())
        velocities = np.zeros(mbs.systemData.ODE2Size())
        v0 = settings.initial_speed_m_per_s
        nodes = [model.chassis_node] + ([] if model.rack_node is None else [model.rack_node])
        for item in model.corners:
            nodes += [item.upright_node, item.rocker_node]
        for node in nodes:
            velocities[mbs.GetNodeODE2Index(node)] = v0
        drive = mbs.GetNodeODE2Index(model.drive_node)
        spins = []
        for i, item in enumerate(model.corners):
            fz = self.static.wheels[item.corner.code]["fz_n"] if self.static else 0.0
            tyre = self.runtime.wheels[i].tyre
            radius = tyre.rolling_radius(fz, v0 / max(tyre.unloaded_radius, 1e-3))
            spins.append(v0 / radius)
            velocities[drive + i] = spins[-1]
        carrier = 0.5 * (spins[2] + spins[3])
        velocities[drive + CARRIER] = carrier
        idle = self.vehicle.powertrain.idle_speed_rpm * RPM
        crank = carrier * gear_ratio(self.vehicle.powertrain, settings.initial_gear)
        velocities[drive + CRANK] = crank if settings.initial_gear > 0 and crank > idle else idle
        _set_initial_values(mbs, coordinates, velocities)

    def _exudyn_settings(self):
        s = self.settings
        settings = exu.SimulationSettings()
        ti = settings.timeIntegration
        steps = max(1, round(s.end_time_s / s.step_s))
        ti.numberOfSteps = steps
        ti.endTime = steps * s.step_s
        ti.verboseMode = 0
        ti.stepInformation = 0
        ti.adaptiveStep = True
        ti.minimumStepSize = s.step_s / 64.0
        ti.newton.useModifiedNewton = s.modified_newton
        ti.newton.modifiedNewtonContractivity = MODIFIED_NEWTON_CONTRACTIVITY
        ti.newton.relativeTolerance = s.newton_relative_tolerance
        ti.newton.absoluteTolerance = 1e-8
        ti.newton.maxIterations = 12
        ti.discontinuous.maxIterations = 1
        alpha = ti.generalizedAlpha
        alpha.spectralRadius = s.spectral_radius
        # zero: a run starts from rest or steady running. Computed, they left out the
        # loads the pre-step function sets and started the run with a jolt (rear normal
        # load +100 N within 10 ms at h = 5 ms, +20 N at 1 ms; none when zero)
        alpha.computeInitialAccelerations = False
        solver = {
            "eigen_sparse": exu.LinearSolverType.EigenSparse,
            "eigen_dense": exu.LinearSolverType.EigenDense,
            "exu_dense": exu.LinearSolverType.EXUdense,
        }[s.linear_solver]
        settings.linearSolver.solverType = solver
        settings.solution.file.write = False
        settings.solution.sensors.active = False
        settings.parallel.numberOfThreads = 1
        return settings

    # -- the run -------------------------------------------------------------------
    def run(self) -> Result:
        """Run to the end time or until the driver finishes.

        Raises
        ------
        SimulationError
            With ``time_s`` and ``partial`` (a Result of the rows so far).
        AssemblyError
            If the model cannot be built or has no static equilibrium.
        """
        settings = self.settings
        start_wall = time.perf_counter()
        model = build_model(self.vehicle, settings.road, gravity_m_per_s2=settings.gravity_m_per_s2)
        runtime = ModelRuntime(
            model,
            settings.road_friction_scale,
            max_airborne_time_s=settings.max_airborne_time_s,
            max_wheel_lift_m=settings.max_wheel_lift_m,
        )
        self.model, self.runtime = model, runtime
        self.recorder = ChannelRecorder(model)
        self._initial_state(model)
        mbs = model.mbs
        for i, item in enumerate(model.corners):  # the preloads are known now
            mbs.SetObjectParameter(item.coilover, "force", -model.preloads_n[i])
        self._rows: list[list[float]] = []
        self._error: BaseException | None = None
        self._stop_reason: str | None = None
        self._t = 0.0
        self._next_output = 0.0
        self._next_driver = 0.0
        self._last_recorded = -math.inf
        self._steps = 0
        self._prepare_inputs(runtime)
        mbs.SetPreStepUserFunction(self._pre_step)
        mbs.SetPostStepUserFunction(self._post_step)
        exu_settings = self._exudyn_settings()
        setup_wall = time.perf_counter() - start_wall
        solve_start = time.perf_counter()
        try:
            with quiet():
                ok = exu.SolveDynamic(mbs, exu_settings)
        except exu.SolverError:  # Newton failed even at the smallest step
            ok = False
        except Exception as error:
            ok = False
            if self._error is None:
                self._error = error
        solve_wall = time.perf_counter() - solve_start
        self.statistics = self._solver_statistics(mbs, setup_wall, solve_wall)
        if self._error is None and not ok:
            self._error = SimulationError(
                "the integrator failed: Newton did not converge even at the smallest step "
                f"({settings.step_s / 64:.2e} s); the step diverged",
                self._t,
            )
        if self._error is None:
            self._record_final()
        result = self._result()
        if self._error is not None:
            error = self._error
            if isinstance(error, SimulationError):
                raise SimulationError(
                    str(error).split(": ", 1)[-1], error.time_s, partial=result
                ) from error
            raise SimulationError(
                f"{type(error).__name__}: {error}", self._t, partial=result
            ) from error
        return result

    def _prepare_inputs(self, runtime) -> None:
        """Initial inputs: the initial gear, clutch engaged, nothing pressed."""
        runtime.set_inputs(DriverInputs(gear=self.settings.initial_gear), 0.0)
        runtime.gear = self.settings.initial_gear

    def _pre_step(self, mbs, t_end: float) -> bool:
        runtime = self.runtime
        t = self._t
        dt = t_end - t
        try:
            runtime.evaluate(t, dt)
            if t >= self._next_output - 1e-9 and t > self._last_recorded:
                self._rows.append(self.recorder.values(runtime, t))
                self._last_recorded = t
                self._next_output += self.settings.output_interval_s
            if t >= self._next_driver - 1e-9:
                self._call_driver(t)
                if self._stop_reason is not None:
                    return False
            runtime.apply_controls(t, dt)
        except BaseException as error:  # stop cleanly; reported after the solve
            self._error = error
            return False
        return True

    def _post_step(self, mbs, t: float) -> bool:
        if t <= self._t:  # the call before the first step
            return True
        self.recorder.advance_distance(self.runtime.state, t - self._t)
        self.runtime.commit(t)
        self._t = t
        self._steps += 1
        return True

    def _call_driver(self, t: float) -> None:
        runtime, recorder = self.runtime, self.recorder
        interval = self.settings.driver_interval_s
        self._next_driver = t + (interval if interval is not None else 0.0)
        pos, v, a, angles, w = recorder.chassis_motion(runtime.state)
        yaw = recorder.unwrapped_yaw(angles[2])
        state = VehicleState(
            time_s=t,
            x_m=pos[0],
            y_m=pos[1],
            yaw_rad=yaw,
            vx_m_per_s=v[0],
            vy_m_per_s=v[1],
            yaw_rate_rad_per_s=w[2],
            ax_m_per_s2=a[0],
            ay_m_per_s2=a[1],
            distance_m=recorder.distance,
            engine_speed_rpm=runtime.spins[CRANK] / RPM,
            gear=runtime.gear,
            inputs=runtime.inputs,
            channels=_LazyChannels(lambda: self._row_at(t)),
        )
        inputs = self.driver.synchronize(state)
        if not isinstance(inputs, DriverInputs):
            raise SimulationError(f"driver returned {type(inputs).__name__}, not DriverInputs", t)
        _check_inputs(inputs, t)
        runtime.set_inputs(inputs, t)
        reason = self.driver.finished()
        if reason:
            self._stop_reason = str(reason)

    def _row_at(self, t: float) -> list[float]:
        """The channel row of the state at ``t``: the one just recorded, if it is of ``t``."""
        if self._rows and self._last_recorded == t:
            return self._rows[-1]
        return self.recorder.values(self.runtime, t)

    def _record_final(self) -> None:
        """The row of the final state (no step follows it to record it)."""
        runtime = self.runtime
        t = self._t
        if t > self._last_recorded:
            try:
                runtime.evaluate(t, self.settings.step_s)
                self._rows.append(self.recorder.values(runtime, t))
            except FsaeMbsError as error:
                self._error = error

    def _solver_statistics(self, mbs, setup_wall, solve_wall) -> dict:
        stats = {
            "setup_wall_s": setup_wall,
            "solve_wall_s": solve_wall,
            "steps": self._steps,
            "simulated_s": self._t,
        }
        solver = mbs.sys.get("dynamicSolver")
        if solver is not None:
            try:
                stats["newton_iterations"] = int(solver.it.newtonStepsCount)
                stats["jacobian_updates"] = int(solver.it.newtonJacobiCount)
            except AttributeError:
                pass
        if solve_wall > 0.0:
            stats["real_time_factor"] = self._t / solve_wall
        return stats

    def _result(self) -> Result:
        rows = np.array(self._rows, dtype=float).reshape(-1, len(CHANNELS))
        # yaw: unwrap the recorded heading
        channels = {name: rows[:, i] for i, name in enumerate(CHANNELS)}
        if rows.shape[0]:
            channels["chassis_yaw_deg"] = np.degrees(
                np.unwrap(np.radians(channels["chassis_yaw_deg"]))
            )
        metadata = {
            "package": "fsae_mbs",
            "package_version": __version__,
            "exudyn_version": exu.__version__,
            "model": "multibody",
            **vehicle_metadata(self.vehicle),
            "settings": self.settings.describe(),
            "stop_reason": self._stop_reason or ("error" if self._error else "end_time"),
            "statistics": self.statistics,
        }
        if self.static is not None:
            metadata["static"] = self.static.to_dict()
        if self._error is not None:
            metadata["error"] = str(self._error)
        if self.notes:
            metadata["notes"] = list(self.notes)
        return Result(channels, metadata)


def _set_initial_values(mbs, coordinates, velocities) -> None:
    """Write initial coordinates and velocities into the nodes (they survive Assemble)."""
    for node in range(mbs.systemData.NumberOfNodes()):
        size = len(mbs.systemData.GetNodeLTGODE2(node))
        if size == 0:
            continue
        start = mbs.GetNodeODE2Index(node)
        q = np.asarray(coordinates[start : start + size], dtype=float).tolist()
        v = np.asarray(velocities[start : start + size], dtype=float).tolist()
        node_type = mbs.GetNode(node)["nodeType"]
        if node_type == "GenericODE2":
            mbs.SetNodeParameter(node, "initialCoordinates", q)
            mbs.SetNodeParameter(node, "initialCoordinates_t", v)
        else:
            mbs.SetNodeParameter(node, "initialCoordinates", q)
            mbs.SetNodeParameter(node, "initialVelocities", v)
    mbs.Assemble()


def _check_inputs(inputs: DriverInputs, t: float) -> None:
    for name in ("steering_wheel_rad", "throttle", "brake", "clutch"):
        value = getattr(inputs, name)
        if not math.isfinite(value):
            raise SimulationError(f"driver input {name} is {value}", t)
