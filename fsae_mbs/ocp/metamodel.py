"""Suspension meta-model: each axle's ride height and roll as quadratics in its loads.

The method (docs/procedures.md, Suspension meta-model): sample the package's quasi-static
elastic suspension model over the left and right normal loads ``Fl``, ``Fr`` and the
spring (or heave-spring) stiffness ``K``, and fit ride height ``h`` and roll angle ``phi``
of each axle by linear least squares as a full quadratic in ``(Fl, Fr, K)``: terms 1, Fl,
Fr, K, Fl^2, Fl Fr, Fl K, Fr^2, Fr K, K^2. The fit works in kN and kN/m (as the published
table) for conditioning; inputs and outputs of :class:`QuadraticFit` are SI (N, N/m -> m
or rad).

Frame ISO 8855: ride height positive up, roll positive about +x (right side down), as
the kinematics room returns them. The evaluation is plain arithmetic, so it works on
floats, numpy arrays and CasADi expressions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from fsae_mbs.errors import FsaeMbsError, InputError

TERM_NAMES = ("1", "Fl", "Fr", "K", "Fl^2", "Fl*Fr", "Fl*K", "Fr^2", "Fr*K", "K^2")
LOAD_SCALE_N = 1.0e3  #: the fit's load unit (kN)
STIFFNESS_SCALE_N_PER_M = 1.0e3  #: the fit's stiffness unit (kN/m)

#: ``sampler(vehicle, axle, fz_left_n, fz_right_n, spring_rate_n_per_m=, heave_rate_n_per_m=)``
#: -> ``(ride_height_m, roll_rad)``, the contract of the kinematics room.
Sampler = Callable[..., tuple[float, float]]


def _terms(fl, fr, k):
    return (1.0 + 0.0 * fl, fl, fr, k, fl * fl, fl * fr, fl * k, fr * fr, fr * k, k * k)


@dataclass(frozen=True)
class QuadraticFit:
    """A full quadratic in (Fl, Fr, K), coefficients in kN and kN/m units.

    Attributes
    ----------
    coefficients : ndarray, shape (10,)
        One per :data:`TERM_NAMES`, output units (m or rad) per kN^i (kN/m)^j.
    rms_error, max_error : float
        Fit residuals over the samples, output units (m or rad).
    """

    coefficients: np.ndarray
    rms_error: float
    max_error: float

    def __call__(self, fz_left_n, fz_right_n, stiffness_n_per_m):
        """The fitted output (m or rad) at loads (N) and stiffness (N/m)."""
        terms = _terms(
            fz_left_n / LOAD_SCALE_N,
            fz_right_n / LOAD_SCALE_N,
            stiffness_n_per_m / STIFFNESS_SCALE_N_PER_M,
        )
        value = 0.0
        for coefficient, term in zip(self.coefficients, terms, strict=True):
            value = value + float(coefficient) * term
        return value


def fit_quadratic(fl_n, fr_n, k_n_per_m, values) -> QuadraticFit:
    """Least-squares full quadratic through samples (SI in, SI out).

    Raises
    ------
    InputError
        With fewer samples than the 10 terms, or a design that does not determine them.
    """
    fl, fr, k = (
        np.ravel(v) / s
        for v, s in (
            (fl_n, LOAD_SCALE_N),
            (fr_n, LOAD_SCALE_N),
            (k_n_per_m, STIFFNESS_SCALE_N_PER_M),
        )
    )
    y = np.ravel(values).astype(float)
    design = np.column_stack(_terms(fl, fr, k))
    coefficients, _, rank, _ = np.linalg.lstsq(design, y, rcond=None)
    if rank < design.shape[1]:
        raise InputError(
            f"meta-model samples determine only {rank} of the {design.shape[1]} quadratic "
            "terms: sample at least 3 loads per side and 3 stiffnesses"
        )
    residual = design @ coefficients - y
    return QuadraticFit(
        coefficients,
        float(np.sqrt(np.mean(residual**2))),
        float(np.max(np.abs(residual))),
    )


@dataclass(frozen=True)
class AxleMetaModel:
    """Ride height and roll of one axle against its wheel loads and spring stiffness.

    Attributes
    ----------
    axle : str
        ``"front"`` or ``"rear"``.
    stiffness : str
        ``"spring"`` (coil-over rate) or ``"heave"`` (heave-spring rate): what ``K`` is.
    baseline_stiffness_n_per_m : float
        The set-up's value of that stiffness, N/m.
    ride_height : QuadraticFit
        Ride height, m.
    roll : QuadraticFit
        Roll angle, rad.
    load_range_n, stiffness_range_n_per_m : tuple of float
        The sampled box (use the fit inside it).
    samples : int
        Number of suspension solves fitted.
    unreachable : int
        Sampled cases the suspension could not reach (beyond its travel), left out.
    """

    axle: str
    stiffness: str
    baseline_stiffness_n_per_m: float
    ride_height: QuadraticFit
    roll: QuadraticFit
    load_range_n: tuple[float, float]
    stiffness_range_n_per_m: tuple[float, float]
    samples: int
    unreachable: int = 0

    def fit_errors(self) -> dict[str, float]:
        """RMS and largest residuals: ride height in mm, roll in deg."""
        return {
            "ride_height_rms_mm": 1e3 * self.ride_height.rms_error,
            "ride_height_max_mm": 1e3 * self.ride_height.max_error,
            "roll_rms_deg": float(np.degrees(self.roll.rms_error)),
            "roll_max_deg": float(np.degrees(self.roll.max_error)),
        }


def _default_sampler() -> Sampler:
    from fsae_mbs.kinematics import axle_ride_height_and_roll  # lazy: scipy

    return axle_ride_height_and_roll


def baseline_stiffness(vehicle, axle: str, stiffness: str) -> float:
    """The set-up's spring rate (``"spring"``) or the axle's heave rate (``"heave"``), N/m."""
    if stiffness == "spring":
        return float(vehicle.setup.axle(axle).spring_rate_n_per_m)
    if stiffness == "heave":
        return float(vehicle.axle(axle).heave_spring_rate_n_per_m)
    raise InputError(f"stiffness must be 'spring' or 'heave', got {stiffness!r}")


def fit_axle_metamodel(
    vehicle,
    axle: str,
    load_range_n: tuple[float, float] = (50.0, 2200.0),
    stiffness_range_n_per_m: tuple[float, float] | None = None,
    loads_per_side: int = 8,
    stiffnesses: int = 4,
    min_axle_load_n: float = 600.0,
    stiffness: str = "spring",
    sampler: Sampler | None = None,
) -> AxleMetaModel:
    """Sample the suspension model of one axle and fit the quadratic meta-model.

    Parameters
    ----------
    vehicle : Vehicle
        The car with its set-up.
    axle : str
        ``"front"`` or ``"rear"``.
    load_range_n : (float, float)
        Range of each wheel's normal load, N.
    stiffness_range_n_per_m : (float, float), optional
        Range of the stiffness; default the baseline -40 % to +40 % (for a heave spring
        without a baseline: 0 to 100 kN/m).
    loads_per_side, stiffnesses : int
        Grid sizes (a tensor grid is sampled).
    min_axle_load_n : float
        Cases whose two loads sum below this are not sampled (no car reaches them: they
        would drop the axle to full droop), N. Cases the suspension cannot reach within its
        travel are left out too, and counted.
    stiffness : str
        ``"spring"`` or ``"heave"``.
    sampler : callable, optional
        The suspension model; default
        :func:`fsae_mbs.kinematics.axle_ride_height_and_roll`.
    """
    sampler = sampler or _default_sampler()
    k0 = baseline_stiffness(vehicle, axle, stiffness)
    if stiffness_range_n_per_m is None:
        stiffness_range_n_per_m = (0.6 * k0, 1.4 * k0) if k0 > 0 else (0.0, 1.0e5)
    loads = np.linspace(*load_range_n, loads_per_side)
    rates = np.linspace(*stiffness_range_n_per_m, stiffnesses)
    fl, fr, k = (a.ravel() for a in np.meshgrid(loads, loads, rates, indexing="ij"))
    keep = fl + fr >= min_axle_load_n
    fl, fr, k = fl[keep], fr[keep], k[keep]
    key = "spring_rate_n_per_m" if stiffness == "spring" else "heave_rate_n_per_m"
    samples, reached = _sample(sampler, vehicle, axle, fl, fr, {key: k})
    if reached.sum() < 3 * len(TERM_NAMES):
        raise InputError(
            f"the {axle} suspension model reached only {int(reached.sum())} of {fl.size} "
            "sampled load cases (travel limits): narrow the load range",
            key="load_range_n",
        )
    fl, fr, k, samples = fl[reached], fr[reached], k[reached], samples[reached]
    return AxleMetaModel(
        axle=axle,
        stiffness=stiffness,
        baseline_stiffness_n_per_m=k0,
        ride_height=fit_quadratic(fl, fr, k, samples[:, 0]),
        roll=fit_quadratic(fl, fr, k, samples[:, 1]),
        load_range_n=(float(load_range_n[0]), float(load_range_n[1])),
        stiffness_range_n_per_m=(
            float(stiffness_range_n_per_m[0]),
            float(stiffness_range_n_per_m[1]),
        ),
        samples=int(fl.size),
        unreachable=int((~reached).sum()),
    )


def _sample(sampler, vehicle, axle, fl, fr, rate) -> tuple[np.ndarray, np.ndarray]:
    """Ride height and roll at every case; cases beyond the travel are marked unreached."""
    try:  # the kinematics room's model takes arrays
        ride, roll = sampler(vehicle, axle, fl, fr, **rate)
        samples = np.column_stack(
            [np.broadcast_to(ride, fl.shape), np.broadcast_to(roll, fl.shape)]
        )
        return samples, np.all(np.isfinite(samples), axis=1)
    except (FsaeMbsError, ValueError, TypeError):
        pass  # some case beyond the travel (or a scalar-only model): one case at a time
    samples = np.full((fl.size, 2), np.nan)
    name, values = next(iter(rate.items()))
    for i in range(fl.size):
        try:
            samples[i] = sampler(
                vehicle, axle, float(fl[i]), float(fr[i]), **{name: float(values[i])}
            )
        except (FsaeMbsError, ValueError):
            continue
    return samples, np.all(np.isfinite(samples), axis=1)
