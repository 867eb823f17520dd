"""Static equilibrium of the car: spring preloads, corner weights, ride heights, alignment.

Frame: ground frame of :mod:`fsae_mbs.mbs.road`; reported angles in the vehicle's
conventions (camber negative top inboard, toe positive toe-in). SI inside; the report's
keys carry units.

Method (exudyn_notes "Pitfalls": the driving model has no in-plane stiffness at rest):

1. A static build with the wheel spin and driveline locked, each tyre's normal force at
   its contact point, in-plane "parking" springs at the contact points, and the coil-overs
   rigid at their design length. Its equilibrium is the design position on the tyres; the
   forces in the rigid coil-overs are the spring preloads that make the design position
   the static position, whatever the car's mass; the set-up's spring perch offset adds
   spring rate x offset to them (a perch wound down: the axle sits higher).
2. The same build with the real springs at those preloads (and, for a start at speed, the
   downforce of that speed) gives the static state the dynamic run starts from (same node
   order: its coordinates copy straight across).

Each solve is a fixed point: the tyre forces (computed by the same contact code as the
dynamic run, so the start is in equilibrium with the dynamic model's own force law) are
applied as loads with a linear spring along the road normal for their change, and
Exudyn's static solver is repeated until the state stops moving.
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.errors import AssemblyError
from fsae_mbs.mbs._exudyn import exu
from fsae_mbs.mbs.builder import Model, build_model
from fsae_mbs.mbs.channels import CHANNELS, CODES, ChannelRecorder
from fsae_mbs.mbs.road import FlatRoad, Road
from fsae_mbs.mbs.runtime import ModelRuntime
from fsae_mbs.result import Outcome, Status
from fsae_mbs.units import G

#: Fixed-point iterations stop when no coordinate moves more than this (m or rad).
STATIC_TOLERANCE = 1e-9
MAX_FIXED_POINT_ITERATIONS = 40


@dataclass(frozen=True)
class StaticEquilibrium:
    """The car at rest (or at constant speed with its downforce) on the road.

    Attributes
    ----------
    wheels : dict
        Per corner code: ``fz_n``, ``camber_deg``, ``toe_deg``, ``wheel_travel_mm``,
        ``tyre_deflection_mm``.
    axles : dict
        Per axle: ``ride_height_mm``.
    total_fz_n : float
        Sum of the four normal loads, N.
    preloads_n : tuple of 4 floats
        Coil-over compression at design length, N (fl, fr, rl, rr).
    coordinates : ndarray
        ODE2 coordinates of the equilibrium (for the dynamic model, same node order).
    fixed_point_iterations : int
    channels : dict
        Every result channel at the equilibrium.
    """

    wheels: dict
    axles: dict
    total_fz_n: float
    preloads_n: tuple
    coordinates: np.ndarray
    fixed_point_iterations: int
    channels: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """The report of ``fsae-mbs static --json``."""
        return {
            "wheels": self.wheels,
            "axles": self.axles,
            "total_fz_n": self.total_fz_n,
            "preloads_n": dict(zip(CODES, self.preloads_n, strict=True)),
        }


def static_settings() -> object:
    """Exudyn settings of each static solve (full load at once, tight tolerance)."""
    settings = exu.SimulationSettings()
    static = settings.staticSolver
    static.useLoadFactor = False
    static.numberOfLoadSteps = 1
    static.verboseMode = 0
    static.newton.relativeTolerance = 1e-8
    static.newton.absoluteTolerance = 1e-4
    static.newton.maxIterations = 100
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.solution.file.write = False
    settings.solution.sensors.active = False
    return settings


@contextlib.contextmanager
def quiet():
    """Silence Exudyn's console output (errors are reported as exceptions)."""
    before = exu.config.printToConsole
    exu.config.printToConsole = False
    try:
        yield
    finally:
        exu.config.printToConsole = before


def relax(model: Model, runtime: ModelRuntime, time_s: float = 0.0) -> int:
    """Solve a static build to equilibrium in place; returns the fixed-point iterations.

    Raises
    ------
    AssemblyError
        If Exudyn's static solver fails or the fixed point does not settle.
    """
    mbs = model.mbs
    settings = static_settings()
    previous = mbs.systemData.GetODE2Coordinates()
    for iteration in range(1, MAX_FIXED_POINT_ITERATIONS + 1):
        runtime.apply(time_s, 0.0)
        with quiet():
            try:
                ok = exu.SolveStatic(mbs, settings, updateInitialValues=True)
            except exu.SolverError:
                ok = False
        current = mbs.systemData.GetODE2Coordinates()
        if not ok or not np.all(np.isfinite(current)):
            raise AssemblyError(
                "no static equilibrium: Exudyn's static solver did not converge "
                f"(fixed-point iteration {iteration}); check hardpoints, springs and loads"
            )
        change = float(np.max(np.abs(current - previous)))
        previous = current
        if change < STATIC_TOLERANCE:
            runtime.apply(time_s, 0.0)
            return iteration
    raise AssemblyError(
        f"no static equilibrium: the state still moved {change:.2e} after "
        f"{MAX_FIXED_POINT_ITERATIONS} fixed-point iterations"
    )


