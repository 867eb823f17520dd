"""Transient slip by contact-patch relaxation, with a low-speed model, one step at a time.

Frame: ISO-W (see :mod:`fsae_mbs.tyre.axes`). Inputs per wheel and step: ``vx`` (V_cx,
m/s), the longitudinal slip velocity ``v_sx = V_cx - Omega R_e`` (> 0 braking) and the
lateral slip velocity ``v_sy = V_cy`` (> 0 moving left), all from
:meth:`WheelAxes.slip_velocities`.

Model (Pacejka, Tire and Vehicle Dynamics, 3rd ed., Sec. 7.2: the single contact-point
model with relaxation lengths)::

    du/dt = -v_sx - |vx| u / sigma_kappa       kappa'     = u / sigma_kappa
    dv/dt = +v_sy - |vx| v / sigma_alpha       tan alpha' = v / sigma_alpha

``u`` and ``v`` (m) are the slip deflections of the contact patch, signed so that the
transient slips have the ISO signs of kappa and alpha (the issue text writes ``-V_sy``
with the book's adapted-SAE lateral slip velocity, ``V_sy,book = -V_cy``). In steady
state ``kappa' = -v_sx / |vx|`` and ``tan alpha' = v_sy / |vx|``: the steady-state slips.

Each step integrates these linear equations **exactly** over ``dt`` (inputs held
constant): ``x(t + dt) = x e^{-a dt} + b (1 - e^{-a dt}) / a`` with ``a = |vx| / sigma``.
This is stable for any ``dt`` and any speed; at ``vx = 0`` it reduces to ``x + b dt``:
the patch sticks to the road and the deflection acts as a spring, so a car can stand
on a slope and a locked wheel holds (no division by the speed anywhere).

Low-speed damping: a spring alone would let a standing wheel oscillate. Below VXLOW the
slips used for the forces get a damping term proportional to the slip velocity, in the
manner of the book's artificial low-speed damping (a damping coefficient k_Vlow that
acts only below a low speed and fades out as ``0.5 (1 + cos(pi |vx| / V_low))``). The
parametrisation by a time constant ``tau0`` (rather than k_Vlow in N s/m) is this
package's choice::

    kappa'     = (u - tau(vx) v_sx) / sigma_kappa
    tan alpha' = (v + tau(vx) v_sy) / sigma_alpha
    tau(vx)    = tau0 * 0.5 * (1 + cos(pi |vx| / VXLOW))  for |vx| < VXLOW, else 0

In force terms this adds ``-C tau v_s`` with ``C = K / sigma`` the carcass stiffness
(K = Kxk or |Kya|), i.e. a damper of time constant ``tau0`` in parallel with the
carcass spring. The default ``tau0 = 0.02 s`` damps a ~70 kg Formula SAE corner on its
~0.3 MN/m carcass spring at about 60 % of critical.
"""

from __future__ import annotations

import math
from typing import NamedTuple

DEFAULT_LOW_SPEED_DAMPING_S = 0.02
MIN_RELAXATION_LENGTH_M = 1e-3  # keeps u / sigma finite when the wheel unloads


class SlipState(NamedTuple):
    """Result of one step: new deflections and the slips to feed the tyre.

    Attributes
    ----------
    u, v : float
        Longitudinal and lateral slip deflection at the end of the step, m.
    kappa : float
        Transient slip ratio kappa', -.
    alpha : float
        Transient slip angle alpha', rad.
    """

    u: float
    v: float
    kappa: float
    alpha: float


def _relax(x: float, drive: float, rate: float, dt: float) -> float:
    """Exact solution of ``dx/dt = drive - rate x`` over ``dt`` (rate >= 0)."""
    decay = rate * dt
    if decay < 1e-9:
        return x + (drive - rate * x) * dt
    factor = math.exp(-decay)
    return x * factor + drive * (-math.expm1(-decay)) / rate


def relaxation_response(rate: float, dt: float) -> float:
    """Change over ``dt`` (s) of ``dx/dt = drive - rate x`` per unit of ``drive``, s: the
    drive's factor in :func:`_relax` (``rate`` in 1/s), what a deflection's end-of-step
    value answers a change of its slip velocity with."""
    return dt if rate * dt < 1e-9 else -math.expm1(-rate * dt) / rate


def low_speed_time_constant(vx: float, vxlow: float, tau0: float) -> float:
    """``tau(vx)`` of the low-speed damping, s (``tau0`` at standstill, 0 from VXLOW)."""
    speed = abs(vx)
    if speed >= vxlow:
        return 0.0
    return tau0 * 0.5 * (1.0 + math.cos(math.pi * speed / vxlow))


def advance_slip_state(
    u: float,
    v: float,
    vx: float,
    v_sx: float,
    v_sy: float,
    dt: float,
    sigma_kappa: float,
    sigma_alpha: float,
    vxlow: float = 1.0,
    low_speed_damping_s: float = DEFAULT_LOW_SPEED_DAMPING_S,
) -> SlipState:
    """Advance the contact-patch deflections by one step and return the transient slips.

    Stateless: the caller keeps ``u, v`` per wheel (start at 0, or at the steady values
    ``u = kappa sigma_kappa``, ``v = tan(alpha) sigma_alpha``).

    Parameters
    ----------
    u, v : float
        Deflections at the start of the step, m.
    vx : float
        Longitudinal speed of the contact centre V_cx, m/s (any sign, may be 0).
    v_sx : float
        Longitudinal slip velocity ``V_cx - Omega R_e``, m/s.
    v_sy : float
        Lateral slip velocity V_cy, m/s.
    dt : float
        Step, s (> 0; any size is stable).
    sigma_kappa, sigma_alpha : float
        Relaxation lengths, m (``tyre.evaluate(...).sigma_*`` or
        ``OperatingPoint.relaxation_lengths``); floored at 1 mm.
    vxlow : float
        Speed below which the low-speed damping acts (the file's VXLOW), m/s.
    low_speed_damping_s : float
        Damping time constant tau0 at standstill, s (0 switches it off).

    Returns
    -------
    SlipState
        ``(u, v, kappa, alpha)`` at the end of the step.
    """
    sigma_kappa = max(sigma_kappa, MIN_RELAXATION_LENGTH_M)
    sigma_alpha = max(sigma_alpha, MIN_RELAXATION_LENGTH_M)
    speed = abs(vx)
    u = _relax(u, -v_sx, speed / sigma_kappa, dt)
    v = _relax(v, v_sy, speed / sigma_alpha, dt)
    tau = low_speed_time_constant(vx, vxlow, low_speed_damping_s)
    kappa = (u - tau * v_sx) / sigma_kappa
    alpha = math.atan((v + tau * v_sy) / sigma_alpha)
    return SlipState(u, v, kappa, alpha)


def steady_slips(vx: float, v_sx: float, v_sy: float, v_min: float = 0.1) -> tuple[float, float]:
    """Steady-state ``(kappa, alpha)`` from slip velocities, for a tyre without relaxation.

    ``kappa = -v_sx / |vx|``, ``alpha = atan(v_sy / |vx|)``, with ``|vx|`` floored at
    ``v_min`` (m/s) so that standstill gives finite slips. Unlike
    :func:`advance_slip_state` this has no stiffness at rest: prefer the transient model
    for anything that stops.
    """
    speed = max(abs(vx), v_min)
    return -v_sx / speed, math.atan(v_sy / speed)
