"""The PAC2002 (Magic Formula 5.2) tyre: a ``.tir`` file bound to its equations.

Frame: ISO / TYDEX-W wheel axes (x forward along the wheel heading in the road plane,
y left, z up along the road normal). Inputs and outputs are SI: N, -, rad, m/s, Pa,
N m. Signs: ``kappa > 0`` driving; ``tan(alpha) = V_cy / |V_cx|`` (a normal tyre gives
``Fy < 0`` for ``alpha > 0``); ``gamma > 0`` when the wheel top leans to the right
(-y); ``My < 0`` when rolling forward. :mod:`fsae_mbs.tyre.axes` maps car wheels to
these axes.

Operating ranges (the ``*_RANGE`` blocks)
-----------------------------------------
- ``VERTICAL_FORCE_RANGE``: forces are computed with ``Fz`` clamped to ``[FZMIN, FZMAX]``;
  below FZMIN every force and moment is then scaled by ``Fz / FZMIN``, so the tyre keeps
  the friction coefficient of FZMIN and unloads linearly to zero at ``Fz = 0``
  (``Fz < 0`` counts as 0: a tyre carries no tension).
- ``LONG_SLIP_RANGE`` (KPUMIN/KPUMAX) and ``SLIP_ANGLE_RANGE`` (ALPMIN/ALPMAX): the slips
  are clamped to the range (the Magic Formula is flat there; clamping alpha also keeps
  ``tan(alpha)`` finite; without the block alpha is clamped to +-1.5 rad).
- ``INCLINATION_ANGLE_RANGE``: read (``tyre.ranges``) but **not** applied: Formula SAE
  tyres run beyond the usual +-3 deg, and clamping camber makes the forces kink.
- ``INFLATION_PRESSURE_RANGE``: a pressure outside [PRESMIN, PRESMAX] is an input error.

Other conventions
-----------------
- ``pressure=None`` means INFLPRES (or NOMPRES). Files without NOMPRES have no pressure
  model and ignore the pressure.
- ``vx=None`` means LONGVL, the speed of the fit (only My and backward rolling use vx).
- Backward rolling (``vx < 0``) is the forward tyre turned half a turn about z: slips
  are defined with ``|vx|`` (``kappa = -V_sx / |V_cx|``, ``tan(alpha) = V_cy / |V_cx|``,
  as in :mod:`fsae_mbs.tyre.transient`), the forward equations are evaluated at
  ``(-kappa, -alpha, -gamma, |vx|)`` and Fx, Fy, Mx, My change sign (Mz does not). The
  forces then oppose the slip velocities whichever way the wheel rolls; for a symmetric
  tyre Fx and Fy keep their sign and only Mz (the trail now ahead of the contact)
  flips. MFeval instead flips Fx and Fy for the same kappa, which pairs with a slip
  ratio signed by ``V_cx`` rather than ``|V_cx|``: with the ``|V_cx|`` slips of the
  transient model that would turn braking into driving when the car rolls back.
- USE_MODE: its units digit selects the slip forces in Adams; this model always
  computes combined slip. Its tens digit >= 1 means transient (relaxation) on:
  ``tyre.transient`` reports it and :mod:`fsae_mbs.tyre.transient` provides the model.
- TYRESIDE: a file fitted for one side, used on the other, is mirrored about the
  wheel's x-z plane (``tyre.for_side("right")``): ``alpha -> -alpha``,
  ``gamma -> -gamma`` on input, ``Fy, Mz, Mx -> -Fy, -Mz, -Mx`` on output, so conicity
  and ply-steer change side as they do on a real car. 'SYMMETRIC' (or no TYRESIDE)
  files are never mirrored.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import NamedTuple

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.tyre.coefficients import REQUIRED, TirData, complete_coefficients, load_tir
from fsae_mbs.tyre.magic_formula import evaluate_arrays, limit_inputs
from fsae_mbs.tyre.scalar import OperatingPoint, vertical_q_fz1

SIDES = ("left", "right")


@dataclass(frozen=True)
class TyreOutput:
    """Steady-state forces and moments at the contact point, ISO-W axes.

    Attributes
    ----------
    fx, fy : ndarray or float
        Longitudinal and lateral force, N.
    fz : ndarray or float
        The vertical load the forces belong to (input, limited to >= 0), N.
    mx, my, mz : ndarray or float
        Overturning, rolling-resistance and aligning moment, N m.
    kxk : ndarray or float
        Longitudinal slip stiffness dFx0/dkappa at kappa = 0, N.
    kya : ndarray or float
        Cornering stiffness dFy0/dalpha at alpha = 0, N/rad (negative in ISO axes:
        ``|kya|`` is the usual cornering stiffness).
    trail : ndarray or float
        Pneumatic trail t, m.
    mzr : ndarray or float
        Residual aligning torque, N m.
    mux, muy : ndarray or float
        Peak friction coefficients of the pure-slip curves, -.
    sigma_kappa, sigma_alpha : ndarray or float
        Longitudinal and lateral relaxation lengths, m.
    """

    fx: np.ndarray
    fy: np.ndarray
    fz: np.ndarray
    mx: np.ndarray
    my: np.ndarray
    mz: np.ndarray
    kxk: np.ndarray
    kya: np.ndarray
    trail: np.ndarray
    mzr: np.ndarray
    mux: np.ndarray
    muy: np.ndarray
    sigma_kappa: np.ndarray
    sigma_alpha: np.ndarray


class RollingResistance(NamedTuple):
    """Rolling-resistance terms: ``My = -R0 Fz (QSY1 + QSY2 Fx/Fz0 + QSY3 |V/V0| + QSY4 (V/V0)^4)``.

    Attributes
    ----------
    coefficient : float
        QSY1, the rolling-resistance coefficient at low speed (My / (R0 Fz)), -.
    fx_term, speed_term, speed4_term : float
        QSY2, QSY3, QSY4, -.
    reference_speed : float
        LONGVL, m/s.
    """

    coefficient: float
    fx_term: float
    speed_term: float
    speed4_term: float
    reference_speed: float


_CHUNK = 1 << 15


class Pac2002Tyre:
    """A PAC2002 / Magic Formula 5.2 tyre (MF 6.1 files too), see the module doc.

    Build it with :meth:`from_tir`. The object is immutable: ``with_road_friction``,
    ``with_coefficients`` and ``for_side`` return new tyres.

    Attributes
    ----------
    coefficients : dict
        Every coefficient by upper-case name, SI units, defaults filled in (scaling
        factors 1); the same numbers the equations use (for CasADi rebuilds etc.).
    source : Path or None
        The property file.
    fittyp : int
        6 (MF 5.2 / PAC2002) or 61 (MF 6.1).
    tyre_side : str
        'LEFT', 'RIGHT' or 'SYMMETRIC' as fitted.
    mirrored : bool
        True if this object mirrors the file's side (see ``for_side``).
    """

    def __init__(self, data: TirData, mirrored: bool = False):
        self._data = data
        self.coefficients = dict(data.coefficients)
        self.source = data.source
        self.fittyp = data.fittyp
        self.tyre_side = data.tyre_side
        self.use_mode = data.use_mode
        self.has_pressure_model = data.has_pressure_model
        self.mirrored = mirrored
        self._operating_points: dict[float | None, OperatingPoint] = {}

    def __getstate__(self) -> dict:
        """Pickled without the per-pressure fast paths (closures, rebuilt on first use)."""
        return {**self.__dict__, "_operating_points": {}}

    # -- construction --------------------------------------------------------------
    @classmethod
    def from_tir(cls, path: str | Path) -> Pac2002Tyre:
        """Read a TeimOrbit ``.tir`` property file.

        Parameters
        ----------
        path : path-like
            PAC2002 / MF 5.2 or MF 6.1 property file.

        Raises
        ------
        InputError
            Malformed line, unknown FITTYP (both name the line), or a missing
            required coefficient (names it and the file).
        """
        return cls(load_tir(path))

    @classmethod
    def from_file(cls, path: str | Path) -> Pac2002Tyre:
        """:meth:`from_tir`, under the name every file-read tyre model carries
        (:mod:`fsae_mbs.tyre.model`)."""
        return cls.from_tir(path)

    @classmethod
    def from_coefficients(
        cls,
        coefficients: dict[str, float],
        fittyp: int = 6,
        tyre_side: str = "SYMMETRIC",
        use_mode: int = 4,
        source: str | Path | None = None,
    ) -> Pac2002Tyre:
        """A tyre from a coefficient dictionary (upper-case names, SI; defaults filled).

        Parameters
        ----------
        coefficients : dict
            At least the coefficients of ``coefficients.REQUIRED``.
        fittyp : int
            6 (MF 5.2) or 61 (MF 6.1).
        tyre_side : str
            'LEFT', 'RIGHT' or 'SYMMETRIC'.
        use_mode : int
            Adams USE_MODE (tens digit >= 1: transient).
        source : path-like, optional
            Recorded as ``tyre.source``.
        """
        values = {k.upper(): float(v) for k, v in coefficients.items()}
        missing = [k for k in REQUIRED if k not in values]
        if missing:
            raise InputError(f"missing required coefficient(s): {', '.join(missing)}", source)
        if fittyp not in (6, 61):
            raise InputError(f"fittyp must be 6 or 61, got {fittyp!r}", source)
        data = TirData(
            complete_coefficients(values),
            fittyp,
            tyre_side.upper(),
            use_mode,
            "NOMPRES" in values or "INFLPRES" in values,
            None if source is None else Path(source),
        )
        return cls(data)

    def with_coefficients(self, **values: float) -> Pac2002Tyre:
        """A new tyre with some coefficients replaced (upper-case names, SI)."""
        unknown = [k for k in values if k.upper() not in self.coefficients]
        if unknown:
            raise InputError(f"unknown coefficient(s): {', '.join(unknown)}", file=self.source)
        merged = {**self.coefficients, **{k.upper(): float(v) for k, v in values.items()}}
        data = replace(self._data, coefficients=complete_coefficients(merged))
        return type(self)(data, self.mirrored)  # a subclass (a plug-in) keeps its class

    def with_road_friction(self, factor: float) -> Pac2002Tyre:
        """A new tyre on a road whose friction is ``factor`` times the test surface's.

        Applied through the friction scalings: LMUX and LMUY are multiplied by
        ``factor`` (the file itself is not changed).
        """
        if not (factor > 0.0 and math.isfinite(factor)):
            raise InputError(f"road friction factor must be > 0, got {factor!r}")
        c = self.coefficients
        return self.with_coefficients(LMUX=c["LMUX"] * factor, LMUY=c["LMUY"] * factor)

    def for_side(self, side: str) -> Pac2002Tyre:
        """The tyre to mount on the car's ``'left'`` or ``'right'`` side.

        A LEFT (RIGHT) file used on the right (left) is mirrored; SYMMETRIC files and
        files used on their own side are returned as they are.
        """
        side = side.lower()
        if side not in SIDES:
            raise InputError(f"side must be 'left' or 'right', got {side!r}")
        mirror = self.tyre_side not in ("SYMMETRIC", side.upper())
        return self if mirror == self.mirrored else type(self)(self._data, mirror)

    # -- properties ----------------------------------------------------------------
    @property
    def unloaded_radius(self) -> float:
        """Free tyre radius R0, m."""
        return self.coefficients["UNLOADED_RADIUS"]

    @property
    def nominal_load(self) -> float:
        """Nominal load FNOMIN, N."""
        return self.coefficients["FNOMIN"]

    @property
    def width(self) -> float:
        """Nominal section width, m."""
        return self.coefficients["WIDTH"]

    @property
    def nominal_pressure(self) -> float:
        """NOMPRES, the reference of the pressure terms, Pa (0 without pressure model)."""
        return self.coefficients["NOMPRES"]

    @property
    def inflation_pressure(self) -> float:
        """INFLPRES, the pressure used when none is given, Pa."""
        return self.coefficients["INFLPRES"]

    @property
    def transient(self) -> bool:
        """True if USE_MODE asks for relaxation (tens digit >= 1)."""
        return (self.use_mode // 10) % 10 >= 1

    @property
    def ranges(self) -> dict[str, tuple[float, float]]:
        """The validity ranges of the file (SI): fz, kappa, alpha, gamma, pressure."""
        c = self.coefficients
        return {
            "fz": (c["FZMIN"], c["FZMAX"]),
            "kappa": (c["KPUMIN"], c["KPUMAX"]),
            "alpha": (c["ALPMIN"], c["ALPMAX"]),
            "gamma": (c["CAMMIN"], c["CAMMAX"]),
            "pressure": (c["PRESMIN"], c["PRESMAX"]),
        }

    @property
    def rolling_resistance(self) -> RollingResistance:
        """The rolling-resistance terms QSY1-QSY4 (see :class:`RollingResistance`)."""
        c = self.coefficients
        return RollingResistance(c["QSY1"], c["QSY2"], c["QSY3"], c["QSY4"], c["LONGVL"])

    # -- pressure ------------------------------------------------------------------
    def pressure_or_default(self, pressure: float | None) -> float:
        """``pressure`` checked against the file's range, or INFLPRES when None, Pa."""
        if pressure is None or not self.has_pressure_model:
            return self.inflation_pressure
        low, high = self.ranges["pressure"]
        if not low <= pressure <= high:
            raise InputError(
                f"inflation pressure {pressure:g} Pa outside the file's range "
                f"[{low:g}, {high:g}] Pa",
                file=self.source,
                key="INFLATION_PRESSURE_RANGE",
            )
        return float(pressure)

    def _dpi(self, pressure: float | None) -> float:
        nominal = self.nominal_pressure
        if nominal <= 0.0:
            return 0.0
        return (self.pressure_or_default(pressure) - nominal) / nominal

    # -- vertical ------------------------------------------------------------------
    def vertical_stiffness(self, pressure: float | None = None) -> float:
        """Vertical stiffness at the nominal load, ``Cz0 (1 + PFZ1 dpi)``, N/m."""
        c = self.coefficients
        return c["VERTICAL_STIFFNESS"] * (1.0 + c["PFZ1"] * self._dpi(pressure))

    def _q_fz1(self) -> float:
        return vertical_q_fz1(self.coefficients)

    def vertical_force(self, deflection_m, deflection_rate_m_per_s=0.0, pressure=None):
        """Vertical tyre force from the radial deflection and its rate, N (>= 0).

        ``Fz = (1 + PFZ1 dpi) Fz0 (Q_FZ1 rho/R0 + Q_FZ2 (rho/R0)^2) + VERTICAL_DAMPING
        rho_dot``, zero when the tyre leaves the road (``rho <= 0``) and never negative
        (no tension). With ``Q_FZ2 = 0`` (PAC2002) this is ``Cz rho + Cd rho_dot``.

        Parameters
        ----------
        deflection_m : float or array
            Radial deflection rho = R0 - loaded radius, m (> 0 in contact).
        deflection_rate_m_per_s : float or array
            d rho / dt, m/s.
        pressure : float, optional
            Inflation pressure, Pa.
        """
        c = self.coefficients
        rho = np.asarray(deflection_m, dtype=float)
        x = np.maximum(rho, 0.0) / c["UNLOADED_RADIUS"]
        spring = (
            (1.0 + c["PFZ1"] * self._dpi(pressure))
            * c["FNOMIN"]
            * (self._q_fz1() * x + c["Q_FZ2"] * x**2)
        )
        force = spring + c["VERTICAL_DAMPING"] * np.asarray(deflection_rate_m_per_s, dtype=float)
        force = np.where(rho > 0.0, np.maximum(force, 0.0), 0.0)
        return force[()]

    def deflection(self, fz, pressure=None):
        """Static radial deflection rho at load ``fz`` (inverse of the spring), m."""
        c = self.coefficients
        load = np.maximum(np.asarray(fz, dtype=float), 0.0)
        scale = (1.0 + c["PFZ1"] * self._dpi(pressure)) * c["FNOMIN"]
        a, b = c["Q_FZ2"], self._q_fz1()
        ratio = load / scale
        if a == 0.0:
            x = ratio / b
        else:
            x = (-b + np.sqrt(b * b + 4.0 * a * ratio)) / (2.0 * a)
        return (x * c["UNLOADED_RADIUS"])[()]

    def loaded_radius(self, fz, pressure=None):
        """Loaded radius (wheel centre to road) at load ``fz``, standing still, m.

        ``R_l = R0 Q_RE0 - rho(fz)`` (MF-Tyre; MFeval ``calculateRhoRl61`` at zero speed
        and no Fx, Fy influence).
        """
        radius = self.unloaded_radius * self.coefficients["Q_RE0"] - self.deflection(fz, pressure)
        return np.maximum(radius, 0.0)[()]

    def effective_rolling_radius(self, fz, omega=None, vx=None, pressure=None):
        """Effective rolling radius ``R_e = V_x / Omega`` of a free-rolling wheel, m.

        ``R_e = R_Omega - (Fz0 / Cz) (DREFF atan(BREFF Fz/Fz0) + FREFF Fz/Fz0)`` with the
        free radius ``R_Omega = R0 (Q_RE0 + Q_V1 (Omega R0 / V0)^2)`` (Besselink et al.
        2010, Eq. 7). Give the wheel spin ``omega`` (rad/s) or the speed ``vx`` (m/s,
        then Omega = vx / R_e is iterated); neither means standing still.
        """
        c = self.coefficients
        load = np.maximum(np.asarray(fz, dtype=float), 0.0)
        fz0, r0 = c["FNOMIN"], c["UNLOADED_RADIUS"]
        cz = self.vertical_stiffness(pressure)
        drop = (fz0 / cz) * (
            c["DREFF"] * np.arctan(c["BREFF"] * load / fz0) + c["FREFF"] * load / fz0
        )

        def radius(spin):
            return r0 * (c["Q_RE0"] + c["Q_V1"] * (spin * r0 / c["LONGVL"]) ** 2) - drop

        if omega is not None:
            return radius(np.asarray(omega, dtype=float))[()]
        re = radius(0.0)
        if vx is not None:
            for _ in range(20):
                re = radius(np.asarray(vx, dtype=float) / re)
        return np.asarray(re)[()]

    # -- forces --------------------------------------------------------------------
    def evaluate(self, fz, kappa=0.0, alpha=0.0, gamma=0.0, vx=None, pressure=None) -> TyreOutput:
        """Steady-state forces and moments, vectorised (inputs broadcast together).

        Parameters
        ----------
        fz : float or array
            Vertical load, N (< 0 is read as 0).
        kappa : float or array
            Longitudinal slip ratio, - (> 0 driving; -1 locked wheel).
        alpha : float or array
            Slip angle, rad (ISO sign).
        gamma : float or array
            Inclination angle, rad (ISO sign: top leaning to the right is positive).
        vx : float or array, optional
            Longitudinal speed of the wheel centre, m/s; default LONGVL.
        pressure : float or array, optional
            Inflation pressure, Pa; default INFLPRES.

        Returns
        -------
        TyreOutput
            Floats for scalar inputs, arrays otherwise.

        Raises
        ------
        InputError
            On NaN inputs or a pressure outside the file's range.
        """
        c = self.coefficients
        if vx is None:
            vx = c["LONGVL"]
        p = self._pressures(pressure)
        fz, kappa, alpha, gamma, vx, p = np.broadcast_arrays(
            *(np.asarray(v, dtype=float) for v in (fz, kappa, alpha, gamma, vx, p))
        )
        _reject_nan(fz=fz, kappa=kappa, alpha=alpha, gamma=gamma, vx=vx)
        shape = fz.shape
        flat = [np.ravel(v) for v in (fz, kappa, alpha, gamma, vx, p)]
        if fz.size <= _CHUNK:
            out = self._evaluate_flat(*flat)
        else:  # chunks stay in cache: about 2x faster on 10^6 points
            out = {key: np.empty(fz.size) for key in TyreOutput.__annotations__}
            for start in range(0, fz.size, _CHUNK):
                part = slice(start, start + _CHUNK)
                for key, values in self._evaluate_flat(*(v[part] for v in flat)).items():
                    out[key][part] = values
        return TyreOutput(**{k: v.reshape(shape)[()] for k, v in out.items()})

    def _pressures(self, pressure):
        """Pressure(s) for ``evaluate``: INFLPRES for None, range-checked arrays otherwise."""
        if pressure is None or not self.has_pressure_model or np.ndim(pressure) == 0:
            return self.pressure_or_default(None if pressure is None else float(pressure))
        values = np.asarray(pressure, dtype=float)
        _reject_nan(pressure=values)
        low, high = self.ranges["pressure"]
        if values.min() < low or values.max() > high:
            raise InputError(
                f"inflation pressure outside the file's range [{low:g}, {high:g}] Pa",
                file=self.source,
                key="INFLATION_PRESSURE_RANGE",
            )
        return values

    def _evaluate_flat(self, fz, kappa, alpha, gamma, vx, pressure) -> dict:
        c = self.coefficients
        limited = limit_inputs(c, fz, kappa, alpha, gamma, vx, self.mirrored)
        side, direction, unload = limited.side, limited.direction, limited.unload
        out = evaluate_arrays(
            c,
            self.fittyp == 61,
            limited.fz,
            limited.kappa,
            limited.alpha,
            limited.gamma,
            limited.vx,
            pressure,
        )
        for key in ("kxk", "kya", "mzr"):
            out[key] = out[key] * unload
        out["fx"] = out["fx"] * (unload * direction)
        out["fy"] = out["fy"] * (unload * direction * side)
        out["mz"] = out["mz"] * (unload * side)
        out["mx"] = out["mx"] * (unload * direction * side)
        out["my"] = out["my"] * (unload * direction)
        out["mzr"] = out["mzr"] * side
        out["fz"] = limited.load
        return {key: out[key] for key in TyreOutput.__annotations__}

    def operating_point(self, pressure: float | None = None) -> OperatingPoint:
        """The scalar fast path bound to one pressure (cached per pressure).

        See :class:`fsae_mbs.tyre.scalar.OperatingPoint`; its ``forces`` method returns
        ``(fx, fy, mz, mx, my)`` for one wheel in pure ``math``.
        """
        point = self._operating_points.get(pressure)
        if point is None:
            p = self.pressure_or_default(pressure)
            point = OperatingPoint(self.coefficients, self.fittyp == 61, p, self.mirrored)
            self._operating_points[pressure] = point
        return point

    def forces_scalar(self, fz, kappa, alpha, gamma, vx, pressure=None):
        """``(fx, fy, mz, mx, my)`` of one wheel through the scalar fast path.

        Same conventions and results (to 1e-9) as :meth:`evaluate`; for speed, keep
        ``tyre.operating_point(pressure)`` and call its ``forces`` directly.
        """
        return self.operating_point(pressure).forces(fz, kappa, alpha, gamma, vx)

    def relaxation_lengths(self, fz, gamma=0.0, pressure=None):
        """``(sigma_kappa, sigma_alpha)`` at load ``fz`` and inclination ``gamma``, m."""
        out = self.evaluate(fz, 0.0, 0.0, gamma, pressure=pressure)
        return out.sigma_kappa, out.sigma_alpha

    def __repr__(self) -> str:
        side = f", mirrored from {self.tyre_side}" if self.mirrored else ""
        return f"{type(self).__name__}({self.source}, FITTYP {self.fittyp}{side})"


def _reject_nan(**arrays: np.ndarray) -> None:
    for name, values in arrays.items():
        if np.isnan(values).any():
            raise InputError(f"tyre input {name} is NaN")
