"""Scalar fast path of the PAC2002 equations, in pure ``math``, for per-step calls.

Frame and signs: ISO / TYDEX-W, as :mod:`fsae_mbs.tyre.magic_formula`, whose equations
this module repeats term for term (the tests hold the two to 1e-9). Besides the forces
and relaxation lengths, the :class:`OperatingPoint` carries the tyre's vertical spring
and damper, its static deflection, effective rolling radius and longitudinal slip
stiffness, as the vectorised :class:`~fsae_mbs.tyre.pac2002.Pac2002Tyre` defines them.
The deflection is radial, along the wheel plane (``rho = R0 - R_l``). Everything that
depends only on the tyre and the inflation pressure is computed once, when the
:class:`OperatingPoint` is made (captured by a closure or kept on the object): one
wheel then costs a few microseconds instead of the ~100 us that numpy spends on tiny
arrays.
"""

from __future__ import annotations

import math

from fsae_mbs.errors import InputError

_EPS = 1e-6
_INF = math.inf
_HALF_PI = 0.5 * math.pi
_TWO_OVER_PI = 2.0 / math.pi


def _load_constants(c: dict, pressure: float) -> tuple[float, ...]:
    """``(Fz0, Fz0', dpi, R0, FZMIN, FZMAX)``: N, N, -, m, N, N, as the closures use them.

    ``Fz0' = FNOMIN LFZO`` and ``dpi = (p - NOMPRES) / NOMPRES`` (0 without NOMPRES).
    """
    fz0 = c["FNOMIN"]
    nompres = c["NOMPRES"]
    dpi = (pressure - nompres) / nompres if nompres > 0 else 0.0
    return fz0, fz0 * c["LFZO"], dpi, c["UNLOADED_RADIUS"], c["FZMIN"], c["FZMAX"]


def vertical_q_fz1(c: dict) -> float:
    """Linear coefficient of the vertical spring, -.

    ``Q_FZ1 = sqrt((Cz0 R0 / Fz0)^2 - 4 Q_FZ2)`` (0 if negative), so that the spring
    ``Fz = Fz0 (Q_FZ1 x + Q_FZ2 x^2)``, ``x = rho / R0``, has the stiffness
    VERTICAL_STIFFNESS at the nominal load FNOMIN (MF-Tyre 6.1 manual).
    """
    return math.sqrt(
        max(
            (c["VERTICAL_STIFFNESS"] * c["UNLOADED_RADIUS"] / c["FNOMIN"]) ** 2 - 4.0 * c["Q_FZ2"],
            0.0,
        )
    )


