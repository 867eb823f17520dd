"""Settings of a full-vehicle run: solver, road, initial state, outputs. No Exudyn here.

Units SI (s, m/s); frame of the road: see :mod:`fsae_mbs.mbs.road`.

The solver defaults were chosen by measurement (``benchmarks/bench_mbs.py`` and the
step-size convergence test ``tests/integration/mbs/test_convergence.py``): implicit
generalized-alpha, h = 5 ms, modified Newton with relative tolerance 1e-4 (Jacobian renewed
when an iteration shrinks the residual by less than 10x: simulation.py), Eigen sparse LU.
Tolerance 1e-4 takes 13 % fewer Newton iterations than 1e-5 and changes the convergence
test's manoeuvre by at most a ninth of the step-halving tolerance; 1e-3 fails the
acceleration tolerance. Two model choices let the step grow from 2 ms: the tyre loads
act in the upright's axes (fixed in the ground frame they lagged the car's yaw by a
step, an error of order h in every turn: 0.9 % of side slip at 4 ms), and the wheel spin
takes the tyre's Fx slope implicitly (explicitly the spin mode, time constant about 3 ms
at speed, rang at 3 ms, and at walking pace the carcass against the spin inertia rang
at any step). Halving 5 ms changes the test's end values by at most 0.14 % and its
histories by at most 0.8 % of their range.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from fsae_mbs.errors import InputError
from fsae_mbs.mbs.road import FlatRoad, Road
from fsae_mbs.units import G

#: Implicit integrators. Measured and refused: the index-2 trapezoidal rule (it enforces
#: only velocity constraints and ignores the steering rack, which moves constraint points
#: between steps) and the undamped index-3 Newmark rule (the once-per-step tyre coupling
#: needs the numerical damping of generalized-alpha: it diverged in the benchmark turn).
INTEGRATORS = ("generalized_alpha",)
LINEAR_SOLVERS = ("eigen_sparse", "eigen_dense", "exu_dense")


@dataclass(frozen=True)
class SimulationSettings:
    """How to run the full-vehicle model.

    Attributes
    ----------
    step_s : float
        Fixed integration step, s (the solver halves it on a failed step, down to
        ``step_s / 64``).
    end_time_s : float
        Simulated time at which the run ends unless the driver finishes first, s.
    output_interval_s : float
        Interval between stored result rows, s (rounded to a whole number of steps).
    driver_interval_s : float or None
        Interval between calls of ``driver.synchronize``, s; None = every step.
    integrator : str
        ``"generalized_alpha"`` (index 3, numerical damping set by ``spectral_radius``);
        see :data:`INTEGRATORS`.
    spectral_radius : float
        Numerical damping of generalized-alpha at infinite frequency, 0-1.
    newton_relative_tolerance : float
        Relative Newton tolerance of each step.
    modified_newton : bool
        Reuse the Jacobian across iterations and steps while Newton converges.
    linear_solver : str
        ``"eigen_sparse"``, ``"eigen_dense"`` or ``"exu_dense"``.
    road : Road
        Road surface (flat, tilting platform, kerb, ...).
    road_friction_scale : float
        Road friction relative to the tyre file's test surface (FSAE events: 0.75).
    initial_speed_m_per_s : float
        Forward speed at t = 0, m/s; the wheels start spinning at speed / rolling radius
        and the engine at the matching rpm in ``initial_gear`` (at least idle).
    initial_gear : int
        Gear engaged at t = 0 (0 = neutral).
    gravity_m_per_s2 : float
        Gravitational acceleration, m/s^2.
    start_from_static : bool
        Start from the static equilibrium (with the downforce of the initial speed);
        False starts at design position.
    max_airborne_time_s : float or None
        A wheel off the ground for longer than this ends the run with SimulationError;
        None allows any.
    max_wheel_lift_m : float
        A wheel whose centre rises more than this above its loaded radius over the road
        ends the run with SimulationError, m.
    """

    step_s: float = 0.005
    end_time_s: float = 10.0
    output_interval_s: float = 0.01
    driver_interval_s: float | None = None
    integrator: str = "generalized_alpha"
    spectral_radius: float = 0.8
    newton_relative_tolerance: float = 1e-4
    modified_newton: bool = True
    linear_solver: str = "eigen_sparse"
    road: Road = field(default_factory=FlatRoad)
    road_friction_scale: float = 1.0
    initial_speed_m_per_s: float = 0.0
    initial_gear: int = 1
    gravity_m_per_s2: float = G
    start_from_static: bool = True
    max_airborne_time_s: float | None = 1.0
    max_wheel_lift_m: float = 0.25

    def __post_init__(self):
        positive = ("step_s", "end_time_s", "output_interval_s", "newton_relative_tolerance")
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
                raise InputError(f"{value!r} must be a positive number", key=name)
        if self.driver_interval_s is not None and not self.driver_interval_s > 0.0:
            raise InputError("must be positive or None", key="driver_interval_s")
        if self.integrator not in INTEGRATORS:
            raise InputError(f"'{self.integrator}' is not one of {INTEGRATORS}", key="integrator")
        if self.linear_solver not in LINEAR_SOLVERS:
            raise InputError(
                f"'{self.linear_solver}' is not one of {LINEAR_SOLVERS}", key="linear_solver"
            )
        if not 0.0 <= self.spectral_radius <= 1.0:
            raise InputError("must be within [0, 1]", key="spectral_radius")
        if not self.road_friction_scale > 0.0:
            raise InputError("must be positive", key="road_friction_scale")
        if not (math.isfinite(self.initial_speed_m_per_s) and self.initial_speed_m_per_s >= 0):
            raise InputError("must be a finite speed >= 0", key="initial_speed_m_per_s")
        if self.initial_gear < 0:
            raise InputError("must be 0 (neutral) or a gear number", key="initial_gear")

    def replace(self, **changes) -> SimulationSettings:
        """A copy with some settings changed."""
        return dataclasses.replace(self, **changes)

    def describe(self) -> dict:
        """The settings as plain data, for result metadata."""
        data = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "road"}
        data["road"] = self.road.describe()
        return data
