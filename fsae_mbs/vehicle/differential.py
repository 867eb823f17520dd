"""The rear differential's law, written once for every layer.

Signs (ISO 8855 left and right; SI):

- ``T_in``: the torque into the differential (its carrier), N m; > 0 driving (the drive
  ramp of a clutch pack), < 0 in overrun (engine braking: the coast ramp).
- ``dw = w_right - w_left``: the rear wheels' speed difference, rad/s (speeds positive
  rolling forward; > 0 in a left turn, the right wheel outside).
- ``T_lock``: the locking torque, moved by the differential from the right wheel to the
  left one, N m. The wheels get (torques positive driving)

      T_left = T_in / 2 + T_lock,        T_right = T_in / 2 - T_lock,

  so ``T_left - T_right = 2 T_lock``. A coupling that drags moves torque from the faster
  wheel to the slower: ``T_lock`` has the sign of ``dw``.

The kinds (:data:`KINDS`):

- ``open``: ``T_lock = 0``, equal torques at any speeds.
- ``spool`` (locked axle): ``dw = 0``, a constraint; ``T_lock`` is its reaction, the split
  the tyres demand.
- ``viscous`` coupling: ``T_lock = k dw``, k in N m s/rad.
- ``limited_slip``: clutch packs clamped by the input torque through ramps, capacity

      C = P + (|T_in| / 2) (B - 1) / (B + 1),   B = B_drive (T_in >= 0), B_coast (T_in < 0),

  P the preload (N m), B the bias ratio of the ramp the torque loads. The pack is locked
  (``dw = 0``) while ``|T_lock| <= C``, i.e. ``|T_left - T_right| <= 2 C``; slipping, it
  carries ``T_lock = C sign(dw)``: the slower wheel gets ``T_in / 2 + C``, the faster
  ``T_in / 2 - C``, whose ratio is B without preload (the bias ratio's definition).
  A vehicle file gives one bias ratio; :meth:`Differential.from_powertrain` uses it for
  both ramps (a symmetric unit).

Each law is written once against a math backend ``ops`` (:class:`~fsae_mbs.tyre.backend.
MathBackend`): :data:`~fsae_mbs.tyre.backend.NUMPY` (the default: floats and arrays),
:data:`~fsae_mbs.tyre.backend.FLOAT` (plain floats, the full model's per-step path) or
``fsae_mbs.tyre.casadi_pac2002.CASADI`` (symbolic, for the optimal control; this module
never imports CasADi). The corners ``|x|`` and the clamp to ``[-C, C]`` are exact by
default; ``width_nm > 0`` rounds them for a gradient-based solver with
``|x| ~ sqrt(x^2 + w^2)`` (too large by at most w, at x = 0), which makes the clamp
``(|x + C| - |x - C|) / 2`` short of C by at most ``w / 2`` at its corners.
"""

from __future__ import annotations

from dataclasses import dataclass

from fsae_mbs.errors import InputError
from fsae_mbs.tyre.backend import NUMPY, MathBackend

KINDS = ("open", "spool", "viscous", "limited_slip")
#: Speed difference over which a slipping clutch pack's torque builds up from zero to its
#: capacity in the speed form (a regularised dry friction), rad/s: the full model's.
SLIP_ZONE_RAD_PER_S = 0.2


def _abs(x, width, ops: MathBackend):
    """``|x|``, or ``sqrt(x^2 + width^2)`` for a smoothing width > 0."""
    return ops.abs(x) if width == 0.0 else ops.sqrt(x * x + width * width)


def _clamp(x, limit, width, ops: MathBackend):
    """``x`` held within ``[-limit, limit]``: ``(|x + limit| - |x - limit|) / 2``."""
    return 0.5 * (_abs(x + limit, width, ops) - _abs(x - limit, width, ops))