def _build_forces(c: dict, mf61: bool, pressure: float, mirrored: bool):
    """Return ``forces(fz, kappa, alpha, gamma, vx) -> (fx, fy, mz, mx, my)`` and
    ``longitudinal_force(fz, kappa, alpha, gamma, vx) -> fx`` (the same fx, alone)."""
    atan, sin, cos, tan, exp, sqrt = math.atan, math.sin, math.cos, math.tan, math.exp, math.sqrt
    fz0, fz0p, dpi, r0, fzmin, fzmax = _load_constants(c, pressure)
    nompres = c["NOMPRES"]
    inv_fzmin = 1.0 / fzmin if fzmin > 0 else 0.0
    kpumin, kpumax, alpmin, alpmax = c["KPUMIN"], c["KPUMAX"], c["ALPMIN"], c["ALPMAX"]
    side = -1.0 if mirrored else 1.0
    # pure Fx
    cx = c["PCX1"] * c["LCX"]
    pdx1, pdx2, pdx3 = c["PDX1"], c["PDX2"], c["PDX3"]
    mux_p = (1.0 + c["PPX3"] * dpi + c["PPX4"] * dpi**2) * c["LMUX"]
    lgax = c["LGAX"]
    pkx1, pkx2, pkx3 = c["PKX1"], c["PKX2"], c["PKX3"]
    kx_p = (1.0 + c["PPX1"] * dpi + c["PPX2"] * dpi**2) * c["LKX"]
    phx1, phx2, lhx = c["PHX1"], c["PHX2"], c["LHX"]
    pvx1, pvx2, svx_l = c["PVX1"], c["PVX2"], c["LVX"] * c["LMUX"]
    pex1, pex2, pex3, pex4, lex = c["PEX1"], c["PEX2"], c["PEX3"], c["PEX4"], c["LEX"]
    # pure Fy
    kya_p = c["PKY1"] * fz0p * (1.0 + c["PPY1"] * dpi)
    pky2, pky3, pky4, pky5, lky = c["PKY2"], c["PKY3"], c["PKY4"], c["PKY5"], c["LKY"]
    pky2_p = 1.0 + c["PPY2"] * dpi
    lgay, lmuy = c["LGAY"], c["LMUY"]
    pvy1, pvy2, pvy3, pvy4, lvy = c["PVY1"], c["PVY2"], c["PVY3"], c["PVY4"], c["LVY"]
    phy1, phy2, phy3, lhy = c["PHY1"], c["PHY2"], c["PHY3"], c["LHY"]
    pky6, pky7, kyg0_p = c["PKY6"], c["PKY7"], 1.0 + c["PPY5"] * dpi
    cy = c["PCY1"] * c["LCY"]
    pdy1, pdy2, pdy3 = c["PDY1"], c["PDY2"], c["PDY3"]
    muy_p = (1.0 + c["PPY3"] * dpi + c["PPY4"] * dpi**2) * lmuy
    pey1, pey2, pey3, pey4, pey5, ley = (
        c[k] for k in ("PEY1", "PEY2", "PEY3", "PEY4", "PEY5", "LEY")
    )
    # combined
    rbx1, rbx2, rbx3, rcx1, rex1, rex2, rhx1, lxal = (
        c[k] for k in ("RBX1", "RBX2", "RBX3", "RCX1", "REX1", "REX2", "RHX1", "LXAL")
    )
    rby1, rby2, rby3, rby4, rcy1, rey1, rey2, rhy1, rhy2, lyka = (
        c[k]
        for k in ("RBY1", "RBY2", "RBY3", "RBY4", "RCY1", "REY1", "REY2", "RHY1", "RHY2", "LYKA")
    )
    rvy1, rvy2, rvy3, rvy4, rvy5, rvy6, lvyka = (
        c[k] for k in ("RVY1", "RVY2", "RVY3", "RVY4", "RVY5", "RVY6", "LVYKA")
    )
    # aligning
    lgaz = c["LGAZ"]
    qhz1, qhz2, qhz3, qhz4 = c["QHZ1"], c["QHZ2"], c["QHZ3"], c["QHZ4"]
    qdz1, qdz2, qdz3, qdz4 = c["QDZ1"], c["QDZ2"], c["QDZ3"], c["QDZ4"]
    dt_p = (1.0 - c["PPZ1"] * dpi) * (r0 / fz0p) * c["LTR"]
    qbz1, qbz2, qbz3, qbz4, qbz5 = c["QBZ1"], c["QBZ2"], c["QBZ3"], c["QBZ4"], c["QBZ5"]
    bt_l = c["LKY"] / lmuy
    ct = c["QCZ1"]
    qez1, qez2, qez3, qez4, qez5 = c["QEZ1"], c["QEZ2"], c["QEZ3"], c["QEZ4"], c["QEZ5"]
    br0, qbz10 = c["QBZ9"] * c["LKY"] / lmuy, c["QBZ10"]
    qdz6, qdz7, qdz8, qdz9, qdz10, qdz11 = (
        c[k] for k in ("QDZ6", "QDZ7", "QDZ8", "QDZ9", "QDZ10", "QDZ11")
    )
    lres, dr_p = c["LRES"], 1.0 + c["PPZ2"] * dpi
    ssz1, ssz2, ssz3, ssz4, ls, lfzo = (
        c["SSZ1"],
        c["SSZ2"],
        c["SSZ3"],
        c["SSZ4"],
        c["LS"],
        c["LFZO"],
    )
    # Mx, My
    qsx = [c[f"QSX{i}"] for i in range(1, 15)]
    qsx1, qsx2, qsx3, qsx4, qsx5, qsx6, qsx7, qsx8, qsx9, qsx10, qsx11, qsx12, qsx13, qsx14 = qsx
    mx_extra = any(qsx[3:])
    lvmx, lmx, mx_p = c["LVMX"], c["LMX"], 1.0 + c["PPMX1"] * dpi
    qsy1, qsy2, qsy3, qsy4, qsy5, qsy6, qsy7 = (c[f"QSY{i}"] for i in range(1, 8))
    v0, vxlow, lmy = c["LONGVL"], c["VXLOW"], c["LMY"]
    my_p = (pressure / nompres) ** c["QSY8"] if nompres > 0 else 1.0

    def fy_pure(fz, dfz, alpha_s, gamma_y):
        kya = (
            kya_p
            * (1.0 - pky3 * abs(gamma_y))
            * sin(pky4 * atan(fz / fz0p / ((pky2 + pky5 * gamma_y * gamma_y) * pky2_p)))
            * lky
        )
        svyg = fz * (pvy3 + pvy4 * dfz) * gamma_y * lmuy
        shy = (phy1 + phy2 * dfz) * lhy
        if mf61:
            kyg0 = fz * (pky6 + pky7 * dfz) * kyg0_p
            shy += (kyg0 * gamma_y - svyg) / (kya + (_EPS if kya >= 0.0 else -_EPS))
        else:
            shy += phy3 * gamma_y
        svy = fz * (pvy1 + pvy2 * dfz) * lvy * lmuy + svyg
        alpha_y = alpha_s + shy
        muy = (pdy1 + pdy2 * dfz) * muy_p * (1.0 - pdy3 * gamma_y * gamma_y)
        dy = muy * fz
        ey = (
            (pey1 + pey2 * dfz)
            * (
                1.0
                + pey5 * gamma_y * gamma_y
                - (pey3 + pey4 * gamma_y) * (1.0 if alpha_y >= 0.0 else -1.0)
            )
            * ley
        )
        if ey > 1.0:
            ey = 1.0
        by = kya / (cy * dy + (_EPS if dy >= 0.0 else -_EPS))
        bx = by * alpha_y
        fy0 = dy * sin(cy * atan(bx - ey * (bx - atan(bx)))) + svy
        return fy0, muy, kya, shy, svy, by

    def prepare(fz, kappa, alpha, gamma, vx):
        """Inputs as the equations take them: loads limited, backward running turned."""
        if not (
            -_INF < fz < _INF
            and -_INF < kappa < _INF
            and -_INF < alpha < _INF
            and -_INF < gamma < _INF
            and -_INF < vx < _INF
        ):
            _reject(fz, kappa, alpha, gamma, vx)
        load = fz if fz > 0.0 else 0.0
        unload = load * inv_fzmin if load < fzmin else 1.0
        fz = fzmin if load < fzmin else (fzmax if load > fzmax else load)
        if vx >= 0.0:
            direction = 1.0
        else:  # backward: the forward tyre turned half a turn about z
            direction, kappa, alpha, gamma, vx = -1.0, -kappa, -alpha, -gamma, -vx
        kappa = kpumin if kappa < kpumin else (kpumax if kappa > kpumax else kappa)
        alpha *= side
        alpha = alpmin if alpha < alpmin else (alpmax if alpha > alpmax else alpha)
        gamma *= side
        return fz, unload, direction, kappa, alpha, gamma, vx, (fz - fz0p) / fz0p

    def longitudinal(fz, dfz, kappa, alpha_s, gamma, gamma_s):
        """Combined-slip Fx (before the load and direction factors) and Kxk."""
        # pure longitudinal
        gamma_x = gamma * lgax
        mux = (pdx1 + pdx2 * dfz) * mux_p * (1.0 - pdx3 * gamma_x * gamma_x)
        dx = mux * fz
        kxk = fz * (pkx1 + pkx2 * dfz) * exp(pkx3 * dfz) * kx_p
        bx = kxk / (cx * dx + (_EPS if dx >= 0.0 else -_EPS))
        kappa_x = kappa + (phx1 + phx2 * dfz) * lhx
        sign_kx = 1.0 if kappa_x > 0.0 else (-1.0 if kappa_x < 0.0 else 0.0)
        ex = (pex1 + pex2 * dfz + pex3 * dfz * dfz) * (1.0 - pex4 * sign_kx) * lex
        if ex > 1.0:
            ex = 1.0
        b = bx * kappa_x
        fx0 = dx * sin(cx * atan(b - ex * (b - atan(b)))) + fz * (pvx1 + pvx2 * dfz) * svx_l
        # combined
        bxa = (rbx1 + rbx3 * gamma_s * gamma_s) * cos(atan(rbx2 * kappa)) * lxal
        exa = rex1 + rex2 * dfz
        if exa > 1.0:
            exa = 1.0
        b = bxa * rhx1
        g0 = cos(rcx1 * atan(b - exa * (b - atan(b))))
        b = bxa * (alpha_s + rhx1)
        return cos(rcx1 * atan(b - exa * (b - atan(b)))) / g0 * fx0, kxk

    def longitudinal_force(fz, kappa, alpha, gamma, vx):
        """Fx alone, N, as :func:`forces` gives it (for its slope in kappa)."""
        fz, unload, direction, kappa, alpha, gamma, vx, dfz = prepare(fz, kappa, alpha, gamma, vx)
        fx, _ = longitudinal(fz, dfz, kappa, tan(alpha), gamma, sin(gamma))
        return fx * direction * unload

    def forces(fz, kappa, alpha, gamma, vx):
        fz, unload, direction, kappa, alpha, gamma, vx, dfz = prepare(fz, kappa, alpha, gamma, vx)
        alpha_s = tan(alpha)
        gamma_s = sin(gamma)
        fx, kxk = longitudinal(fz, dfz, kappa, alpha_s, gamma, gamma_s)
        # pure lateral
        gamma_y = gamma_s * lgay
        fy0, muy, kya, shy, svy, by = fy_pure(fz, dfz, alpha_s, gamma_y)
        # combined lateral
        dvyk = muy * fz * (rvy1 + rvy2 * dfz + rvy3 * gamma_y) * cos(atan(rvy4 * alpha_s))
        svyk = dvyk * sin(rvy5 * atan(rvy6 * kappa)) * lvyka
        shyk = rhy1 + rhy2 * dfz
        eyk = rey1 + rey2 * dfz
        if eyk > 1.0:
            eyk = 1.0
        byk = (rby1 + rby4 * gamma_s * gamma_s) * cos(atan(rby2 * (alpha_s - rby3))) * lyka
        b = byk * shyk
        g0 = cos(rcy1 * atan(b - eyk * (b - atan(b))))
        b = byk * (kappa + shyk)
        gyk = cos(rcy1 * atan(b - eyk * (b - atan(b)))) / g0
        fy = gyk * fy0 + svyk
        # aligning moment
        gamma_z = gamma_s * lgaz
        gamma_zr = gamma * lgaz
        kya_pr = kya + (_EPS if kya >= 0.0 else -_EPS)
        alpha_r = alpha_s + shy + svy / kya_pr
        alpha_t = alpha_s + qhz1 + qhz2 * dfz + (qhz3 + qhz4 * dfz) * gamma_z
        dt = (qdz1 + qdz2 * dfz) * (1.0 + qdz3 * gamma_zr + qdz4 * gamma_zr * gamma_zr) * fz * dt_p
        bt = (
            (qbz1 + qbz2 * dfz + qbz3 * dfz * dfz)
            * (1.0 + qbz4 * gamma_zr + qbz5 * abs(gamma_zr))
            * bt_l
        )
        et = (qez1 + qez2 * dfz + qez3 * dfz * dfz) * (
            1.0 + (qez4 + qez5 * gamma_z) * _TWO_OVER_PI * atan(bt * ct * alpha_t)
        )
        if et > 1.0:
            et = 1.0
        cos_ap = cos(alpha)
        dr = (
            fz
            * r0
            * (
                (qdz6 + qdz7 * dfz) * lres
                + ((qdz8 + qdz9 * dfz) * dr_p + (qdz10 + qdz11 * dfz) * abs(gamma_z)) * gamma_z
            )
            * lmuy
            * cos_ap
        )
        slip_sq = (kxk / kya_pr) ** 2 * kappa * kappa
        sign_r = 1.0 if alpha_r > 0.0 else (-1.0 if alpha_r < 0.0 else 0.0)
        sign_t = 1.0 if alpha_t > 0.0 else (-1.0 if alpha_t < 0.0 else 0.0)
        alpha_r_eq = atan(sqrt(tan(alpha_r) ** 2 + slip_sq)) * sign_r
        alpha_t_eq = atan(sqrt(tan(alpha_t) ** 2 + slip_sq)) * sign_t
        s = r0 * (ssz1 + ssz2 * (fy / fz0) + (ssz3 + ssz4 * dfz) * gamma_zr) * ls
        mzr = dr * cos(atan((br0 + qbz10 * by * cy) * alpha_r_eq))
        b = bt * alpha_t_eq
        t = dt * cos(ct * atan(b - et * (b - atan(b)))) * cos_ap * lfzo
        if mf61:
            fy0_g0 = fy_pure(fz, dfz, alpha_s, 0.0)[0]
            mz = -t * (gyk * fy0_g0) + mzr + s * fx
        else:
            mz = -t * (fy - svyk) + mzr + s * fx
        # overturning moment
        fy_n = fy / fz0
        main = qsx1 * lvmx - qsx2 * gamma * mx_p + qsx3 * fy_n
        if mx_extra:
            main += (
                qsx4
                * cos(qsx5 * atan((qsx6 * fz / fz0) ** 2))
                * sin(qsx7 * gamma + qsx8 * atan(qsx9 * fy_n))
                + qsx10 * atan(qsx11 * fz / fz0) * gamma
            )
        mx = (
            r0
            * lmx
            * (fz * main + fy * (qsx13 + qsx14 * abs(gamma)) - fz * qsx12 * gamma * abs(gamma))
        )
        # rolling resistance
        v_ratio = vx / v0
        base = qsy1 + qsy2 * fx / fz0 + qsy3 * abs(v_ratio) + qsy4 * v_ratio**4
        if mf61:
            magnitude = (
                r0
                * fz0
                * (base + (qsy5 + qsy6 * fz / fz0) * gamma * gamma)
                * (fz / fz0) ** qsy7
                * my_p
            )
        else:
            magnitude = r0 * fz * base
        w = (1.0 + kappa) * vx / vxlow
        w = -1.0 if w < -1.0 else (1.0 if w > 1.0 else w)
        my = -magnitude * lmy * sin(_HALF_PI * w)
        along = direction * unload
        return fx * along, fy * along * side, mz * side * unload, mx * along * side, my * along

    return forces, longitudinal_force


