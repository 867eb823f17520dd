"""What a minimum-lap-time solve is asked: numerical settings and the static parameters.

The static parameters are offsets from the set-up (SI): ride height and spring (or
heave-spring) rate of each axle. Held at given values, or free between
:class:`StaticParameterBounds` when their group is named in ``free``
(:data:`FREE_GROUPS`). The problem that uses them:
:class:`~fsae_mbs.ocp.problem.MinimumLapTimeProblem`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.errors import InputError

#: Names of the static parameters as reported, in model order (SI).
PARAMETER_KEYS = (
    "ride_height_offset_front_m",
    "ride_height_offset_rear_m",
    "spring_rate_offset_front_n_per_m",
    "spring_rate_offset_rear_n_per_m",
)
#: Groups that ``free`` may name, and the parameters each frees.
FREE_GROUPS = {"ride_height": (0, 1), "spring_rate": (2, 3)}
#: Lateral offset a car held on the centreline may take either side, m.
CENTRELINE_TOLERANCE_M = 0.01


@dataclass(frozen=True)
class StaticParameterBounds:
    """Bounds of the static parameters when they are free (offsets from the set-up).

    Attributes
    ----------
    ride_height_front_m, ride_height_rear_m : (float, float)
        Static ride-height offsets, m.
    spring_rate_front_n_per_m, spring_rate_rear_n_per_m : (float, float)
        Spring (or heave-spring) rate offsets, N/m; keep them inside the range the
        meta-model was sampled on.
    """

    ride_height_front_m: tuple[float, float] = (-0.010, 0.010)
    ride_height_rear_m: tuple[float, float] = (-0.015, 0.015)
    spring_rate_front_n_per_m: tuple[float, float] = (-20_000.0, 20_000.0)
    spring_rate_rear_n_per_m: tuple[float, float] = (-20_000.0, 20_000.0)

    def as_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds in model order (SI)."""
        pairs = (
            self.ride_height_front_m,
            self.ride_height_rear_m,
            self.spring_rate_front_n_per_m,
            self.spring_rate_rear_n_per_m,
        )
        low, high = (np.array(v, dtype=float) for v in zip(*pairs, strict=True))
        for key, lo, hi in zip(PARAMETER_KEYS, low, high, strict=True):
            if not lo <= 0.0 <= hi:
                raise InputError(f"bounds [{lo}, {hi}] must contain 0 (the set-up)", key=key)
        return low, high


@dataclass(frozen=True)
class OcpSettings:
    """Numerical settings of the transcription and the solver.

    Attributes
    ----------
    step_m : float
        Arc-length step of the grid (the track is resampled), m.
    scheme : str
        ``"trapezoidal"`` or ``"radau"`` (see :mod:`~fsae_mbs.ocp.collocation`).
    radau_degree : int
    road_friction : float, optional
        Road friction relative to the tyre's test surface (LMUX, LMUY scaling for
        PAC2002); default the car model's road (for an FSAE car ``vehicle.road_friction``).
    max_iterations : int
        IPOPT iteration limit.
    max_wall_time_s : float
        IPOPT wall-clock limit, s.
    tolerance : float
        IPOPT ``tol`` (scaled NLP error).
    linear_solver : str
        IPOPT linear solver (``"mumps"``; ``"spral"`` is bundled too).
    steer_rate_weight, force_rate_weight : float
        Penalty weights of the squared rates of steer (per 0.1 rad/m) and of the
        longitudinal force command (per kN/m), s m.
    edge_margin_m : float
        Extra clearance from each track edge beyond the car's half width, m.
    min_speed_m_per_s, max_speed_m_per_s : float, optional
        Bounds of the longitudinal speed, m/s; default the car's
        (``DoubleTrackCar.min_speed_m_per_s``, ``max_speed_m_per_s``).
    centreline : bool
        Hold the car on the centreline (within :data:`CENTRELINE_TOLERANCE_M`): the same
        path as the quasi-static lap, for comparing the two models.
    max_slip_ratio : float
        Bound of the axle slip ratios (inside the tyre file's slip range).
    max_slip_angle_rad : float
        Bound of every tyre's slip angle, rad.
    print_level : int
        IPOPT print level (0 silent, 5 verbose).
    derivatives : str
        How the NLP derivatives are made: ``"assembled"`` (per-point AD, mapped and
        assembled, see :mod:`~fsae_mbs.ocp.derivatives`; fastest), ``"expanded"``
        (CasADi differentiates the NLP expanded to SX: slow to build) or ``"casadi"``
        (CasADi differentiates the MX graph).
    compile_to_c : bool
        With ``"assembled"`` derivatives: compile the per-point functions to C with the
        system's C compiler, kept in a disk cache (:mod:`~fsae_mbs.ocp.compiled`; about
        6 s the first time for an FSAE car, nothing after). Four to eight times faster
        function evaluations than CasADi's virtual machine; the same numbers. Without a
        compiler the solve falls back to the virtual machine with a warning.
    ipopt_options : mapping
        Extra IPOPT options (without the ``ipopt.`` prefix).
    """

    step_m: float = 1.0
    scheme: str = "trapezoidal"
    radau_degree: int = 3
    road_friction: float | None = None
    max_iterations: int = 1000
    max_wall_time_s: float = 600.0
    tolerance: float = 1e-6
    linear_solver: str = "mumps"
    steer_rate_weight: float = 1e-4
    force_rate_weight: float = 1e-5
    edge_margin_m: float = 0.0
    min_speed_m_per_s: float | None = None
    max_speed_m_per_s: float | None = None
    centreline: bool = False
    max_slip_ratio: float = 0.3
    max_slip_angle_rad: float = 0.25
    print_level: int = 0
    derivatives: str = "assembled"
    compile_to_c: bool = True
    ipopt_options: Mapping[str, object] = field(default_factory=dict)

    def speed_range_m_per_s(self, car) -> tuple[float, float]:
        """Bounds of the longitudinal speed: these settings', else the car's, m/s."""
        low, high = self.min_speed_m_per_s, self.max_speed_m_per_s
        return (
            car.min_speed_m_per_s if low is None else low,
            car.max_speed_m_per_s if high is None else high,
        )


def free_parameter_indices(free: Iterable[str]) -> list[int]:
    """Model-order indices of the parameters the groups ``free`` name (sorted, unique)."""
    names = tuple(free)
    unknown = [name for name in names if name not in FREE_GROUPS]
    if unknown:
        raise InputError(
            f"unknown free parameter group {unknown[0]!r} (known: {', '.join(FREE_GROUPS)})",
            key="free",
        )
    return sorted({i for name in names for i in FREE_GROUPS[name]})


def parameter_values(parameters: Mapping[str, float] | None) -> np.ndarray:
    """The static parameters in model order (SI; keys of :data:`PARAMETER_KEYS`, missing
    ones 0, the set-up)."""
    values = np.zeros(len(PARAMETER_KEYS))
    for key, value in dict(parameters or {}).items():
        if key not in PARAMETER_KEYS:
            raise InputError(f"unknown parameter (known: {', '.join(PARAMETER_KEYS)})", key=key)
        if not math.isfinite(float(value)):
            raise InputError(f"{value!r} is not a finite number", key=key)
        values[PARAMETER_KEYS.index(key)] = float(value)
    return values