def spring_preloads(vehicle, road: Road | None = None, gravity_m_per_s2: float = G) -> list:
    """Coil-over forces at design length (compression positive, N): those that hold the
    design position at rest, plus spring rate x the set-up's ``spring_perch_offset_mm``."""
    model = build_model(
        vehicle, road, static=True, lock_suspension=True, gravity_m_per_s2=gravity_m_per_s2
    )
    runtime = ModelRuntime(model)
    relax(model, runtime)
    preloads = []
    for item in model.corners:
        # a distance constraint's force is positive in compression
        holding = float(model.mbs.GetObjectOutput(item.spring_lock, exu.OutputVariableType.Force))
        settings = vehicle.setup.axle(item.corner.axle)
        preloads.append(holding + settings.spring_rate_n_per_m * settings.spring_perch_offset_m)
    return preloads


def solve_static(
    vehicle,
    road: Road | None = None,
    *,
    speed_m_per_s: float = 0.0,
    time_s: float = 0.0,
    gravity_m_per_s2: float = G,
    preloads_n=None,
) -> StaticEquilibrium:
    """Static equilibrium of the car on ``road`` (see the module doc).

    Parameters
    ----------
    vehicle : Vehicle
    road : Road, optional
        Default flat. Preloads are always found on a flat road (the set-up's static
        position); the equilibrium itself on ``road`` at ``time_s``.
    speed_m_per_s : float
        Airspeed whose downforce the car carries (a start at constant speed), m/s.
    time_s : float
        Road time (e.g. a tilting platform's angle), s.
    gravity_m_per_s2 : float
    preloads_n : sequence of 4 floats, optional
        Use these preloads instead of finding them.

    Raises
    ------
    AssemblyError
        If the suspension cannot assemble or no equilibrium is found.
    """
    road = FlatRoad() if road is None else road
    if preloads_n is None:
        preloads_n = spring_preloads(vehicle, FlatRoad(), gravity_m_per_s2)
    model = build_model(
        vehicle, road, static=True, preloads_n=preloads_n, gravity_m_per_s2=gravity_m_per_s2
    )
    runtime = ModelRuntime(model, static_speed_m_per_s=speed_m_per_s)
    iterations = relax(model, runtime, time_s)
    return _report(model, runtime, iterations, time_s)


def _report(model: Model, runtime: ModelRuntime, iterations: int, time_s: float):
    channels = dict(zip(CHANNELS, ChannelRecorder(model).values(runtime, time_s), strict=True))
    wheels = {}
    for code in CODES:
        wheels[code] = {
            "fz_n": channels[f"fz_{code}_n"],
            "camber_deg": channels[f"camber_{code}_deg"],
            "toe_deg": channels[f"toe_{code}_deg"],
            "wheel_travel_mm": channels[f"wheel_travel_{code}_mm"],
            "tyre_deflection_mm": channels[f"tyre_deflection_{code}_mm"],
        }
    axles = {
        axle: {"ride_height_mm": channels[f"ride_height_{axle}_mm"]} for axle in ("front", "rear")
    }
    total = math.fsum(wheels[code]["fz_n"] for code in CODES)
    return StaticEquilibrium(
        wheels=wheels,
        axles=axles,
        total_fz_n=total,
        preloads_n=tuple(model.preloads_n),
        coordinates=model.mbs.systemData.GetODE2Coordinates().copy(),
        fixed_point_iterations=iterations,
        channels=channels,
    )


def run_static(vehicle, *, speed_m_per_s: float = 0.0) -> Outcome:
    """The static solve as an :class:`~fsae_mbs.result.Outcome` (``fsae-mbs static``).

    Passed when an equilibrium is found; error, with the assembly error's words as the
    reason, when the suspension cannot assemble or no equilibrium is found. The summary is
    :meth:`StaticEquilibrium.to_dict` with the car, set-up, airspeed and road beside it.
    """
    summary = {
        "vehicle": vehicle.name,
        "setup": vehicle.setup.name,
        "speed_m_per_s": speed_m_per_s,
        "road_friction": vehicle.road_friction,
    }
    try:
        equilibrium = solve_static(vehicle, speed_m_per_s=speed_m_per_s)
    except AssemblyError as error:
        return Outcome.for_vehicle("static", vehicle, Status.ERROR, str(error), summary=summary)
    summary.update(equilibrium.to_dict())
    reason = f"equilibrium found, loads sum to {equilibrium.total_fz_n:.1f} N"
    return Outcome.for_vehicle("static", vehicle, Status.PASSED, reason, summary=summary)