def _reject(*values: float) -> None:
    names = ("fz", "kappa", "alpha", "gamma", "vx")
    for name, value in zip(names, values, strict=True):
        if value != value:
            raise InputError(f"tyre input {name} is NaN")
    # infinities are clamped like large values, except where math would fail
    for name, value in zip(names, values, strict=True):
        if math.isinf(value) and name in ("gamma", "vx"):
            raise InputError(f"tyre input {name} is infinite")


class OperatingPoint:
    """One tyre at one inflation pressure, with everything pressure-dependent precomputed.

    Parameters
    ----------
    coefficients : dict
        Complete SI coefficients (``Pac2002Tyre.coefficients``).
    mf61 : bool
        MF 6.1 equations (else MF 5.2).
    pressure : float
        Inflation pressure, Pa.
    mirrored : bool
        Mirror the tyre's side (see ``Pac2002Tyre.for_side``).

    Attributes
    ----------
    forces : callable
        ``forces(fz, kappa, alpha, gamma, vx) -> (fx, fy, mz, mx, my)``: one wheel,
        SI, ISO-W, floats in and out; NaN input raises InputError.
    longitudinal_force : callable
        ``longitudinal_force(fz, kappa, alpha, gamma, vx) -> fx``: the same fx alone, at
        about a third of the cost (for its slope in kappa).
    pressure : float
        The bound pressure, Pa.
    unloaded_radius : float
        Free tyre radius R0, m.
    vertical_damping : float
        Radial damping VERTICAL_DAMPING, N s/m.
    """

    def __init__(self, coefficients: dict, mf61: bool, pressure: float, mirrored: bool = False):
        self.pressure = pressure
        self._c = coefficients
        self._mf61 = mf61
        self.forces, self.longitudinal_force = _build_forces(coefficients, mf61, pressure, mirrored)
        self._relaxation = _build_relaxation(coefficients, mf61, pressure)
        self._bind_vertical(coefficients, pressure)

    def _bind_vertical(self, c: dict, pressure: float) -> None:
        """The constants of the vertical spring, rolling radius and slip stiffness."""
        fz0, fz0p, dpi, r0, fzmin, fzmax = _load_constants(c, pressure)
        self.unloaded_radius = r0
        self.vertical_damping = c["VERTICAL_DAMPING"]
        self._fz_scale = (1.0 + c["PFZ1"] * dpi) * fz0
        self._q_fz1, self._q_fz2 = vertical_q_fz1(c), c["Q_FZ2"]
        cz = c["VERTICAL_STIFFNESS"] * (1.0 + c["PFZ1"] * dpi)  # Pac2002Tyre.vertical_stiffness
        self._kx = (
            fzmin, fzmax, fz0p, c["PKX1"], c["PKX2"], c["PKX3"],
            (1.0 + c["PPX1"] * dpi + c["PPX2"] * dpi * dpi) * c["LKX"],
        )  # fmt: skip
        self._re = (
            r0, c["Q_RE0"], c["Q_V1"], c["LONGVL"], fz0 / cz,
            c["DREFF"], c["BREFF"], c["FREFF"], 1.0 / fz0,
        )  # fmt: skip

    def relaxation_lengths(self, fz: float, gamma: float = 0.0) -> tuple[float, float]:
        """``(sigma_kappa, sigma_alpha)`` in m at load ``fz`` (N) and inclination ``gamma``.

        MF 5.2: PTX1-3, PTY1-2; MF 6.1: ``|Kxk / Cx|`` and ``|Kya / Cy|`` (as
        ``Pac2002Tyre.evaluate``).
        """
        return self._relaxation(fz, gamma)

    def vertical_force(self, deflection_m: float, deflection_rate_m_per_s: float) -> float:
        """Normal force of the tyre's radial spring and damper, N (>= 0).

        ``Fz = (1 + PFZ1 dpi) Fz0 (Q_FZ1 x + Q_FZ2 x^2) + VERTICAL_DAMPING rho_dot``
        with ``x = rho / R0``; zero off the road (``rho <= 0``) and never negative (as
        ``Pac2002Tyre.vertical_force``).

        Parameters
        ----------
        deflection_m : float
            Radial deflection ``rho = R0 - R_l``, m (> 0 in contact).
        deflection_rate_m_per_s : float
            Its rate ``d rho / dt``, m/s.

        Returns
        -------
        float
            Vertical load Fz, N.
        """
        if deflection_m <= 0.0:
            return 0.0
        x = deflection_m / self.unloaded_radius
        force = self._fz_scale * (self._q_fz1 * x + self._q_fz2 * x * x)
        force += self.vertical_damping * deflection_rate_m_per_s
        return force if force > 0.0 else 0.0

    def vertical_stiffness(self, deflection_m: float) -> float:
        """Tangent radial stiffness ``d Fz / d rho`` of the spring, N/m.

        Equals ``Pac2002Tyre.vertical_stiffness(pressure)`` at the deflection of the
        load ``(1 + PFZ1 dpi) FNOMIN``, and everywhere when Q_FZ2 = 0 (PAC2002).

        Parameters
        ----------
        deflection_m : float
            Radial deflection rho, m (read as 0 when negative).

        Returns
        -------
        float
            Stiffness, N/m.
        """
        x = max(deflection_m, 0.0) / self.unloaded_radius
        return self._fz_scale * (self._q_fz1 + 2.0 * self._q_fz2 * x) / self.unloaded_radius

    def deflection(self, fz: float) -> float:
        """Static radial deflection at load ``fz``: the inverse of the spring, m.

        As ``Pac2002Tyre.deflection``; the standing loaded radius is ``R0 Q_RE0`` minus
        it (``Pac2002Tyre.loaded_radius``).

        Parameters
        ----------
        fz : float
            Vertical load, N (read as 0 when negative).

        Returns
        -------
        float
            Deflection rho, m.
        """
        ratio = max(fz, 0.0) / self._fz_scale
        a, b = self._q_fz2, self._q_fz1
        x = ratio / b if a == 0.0 else (-b + math.sqrt(b * b + 4.0 * a * ratio)) / (2.0 * a)
        return x * self.unloaded_radius

    def rolling_radius(self, fz: float, omega: float) -> float:
        """Effective rolling radius ``R_e = V_x / Omega`` of a free-rolling wheel, m.

        ``R_e = R0 (Q_RE0 + Q_V1 (Omega R0 / V0)^2) - (Fz0 / Cz) (DREFF atan(BREFF
        Fz/Fz0) + FREFF Fz/Fz0)``, as ``Pac2002Tyre.effective_rolling_radius`` with the
        spin given.

        Parameters
        ----------
        fz : float
            Vertical load, N (read as 0 when negative).
        omega : float
            Wheel spin, rad/s.

        Returns
        -------
        float
            Effective rolling radius, m.
        """
        r0, q_re0, q_v1, v0, fz0_cz, dreff, breff, freff, inv_fz0 = self._re
        load = fz * inv_fz0 if fz > 0.0 else 0.0
        r_free = r0 * (q_re0 + q_v1 * (omega * r0 / v0) ** 2)
        return r_free - fz0_cz * (dreff * math.atan(breff * load) + freff * load)

    def slip_stiffness(self, fz: float) -> float:
        """Longitudinal slip stiffness ``Kxk = d Fx0 / d kappa`` at kappa = 0, N.

        PKX1-3 and PPX1-2 with the load limited as ``Pac2002Tyre.evaluate`` limits it
        (clamped to [FZMIN, FZMAX], scaled by ``Fz / FZMIN`` below FZMIN): its ``kxk``.

        Parameters
        ----------
        fz : float
            Vertical load, N (read as 0 when negative).

        Returns
        -------
        float
            Kxk, N (per unit slip ratio).
        """
        fzmin, fzmax, fz0p, pkx1, pkx2, pkx3, kx_p = self._kx
        load = fz if fz > 0.0 else 0.0
        unload = load / fzmin if load < fzmin else 1.0
        load = fzmin if load < fzmin else (fzmax if load > fzmax else load)
        dfz = (load - fz0p) / fz0p
        return load * (pkx1 + pkx2 * dfz) * math.exp(pkx3 * dfz) * kx_p * unload


