"""Tyre force element of one wheel: contact on the road, PAC2002 forces, once per step.

Frames: vectors are in the ground frame (ISO 8855 axes, z up); the tyre works in its
ISO-W axes (:mod:`fsae_mbs.tyre.axes`). SI units. Pure ``math``: this runs four times per
integration step.

Contact (single point on the local tangent plane of the road, Pacejka's MF-Tyre
convention):

- the road's height and normal ``n`` are taken under the contact point of the previous
  evaluation (at first under the wheel centre);
- wheel axes from the spin axis ``e`` (pointing to the wheel's left) and ``n``:
  ``x_w = unit(e x n)``, ``y_w = n x x_w``, inclination ``sin(gamma) = e . n``;
- the contact point lies where the wheel plane's downward radial line ``d = e x x_w``
  meets the road plane: loaded radius ``R_l = h / (-d . n)`` with ``h`` the height of
  the wheel centre above the road plane **along its normal**, deflection
  ``rho = R0 - R_l``, contact point ``P = C + R_l d``;
- the normal force ``Fz(rho, rho_dot)`` acts along ``n`` at ``P``, and the slip forces
  along ``x_w`` and ``y_w`` at ``P``: the force and its moment about the wheel centre are
  applied to the upright, so lateral load transfer sees the full moment ``R_l Fy``.

Slip: contact-point velocity relative to the road surface, the wheel's spin relative to
its upright and the effective rolling radius give ``(vx, v_sx, v_sy)``; the tyre package's
contact-patch relaxation with low-speed damping (:func:`fsae_mbs.tyre.advance_slip_state`,
exact over the step) gives the transient slips fed to the scalar PAC2002 forces.

Implicit spin (docs/model.md, Tyre coupling and the integration step): within the step
``dFx = -c dv_sx`` (``c`` the step force's slope in the slip velocity). Its spin part,
``c R_e dOmega``, is stiff (the spin inertia is small) and goes to the wheel spin as a
damper ``d = R_l R_e c`` (``record`` field ``spin_damping``, N m s) taken implicitly by
the integrator; the contact speed's part, ``-c dV_cx``, moves with the car's mass and
is predicted from the last step's change into the axial moment. The deflection the next
step starts from is moved by the slip-velocity change the step took implicitly.
"""

from __future__ import annotations

import math

from fsae_mbs.tyre.transient import (
    DEFAULT_LOW_SPEED_DAMPING_S,
    MIN_RELAXATION_LENGTH_M,
    advance_slip_state,
    low_speed_time_constant,
    relaxation_response,
)

#: Below this loaded-radius cosine (wheel plane nearly parallel to the road) no contact.
_MIN_COS = 0.2
#: Slip-ratio step of the finite difference that gives the tangent slope dFx/dkappa.
_SLOPE_STEP = 1e-4


def _slip_damping(tyre, fz, vx, sigma, response, slope) -> float:
    """``-dFx/dv_sx`` of the step's force, N s/m: what the slip damper carries implicitly.

    Over the step the patch deflection answers the slip velocity ``v_sx`` by ``du =
    -response dv_sx`` (``response`` from
    :func:`~fsae_mbs.tyre.transient.relaxation_response`, s), the low-speed damping adds
    ``-tau dv_sx``, and ``kappa' = u / sigma`` (``sigma`` the relaxation length, m). The
    deflection part acts through the tyre's tangent slope ``dFx/dkappa`` (N, floored at
    0: beyond the peak the force falls, and the damper rests), the low-speed part through
    the slip stiffness at kappa = 0, as the low-speed model defines it.
    """
    tau = low_speed_time_constant(vx, tyre.vxlow, DEFAULT_LOW_SPEED_DAMPING_S)
    return (max(slope, 0.0) * response + tyre.slip_stiffness(fz) * tau) / sigma


class WheelTyre:
    """The PAC2002 tyre of one wheel, bound to its pressure and the road friction.

    The per-step functions are those of the tyre's scalar path,
    :class:`fsae_mbs.tyre.OperatingPoint` (``tyre.operating_point(pressure_pa)``), bound
    here as attributes: ``forces``, ``longitudinal_force``, ``relaxation_lengths``,
    ``vertical_force(rho, rho_dot)``, ``vertical_stiffness(rho)``, ``deflection(fz)``,
    ``rolling_radius(fz, omega)`` and ``slip_stiffness(fz)`` (see there for units). MF 5.2
    and MF 6.1 files.

    Parameters
    ----------
    tyre : Pac2002Tyre
        The tyre for this side of the car (``tyre.for_side(side)``), friction scaled.
    pressure_pa : float
        Inflation pressure, Pa.

    Raises
    ------
    InputError
        For a pressure outside the file's range.
    """

    def __init__(self, tyre, pressure_pa: float):
        point = tyre.operating_point(pressure_pa)
        self.forces = point.forces
        self.longitudinal_force = point.longitudinal_force
        self.relaxation_lengths = point.relaxation_lengths
        self.vertical_force = point.vertical_force
        self.vertical_stiffness = point.vertical_stiffness
        self.deflection = point.deflection
        self.rolling_radius = point.rolling_radius
        self.slip_stiffness = point.slip_stiffness
        self.unloaded_radius = point.unloaded_radius
        self.vertical_damping = point.vertical_damping
        self.vxlow = tyre.coefficients["VXLOW"]


