"""Road surfaces for the full-vehicle model: height and normal under any point, any time.

Frame: the ground frame, ISO 8855 axes (x forward at the start, y left, z up); its origin
is on the design ground plane under the car's centre of mass at the start of a run. SI.

A road answers two questions per wheel and step, in scalar ``math`` (no numpy):
``surface(x, y, t) -> (z, nx, ny, nz)``, the height of the surface under ``(x, y)`` and
its upward unit normal there; and ``velocity(x, y, z, t) -> (vx, vy, vz)``, the velocity
of the surface material at a point on it (zero except on a moving platform). The tyre
then contacts the local tangent plane (single-point contact).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Protocol

from fsae_mbs.errors import InputError


class Road(Protocol):
    """What the tyre contact needs from a road (see the module doc)."""

    def surface(self, x: float, y: float, t: float) -> tuple[float, float, float, float]:
        """``(z, nx, ny, nz)``: height, m, and upward unit normal under ``(x, y)`` at ``t``."""
        ...

    def velocity(self, x: float, y: float, z: float, t: float) -> tuple[float, float, float]:
        """Velocity of the road surface at a point on it, m/s."""
        ...

    def describe(self) -> dict:
        """Name and parameters, for result metadata."""
        ...


_STILL = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class FlatRoad:
    """A level plane at height ``height_m``."""

    height_m: float = 0.0

    def surface(self, x, y, t):
        return (self.height_m, 0.0, 0.0, 1.0)

    def velocity(self, x, y, z, t):
        return _STILL

    def describe(self) -> dict:
        return {"road": "flat", **asdict(self)}


@dataclass(frozen=True)
class TiltingPlatform:
    """A plane that turns about a longitudinal (x) axis: the FSAE tilt test.

    The platform starts level, turns at ``rate_rad_per_s`` from ``start_time_s`` and stops
    at ``max_angle_rad``. With ``ramp_s`` it gets up to its rate and back to rest at a
    constant angular acceleration over that time (a trapezoidal rate; it reaches the
    angle ``ramp_s`` later); without, it starts and stops at once, which jolts whatever
    stands on it. A positive angle is a rotation about +x: the left (+y) side rises. The
    hinge line runs along x through ``(y = axis_y_m, z = 0)``.

    Attributes
    ----------
    rate_rad_per_s : float
        Tilt rate, rad/s (the FSAE test: 1 deg/s).
    max_angle_rad : float
        Final angle, rad (the FSAE test: 60 deg).
    axis_y_m : float
        Lateral position of the hinge line, m.
    start_time_s : float
        Time at which tilting starts, s.
    ramp_s : float
        Time to reach the rate and to come to rest from it, s (at most the time of the
        turn at the rate, ``max_angle_rad / rate_rad_per_s``).
    """

    rate_rad_per_s: float = math.radians(1.0)
    max_angle_rad: float = math.radians(60.0)
    axis_y_m: float = 0.0
    start_time_s: float = 0.0
    ramp_s: float = 0.0

    def __post_init__(self):
        if not 0.0 <= abs(self.max_angle_rad) < 0.5 * math.pi:
            raise InputError("tilt angle must be below 90 deg", key="max_angle_rad")
        if not 0.0 <= self.ramp_s <= self._turn_s:
            raise InputError(
                f"must be between 0 and the time of the turn at the rate ({self._turn_s:g} s)",
                key="ramp_s",
            )

    @property
    def _turn_s(self) -> float:
        """Time of the turn at the full rate, s."""
        rate = abs(self.rate_rad_per_s)
        return abs(self.max_angle_rad) / rate if rate > 0.0 else math.inf

    def _motion(self, t: float) -> tuple[float, float]:
        """Angle turned (magnitude, rad) and angular speed (magnitude, rad/s) at ``t``."""
        rate, ramp, limit = abs(self.rate_rad_per_s), self.ramp_s, abs(self.max_angle_rad)
        tau = t - self.start_time_s
        end = self._turn_s + ramp  # at rest at the final angle from here
        if tau <= 0.0 or rate == 0.0:
            return 0.0, 0.0
        if tau >= end:
            return limit, 0.0
        if tau < ramp:  # getting up to the rate
            return 0.5 * rate * tau * tau / ramp, rate * tau / ramp
        if tau > end - ramp:  # coming to rest
            left = end - tau
            return limit - 0.5 * rate * left * left / ramp, rate * left / ramp
        return rate * (tau - 0.5 * ramp), rate

    def angle(self, t: float) -> float:
        """Platform angle at time ``t``, rad."""
        return math.copysign(self._motion(t)[0], self.max_angle_rad * self.rate_rad_per_s)

    def angle_rate(self, t: float) -> float:
        """Platform angular speed at ``t``, rad/s."""
        return math.copysign(self._motion(t)[1], self.max_angle_rad * self.rate_rad_per_s)

    def surface(self, x, y, t):
        phi = self.angle(t)
        return ((y - self.axis_y_m) * math.tan(phi), 0.0, -math.sin(phi), math.cos(phi))

    def velocity(self, x, y, z, t):
        rate = self.angle_rate(t)
        return (0.0, -rate * z, rate * (y - self.axis_y_m))

    def describe(self) -> dict:
        return {"road": "tilting_platform", **asdict(self)}


@dataclass(frozen=True)
class Kerb:
    """A level road with a smooth, raised strip across the path: a kerb strike.

    The kerb's height profile along x is a raised cosine of length ``length_m`` starting
    at ``x_start_m``; across y it spans ``[y_min_m, y_max_m]`` with raised-cosine flanks
    of width ``edge_m`` (so the surface and its normal stay continuous).

    Attributes
    ----------
    x_start_m, length_m : float
        Where the kerb starts and how long it is along x, m.
    height_m : float
        Peak height, m (the FSAE kerb-strike manoeuvre: 0.050 m).
    y_min_m, y_max_m : float
        Lateral extent of the full-height strip, m (default: the left half of the road).
    edge_m : float
        Width of the lateral flanks, m.
    """

    x_start_m: float = 5.0
    length_m: float = 0.5
    height_m: float = 0.05
    y_min_m: float = 0.3
    y_max_m: float = 5.0
    edge_m: float = 0.05

    def __post_init__(self):
        if self.length_m <= 0.0 or self.edge_m <= 0.0 or self.y_max_m <= self.y_min_m:
            raise InputError("kerb needs length_m > 0, edge_m > 0 and y_max_m > y_min_m")

    def _along(self, x):
        s = (x - self.x_start_m) / self.length_m
        if s <= 0.0 or s >= 1.0:
            return 0.0, 0.0
        w = 2.0 * math.pi
        return 0.5 * (1.0 - math.cos(w * s)), 0.5 * w * math.sin(w * s) / self.length_m

    def _across(self, y):
        lo, hi, e = self.y_min_m, self.y_max_m, self.edge_m
        if lo <= y <= hi:
            return 1.0, 0.0
        if lo - e < y < lo:
            s = (y - lo + e) / e
            return 0.5 * (1.0 - math.cos(math.pi * s)), 0.5 * math.pi * math.sin(math.pi * s) / e
        if hi < y < hi + e:
            s = (hi + e - y) / e
            return 0.5 * (1.0 - math.cos(math.pi * s)), -0.5 * math.pi * math.sin(math.pi * s) / e
        return 0.0, 0.0

    def surface(self, x, y, t):
        fx, dfx = self._along(x)
        if fx == 0.0 and dfx == 0.0:
            return (0.0, 0.0, 0.0, 1.0)
        fy, dfy = self._across(y)
        h = self.height_m
        gx, gy = h * dfx * fy, h * fx * dfy
        norm = math.sqrt(1.0 + gx * gx + gy * gy)
        return (h * fx * fy, -gx / norm, -gy / norm, 1.0 / norm)

    def velocity(self, x, y, z, t):
        return _STILL

    def describe(self) -> dict:
        return {"road": "kerb", **asdict(self)}