def _build_relaxation(c: dict, mf61: bool, pressure: float):
    """Return ``relaxation(fz, gamma) -> (sigma_kappa, sigma_alpha)`` in pure math."""
    fz0, fz0p, dpi, r0, fzmin, fzmax = _load_constants(c, pressure)
    ptx1, ptx2, ptx3, lsgkp = c["PTX1"], c["PTX2"], c["PTX3"], c["LSGKP"]
    pty1, pty2, lsgal, pky3, lfzo = c["PTY1"], c["PTY2"], c["LSGAL"], c["PKY3"], c["LFZO"]
    kx_p = (1.0 + c["PPX1"] * dpi + c["PPX2"] * dpi**2) * c["LKX"]
    pkx1, pkx2, pkx3 = c["PKX1"], c["PKX2"], c["PKX3"]
    kya_p = c["PKY1"] * fz0p * (1.0 + c["PPY1"] * dpi) * c["LKY"]
    pky2, pky4, pky5, pky2_p = c["PKY2"], c["PKY4"], c["PKY5"], 1.0 + c["PPY2"] * dpi
    lgay = c["LGAY"]
    cx0 = c["LONGITUDINAL_STIFFNESS"] * (1.0 + c["PCFX3"] * dpi)
    cy0 = c["LATERAL_STIFFNESS"] * (1.0 + c["PCFY3"] * dpi)
    pcfx1, pcfx2, pcfy1, pcfy2 = c["PCFX1"], c["PCFX2"], c["PCFY1"], c["PCFY2"]

    def relaxation(fz, gamma=0.0):
        fz = fzmin if fz < fzmin else (fzmax if fz > fzmax else fz)
        dfz = (fz - fz0p) / fz0p
        if not mf61:
            sigma_kappa = (ptx1 + ptx2 * dfz) * math.exp(-ptx3 * dfz) * lsgkp * r0 * fz / fz0
            sigma_alpha = (
                pty1
                * math.sin(2.0 * math.atan(fz / (pty2 * fz0p)))
                * (1.0 - pky3 * abs(gamma))
                * r0
                * lfzo
                * lsgal
            )
            return sigma_kappa, sigma_alpha
        gamma_y = math.sin(gamma) * lgay
        kxk = fz * (pkx1 + pkx2 * dfz) * math.exp(pkx3 * dfz) * kx_p
        kya = (
            kya_p
            * (1.0 - pky3 * abs(gamma_y))
            * math.sin(pky4 * math.atan(fz / fz0p / ((pky2 + pky5 * gamma_y**2) * pky2_p)))
        )
        cx = cx0 * (1.0 + pcfx1 * dfz + pcfx2 * dfz * dfz)
        cy = cy0 * (1.0 + pcfy1 * dfz + pcfy2 * dfz * dfz)
        return abs(kxk / cx), abs(kya / cy)

    return relaxation