@dataclass(frozen=True)
class Differential:
    """A rear differential: its kind and numbers (see the module doc for the law).

    Attributes
    ----------
    kind : str
        One of :data:`KINDS`.
    preload_nm : float
        Clutch-pack preload P, N m (``limited_slip``).
    drive_bias_ratio, coast_bias_ratio : float
        Bias ratio B of the drive ramp (``T_in >= 0``) and of the coast ramp, >= 1
        (``limited_slip``; 1 is an open differential plus the preload).
    viscous_nm_s_per_rad : float
        Viscous coupling k, N m s/rad (``viscous``).
    """

    kind: str
    preload_nm: float = 0.0
    drive_bias_ratio: float = 1.0
    coast_bias_ratio: float = 1.0
    viscous_nm_s_per_rad: float = 0.0

    def __post_init__(self):
        if self.kind not in KINDS:
            raise InputError(f"unknown differential {self.kind!r}; known: {', '.join(KINDS)}")
        if not self.preload_nm >= 0.0 or not self.viscous_nm_s_per_rad >= 0.0:
            raise InputError("preload and viscous coupling must be >= 0")
        if not (self.drive_bias_ratio >= 1.0 and self.coast_bias_ratio >= 1.0):
            raise InputError("bias ratios must be >= 1")

    @classmethod
    def from_powertrain(cls, powertrain) -> Differential:
        """The differential of a :class:`~fsae_mbs.vehicle.Powertrain`: its one bias ratio
        on both ramps."""
        bias = powertrain.differential_bias_ratio
        return cls(powertrain.differential, powertrain.differential_preload_nm, bias, bias)

    @classmethod
    def from_double_track(cls, vehicle) -> Differential:
        """The viscous coupling of a :class:`~fsae_mbs.vehicle.double_track.
        DoubleTrackVehicle`."""
        return cls("viscous", viscous_nm_s_per_rad=vehicle.differential_stiffness_nm_s_per_rad)

    def capacity_nm(self, input_torque_nm, ops: MathBackend = NUMPY, width_nm: float = 0.0):
        """Largest locking torque C the unit holds without its wheels slipping apart, N m.

        ``limited_slip``: ``P + (|T_in| / 2) (B - 1) / (B + 1)`` with the ramp ``T_in``
        loads, written ``P + (T+ / 2) r_drive + (T- / 2) r_coast`` with
        ``T+- = (|T_in| +- T_in) / 2`` (one of them is 0; exact in floating point, and
        continuous at ``T_in = 0`` when smoothed); ``open`` and ``viscous`` hold none
        locked (0), a ``spool`` any (inf).
        """
        if self.kind == "spool":
            return float("inf")
        if self.kind != "limited_slip":
            return 0.0 * input_torque_nm
        size = _abs(input_torque_nm, width_nm, ops)
        drive, coast = 0.5 * (size + input_torque_nm), 0.5 * (size - input_torque_nm)
        return (
            self.preload_nm
            + 0.5 * drive * (self.drive_bias_ratio - 1.0) / (self.drive_bias_ratio + 1.0)
            + 0.5 * coast * (self.coast_bias_ratio - 1.0) / (self.coast_bias_ratio + 1.0)
        )

    def locking_torque_nm(
        self,
        input_torque_nm,
        speed_difference_rad_per_s,
        ops: MathBackend = NUMPY,
        zone_rad_per_s: float = SLIP_ZONE_RAD_PER_S,
        width_nm: float = 0.0,
    ):
        """``T_lock`` from the wheels' speed difference ``dw``, N m (the speed form).

        ``open`` 0; ``viscous`` ``k dw``; ``limited_slip`` the regularised dry friction
        ``C dw / zone`` held within ``[-C, C]`` (the full model's friction element). A
        ``spool`` has no speed form (``dw = 0`` is its constraint): ValueError.
        """
        if self.kind == "spool":
            raise ValueError("a spool's locking torque is its constraint's reaction")
        if self.kind == "open":
            return 0.0 * speed_difference_rad_per_s
        if self.kind == "viscous":
            return self.viscous_nm_s_per_rad * speed_difference_rad_per_s
        capacity = self.capacity_nm(input_torque_nm, ops, width_nm)
        friction = capacity * speed_difference_rad_per_s / zone_rad_per_s
        return _clamp(friction, capacity, width_nm, ops)

    def held_locking_torque_nm(
        self, input_torque_nm, demanded_nm, ops: MathBackend = NUMPY, width_nm: float = 0.0
    ):
        """``T_lock`` in steady state when the tyres demand ``demanded_nm``, N m.

        ``demanded_nm`` is the locking torque of a locked axle, ``(T_left - T_right) / 2``
        of the split the tyres ask for. ``spool`` gives it; ``limited_slip`` holds it while
        ``|demand| <= C`` and slips at ``C`` beyond, towards the wheel that demands more
        (it is the slower one: the other spins up); ``open`` 0. A ``viscous`` coupling
        carries ``k dw`` whatever the demand: use :meth:`locking_torque_nm`.
        """
        if self.kind == "viscous":
            raise ValueError("a viscous coupling's torque follows the speeds, not the demand")
        if self.kind == "spool":
            return demanded_nm
        if self.kind == "open":
            return 0.0 * demanded_nm
        return _clamp(demanded_nm, self.capacity_nm(input_torque_nm, ops, width_nm), width_nm, ops)

    def largest_input_torque_nm(
        self,
        limit_left_nm,
        limit_right_nm,
        speed_difference_rad_per_s=0.0,
        coast: bool = False,
        ops: MathBackend = NUMPY,
    ):
        """Largest ``|T_in|`` with each wheel's torque within its tyre's limit, N m.

        ``limit_left_nm``, ``limit_right_nm`` >= 0: the largest torque each wheel's tyre
        takes (driving, or braking with ``coast``). ``spool``: ``l + r``. A fixed locking
        torque L (``open`` 0, ``viscous`` ``k dw``; its sign flips in overrun, where the
        wheels' torques are negative): ``2 min(l - L, r + L)``. ``limited_slip``: the
        weaker wheel ``w = min(l, r)`` at its limit with the pack slipping,
        ``T_in / 2 - C(T_in) = w``, so ``min(l + r, (B + 1) (w + P))``.
        """
        total = limit_left_nm + limit_right_nm
        if self.kind == "spool":
            return total
        if self.kind == "limited_slip":
            bias = self.coast_bias_ratio if coast else self.drive_bias_ratio
            weaker = ops.minimum(limit_left_nm, limit_right_nm)
            return ops.minimum(total, (bias + 1.0) * (weaker + self.preload_nm))
        locking = self.locking_torque_nm(0.0, speed_difference_rad_per_s, ops)
        locking = -locking if coast else locking
        return 2.0 * ops.minimum(limit_left_nm - locking, limit_right_nm + locking)

    @staticmethod
    def wheel_torques_nm(input_torque_nm, locking_torque_nm):
        """``(T_left, T_right) = (T_in / 2 + T_lock, T_in / 2 - T_lock)``, N m."""
        half = 0.5 * input_torque_nm
        return half + locking_torque_nm, half - locking_torque_nm


__all__ = ["KINDS", "SLIP_ZONE_RAD_PER_S", "Differential"]
