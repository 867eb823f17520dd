"""A simplified Pacejka tyre with load-interpolated peaks: the second tyre type.

The tyre of the Perantoni & Limebeer (2014) Formula One model, as the open fastest-lap
project publishes it. Each of four peak figures varies linearly with the load between two
reference loads ``fz1_n`` and ``fz2_n``: the peak friction coefficients ``mu_x``, ``mu_y``,
the slip ratio ``kappa_max`` and the slip angle ``alpha_max`` at which they occur.
Combined slip runs through the normalised slip magnitude::

    kappa_n = kappa / kappa_max,  alpha_n = alpha / alpha_max,  rho = sqrt(kappa_n^2 + alpha_n^2)
    mu(rho) = mu_peak * sin(Q * atan(S * rho)),  S = pi / (2 atan(Q))
    Fx = mu_x(rho) Fz kappa_n / rho,  Fy = -mu_y(rho) Fz alpha_n / rho

so that the force direction follows the slip direction and each pure-slip curve reaches
``mu_peak Fz``. With this S (the published model's, kept to reproduce its results) the
peak lies at ``rho = tan(pi / (2 Q)) / S``, 0.751 for Q = 1.9: ``kappa_max`` and
``alpha_max`` are the normalising slips, the peaks sit at about three quarters of them
(:meth:`SimplePacejkaTyre.peak_slip_fraction`).

Frame: ISO-W wheel axes (a normal tyre gives Fy < 0 for alpha > 0, as
:class:`~fsae_mbs.tyre.Pac2002Tyre`); SI units; no camber, pressure or moment model.

The equations are written once against a :class:`~fsae_mbs.tyre.backend.MathBackend`,
so the same functions give numpy arrays (:meth:`SimplePacejkaTyre.evaluate`) and CasADi
expressions (:meth:`SimplePacejkaTyre.casadi_forces`) for the optimal-control layer.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.tyre.backend import NUMPY, MathBackend

#: Smallest normalised slip magnitude squared added under the root (smooth at zero slip).
RHO_FLOOR = 1e-12


@dataclass(frozen=True)
class SimplePacejkaTyre:
    """Load-interpolated simplified Pacejka tyre (see the module doc).

    Parameters
    ----------
    radius_m : float
        Rolling radius, m.
    fz1_n, fz2_n : float
        The two reference loads the peak figures are given at, N (``fz1_n < fz2_n``).
    mu_x1, mu_x2, mu_y1, mu_y2 : float
        Peak longitudinal and lateral friction coefficients at ``fz1_n`` and ``fz2_n``, -.
    kappa_max1, kappa_max2 : float
        Slip ratio of the longitudinal peak at the two loads, -.
    alpha_max1_deg, alpha_max2_deg : float
        Slip angle of the lateral peak at the two loads, deg.
    shape_x, shape_y : float
        Shape factors Q of the two curves, - (> 1: the force falls beyond the peak).
    mu_min : float
        Floor of the load-interpolated friction coefficients (loads far above ``fz2_n``), -.
    road_friction : float
        Friction of the road as a fraction of the one the peaks were given on, -.
    """

    radius_m: float
    fz1_n: float
    fz2_n: float
    mu_x1: float
    mu_x2: float
    mu_y1: float
    mu_y2: float
    kappa_max1: float
    kappa_max2: float
    alpha_max1_deg: float
    alpha_max2_deg: float
    shape_x: float = 1.9
    shape_y: float = 1.9
    mu_min: float = 0.1
    road_friction: float = 1.0

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0.0):
                raise InputError(f"must be a positive number, got {value!r}", key=field.name)
        if not self.fz1_n < self.fz2_n:
            raise InputError("must be below fz2_n", key="fz1_n")
        for key in ("shape_x", "shape_y"):
            if getattr(self, key) <= 1.0:
                raise InputError("must exceed 1 (a curve with a peak)", key=key)

    # -- construction ------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, values: dict, file=None) -> SimplePacejkaTyre:
        """From a mapping of the field names (a ``[tyre]`` table of a vehicle file).

        Raises
        ------
        InputError
            Naming ``file`` and the key, for a missing, unknown or invalid value.
        """
        names = {field.name for field in dataclasses.fields(cls)}
        for key in values:
            if key not in names:
                raise InputError(f"unknown key (expected one of: {', '.join(sorted(names))})",
                                 file=file, key=key)  # fmt: skip
        try:
            return cls(**{key: float(value) for key, value in values.items()})
        except TypeError as error:
            raise InputError(f"missing key ({error})", file=file) from None
        except InputError as error:
            raise InputError(error.problem, file=file, key=error.key) from None
        except ValueError as error:
            raise InputError(f"not a number ({error})", file=file) from None

    @property
    def unloaded_radius(self) -> float:
        """Free radius, m: ``radius_m`` (the model has no vertical compliance)."""
        return self.radius_m

    def with_road_friction(self, factor: float) -> SimplePacejkaTyre:
        """The same tyre on a road of ``factor`` times the friction (scales both peaks)."""
        return dataclasses.replace(self, road_friction=self.road_friction * float(factor))

    # -- forces --------------------------------------------------------------------------------
    @staticmethod
    def peak_slip_fraction(shape: float) -> float:
        """Normalised slip ``rho`` of the curve's peak for shape factor Q, -."""
        return math.tan(math.pi / (2.0 * shape)) * 2.0 * math.atan(shape) / math.pi

    def peaks(self, fz, backend: MathBackend = NUMPY) -> SimpleNamespace:
        """Peak figures at load ``fz`` (N): ``mu_x``, ``mu_y``, ``kappa_max``, ``alpha_max``
        (rad), linear in the load through the two reference points."""
        share = (fz - self.fz1_n) / (self.fz2_n - self.fz1_n)

        def line(low, high):
            return low + (high - low) * share

        floor = self.mu_min
        return SimpleNamespace(
            mu_x=backend.maximum(line(self.mu_x1, self.mu_x2), floor) * self.road_friction,
            mu_y=backend.maximum(line(self.mu_y1, self.mu_y2), floor) * self.road_friction,
            kappa_max=line(self.kappa_max1, self.kappa_max2),
            alpha_max=line(math.radians(self.alpha_max1_deg), math.radians(self.alpha_max2_deg)),
        )

    def forces(self, fz, kappa, alpha, backend: MathBackend = NUMPY):
        """Combined-slip ``(fx, fy)`` in ISO-W axes, N, on ``backend`` (numpy or CasADi).

        Parameters
        ----------
        fz : float, array or expression
            Vertical load, N (>= 0).
        kappa : float, array or expression
            Slip ratio, - (> 0 driving).
        alpha : float, array or expression
            Slip angle, rad (ISO sign: Fy < 0 for alpha > 0).
        """
        peak = self.peaks(fz, backend)
        kappa_n = kappa / peak.kappa_max
        alpha_n = alpha / peak.alpha_max
        rho = backend.sqrt(kappa_n * kappa_n + alpha_n * alpha_n + RHO_FLOOR)
        sx = math.pi / (2.0 * math.atan(self.shape_x))
        sy = math.pi / (2.0 * math.atan(self.shape_y))
        mu_x = peak.mu_x * backend.sin(self.shape_x * backend.arctan(sx * rho))
        mu_y = peak.mu_y * backend.sin(self.shape_y * backend.arctan(sy * rho))
        return mu_x * fz * kappa_n / rho, -mu_y * fz * alpha_n / rho

    def evaluate(self, fz, kappa=0.0, alpha=0.0, gamma=0.0, vx=None, pressure=None):
        """Forces on numpy arrays (inputs broadcast); the interface of ``Pac2002Tyre``.

        ``gamma``, ``vx`` and ``pressure`` are accepted for that interface and ignored (the
        model has no camber, speed or pressure terms). Returns a namespace with ``fx``,
        ``fy``, ``fz`` (N), ``mux``, ``muy`` (peak friction, -) and ``mz = 0``.
        """
        fz, kappa, alpha = np.broadcast_arrays(
            *(np.asarray(v, dtype=float) for v in (fz, kappa, alpha))
        )
        if np.isnan(fz).any() or np.isnan(kappa).any() or np.isnan(alpha).any():
            raise InputError("NaN input", key="fz/kappa/alpha")
        fz = np.maximum(fz, 0.0)
        fx, fy = self.forces(fz, kappa, alpha)
        peak = self.peaks(fz)
        return SimpleNamespace(
            fx=fx, fy=fy, fz=fz, mux=peak.mu_x, muy=peak.mu_y, mz=np.zeros_like(fx)
        )

    def casadi_forces(self, fz, kappa, alpha):
        """:meth:`forces` as CasADi expressions (imports CasADi)."""
        from fsae_mbs.tyre.casadi_pac2002 import CASADI  # lazy: casadi

        return self.forces(fz, kappa, alpha, CASADI)


__all__ = ["SimplePacejkaTyre"]