class WheelContact:
    """Per-step tyre force of one wheel, with its slip state (see the module doc).

    Call :meth:`evaluate` at the start of each step, then :meth:`commit` once the step is
    accepted (a rejected and repeated step re-evaluates from the committed state).
    """

    __slots__ = (
        "tyre", "road", "u", "v", "u_next", "v_next", "contact_xy", "contact_xy_next",
        "implicit", "implicit_next",
    )  # fmt: skip

    def __init__(self, tyre: WheelTyre, road):
        self.tyre = tyre
        self.road = road
        self.u = self.v = 0.0
        self.u_next = self.v_next = 0.0
        self.contact_xy = None
        self.contact_xy_next = None
        self.implicit = self.implicit_next = None

    def commit(self) -> None:
        """Accept the state of the last evaluation (the step it started was accepted)."""
        self.u, self.v = self.u_next, self.v_next
        self.contact_xy = self.contact_xy_next
        self.implicit = self.implicit_next

    def _start_deflection(self, v_sx: float) -> float:
        """Longitudinal deflection at the step start, m, as the last step's force had it.

        That step's force took the slip velocity at its end implicitly (the spin's
        damper); its deflection was advanced with the one at its start. The change in
        between, now known, moves the deflection as it moved the force: ``-response
        dv_sx``.
        """
        if self.implicit is None:
            return self.u
        response, v_sx_start, _, _ = self.implicit
        return self.u - response * (v_sx - v_sx_start)

    def _predicted_speed_change(self, vx: float, dt: float) -> float:
        """Change of the contact point's speed V_cx over the coming step, m/s: the last
        step's, scaled to this step's length."""
        if self.implicit is None:
            return 0.0
        _, _, vx_start, dt_last = self.implicit
        return (vx - vx_start) * dt / dt_last

    def evaluate(self, t, dt, centre, velocity, rotation, omega, spin_axis_local, spin_rel):
        """Contact and tyre forces at the state of the step start.

        Parameters
        ----------
        t : float
            Time of the state, s.
        dt : float
            Step about to be taken, s (for the slip-state update).
        centre, velocity : sequence of 3 floats
            Wheel centre position and velocity, ground frame.
        rotation : sequence of 9 floats
            Upright rotation matrix, row-major, upright axes to ground.
        omega : sequence of 3 floats
            Upright angular velocity, ground frame, rad/s.
        spin_axis_local : sequence of 3 floats
            Spin axis in upright axes (unit, pointing +y).
        spin_rel : float
            Wheel spin about its axle relative to the upright, rad/s (positive rolling
            forward).

        Returns
        -------
        tuple
            ``(force, moment, axial_moment, spin_axis, normal, record)``: force (3) at
            the wheel centre and moment (3) about it on the upright, N and N m (axial
            part removed); the axial moment on the wheel spin, N m, with the predicted
            change of Fx within the step (see the module doc); the spin axis and the road
            normal (ground frame); and ``record``, the per-wheel quantities of the result
            channels (see :data:`RECORD_FIELDS`), ``spin_damping`` (N m s) the damper the
            spin takes implicitly.
        """
        cx, cy, cz = centre
        r = rotation
        a0, a1, a2 = spin_axis_local
        ex = r[0] * a0 + r[1] * a1 + r[2] * a2
        ey = r[3] * a0 + r[4] * a1 + r[5] * a2
        ez = r[6] * a0 + r[7] * a1 + r[8] * a2
        px, py = self.contact_xy if self.contact_xy is not None else (cx, cy)
        zr, nx, ny, nz = self.road.surface(px, py, t)
        # wheel axes: x_w = unit(e x n), y_w = n x x_w, d = e x x_w (down the wheel plane)
        xx, xy_, xz = ey * nz - ez * ny, ez * nx - ex * nz, ex * ny - ey * nx
        norm = math.sqrt(xx * xx + xy_ * xy_ + xz * xz)
        xx, xy_, xz = xx / norm, xy_ / norm, xz / norm
        yx, yy, yz = ny * xz - nz * xy_, nz * xx - nx * xz, nx * xy_ - ny * xx
        dx, dy, dz = ey * xz - ez * xy_, ez * xx - ex * xz, ex * xy_ - ey * xx
        sin_gamma = ex * nx + ey * ny + ez * nz
        gamma = math.asin(max(-1.0, min(1.0, sin_gamma)))
        cos_d = -(dx * nx + dy * ny + dz * nz)
        height = (cx - px) * nx + (cy - py) * ny + (cz - zr) * nz
        tyre = self.tyre
        r0 = tyre.unloaded_radius
        reach = height / cos_d if cos_d > _MIN_COS else math.inf
        rho = r0 - reach  # deflection along the wheel plane's radial line
        loaded = reach if reach < r0 else r0
        ox, oy, oz = loaded * dx, loaded * dy, loaded * dz  # wheel centre -> contact point
        qx, qy, qz = cx + ox, cy + oy, cz + oz
        self.contact_xy_next = (qx, qy)
        wx, wy, wz = omega
        vrx, vry, vrz = self.road.velocity(qx, qy, qz, t)
        vx_ = velocity[0] + wy * oz - wz * oy - vrx
        vy_ = velocity[1] + wz * ox - wx * oz - vry
        vz_ = velocity[2] + wx * oy - wy * ox - vrz
        rho_dot = -(vx_ * nx + vy_ * ny + vz_ * nz) / cos_d if cos_d > _MIN_COS else 0.0
        fz = tyre.vertical_force(rho, rho_dot)
        vx = vx_ * xx + vy_ * xy_ + vz_ * xz
        vsy = vx_ * yx + vy_ * yy + vz_ * yz
        re = tyre.rolling_radius(fz, spin_rel)
        vsx = vx - spin_rel * re
        if fz > 0.0:
            sigma_kappa, sigma_alpha = tyre.relaxation_lengths(fz, gamma)
            sigma = max(sigma_kappa, MIN_RELAXATION_LENGTH_M)
            response = relaxation_response(abs(vx) / sigma, dt)
            state = advance_slip_state(
                self._start_deflection(vsx), self.v, vx, vsx, vsy, dt, sigma_kappa,
                sigma_alpha, tyre.vxlow,
            )  # fmt: skip
            self.u_next, self.v_next = state.u, state.v
            self.implicit_next = (response, vsx, vx, dt)
            kappa, alpha = state.kappa, state.alpha
            fx, fy, mz, mx, my = tyre.forces(fz, kappa, alpha, gamma, vx)
            shifted = tyre.longitudinal_force(fz, kappa + _SLOPE_STEP, alpha, gamma, vx)
            slip_damping = _slip_damping(
                tyre, fz, vx, sigma, response, (shifted - fx) / _SLOPE_STEP
            )
        else:  # airborne: the patch relaxes to zero deflection
            self.u_next = self.v_next = 0.0
            self.implicit_next = None
            kappa = alpha = 0.0
            fx = fy = mz = mx = my = 0.0
            slip_damping = 0.0
        # dFx = -c (dV_cx - R_e dOmega) within the step: the spin part implicitly (the
        # damper on the spin, d = R_l R_e c), the contact speed's part predicted from the
        # last step's change (it moves with the car's mass: not stiff)
        spin_damping = loaded * re * slip_damping
        speed_change = self._predicted_speed_change(vx, dt)
        fgx = fx * xx + fy * yx + fz * nx
        fgy = fx * xy_ + fy * yy + fz * ny
        fgz = fx * xz + fy * yz + fz * nz
        mgx = oy * fgz - oz * fgy + mx * xx + my * yx + mz * nx
        mgy = oz * fgx - ox * fgz + mx * xy_ + my * yy + mz * ny
        mgz = ox * fgy - oy * fgx + mx * xz + my * yz + mz * nz
        axial = mgx * ex + mgy * ey + mgz * ez
        moment = (mgx - axial * ex, mgy - axial * ey, mgz - axial * ez)
        axial += loaded * slip_damping * speed_change
        record = (
            fx,
            fy,
            fz,
            mx,
            my,
            mz,
            kappa,
            alpha,
            gamma,
            rho,
            loaded,
            vx,
            re,
            spin_rel,
            qx,
            qy,
            qz,
            spin_damping,
        )
        return (fgx, fgy, fgz), moment, axial, (ex, ey, ez), (nx, ny, nz), record


#: Names of the entries of the ``record`` tuple of :meth:`WheelContact.evaluate`.
RECORD_FIELDS = (
    "fx", "fy", "fz", "mx", "my", "mz", "kappa", "alpha", "gamma", "deflection",
    "loaded_radius", "vx", "rolling_radius", "spin_rel", "contact_x", "contact_y", "contact_z",
    "spin_damping",
)  # fmt: skip
