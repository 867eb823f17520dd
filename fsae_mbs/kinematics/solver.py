"""Batched position solvers of one suspension corner: upright, rocker, anti-roll lever.

Frame: the chassis frame (ISO 8855 vehicle axes at design: x forward, y left, z up, m).

The upright is a rigid body held by five links of constant length (four wishbone arms and
the tie rod / toe link) and driven by one more equation (wheel-centre height, or the
wheel standing on a ground plane). Its pose is the wheel-centre position ``p`` and a
rotation ``R`` from the upright's design orientation. All points of a sweep are solved at
once: numpy arrays of shape ``(n, ...)``, one Newton iteration for all of them with the
analytic Jacobian (a small rotation ``w`` updates ``R <- exp(w) R``), warm-started from a
first-order predictor. Points that do not converge are retried by continuation from the
design position; what still fails raises :class:`~fsae_mbs.errors.AssemblyError` naming
the link, never a NaN.

The rocker and the anti-roll lever turn about fixed axes, so their angles follow in closed
form from one link length each (:func:`rotation_to_reach`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fsae_mbs.errors import AssemblyError

#: The five links on the upright, in solver order, and the upright point each one holds.
UPRIGHT_LINKS = ("lca_front", "lca_rear", "uca_front", "uca_rear", "tierod")
UPRIGHT_LINK_OUTER = ("lca_outer", "lca_outer", "uca_outer", "uca_outer", "tierod_outer")
UPRIGHT_LINK_INNER = ("lca_front", "lca_rear", "uca_front", "uca_rear", "tierod_inner")
#: Wording of the links in error messages.
LINK_WORDS = {
    "lca_front": "lower wishbone front arm (lca_front)",
    "lca_rear": "lower wishbone rear arm (lca_rear)",
    "uca_front": "upper wishbone front arm (uca_front)",
    "uca_rear": "upper wishbone rear arm (uca_rear)",
    "tierod": "tie rod / toe link (tierod)",
    "pushrod": "push rod (pushrod)",
    "droplink": "anti-roll droplink (droplink)",
}
#: The two points whose distance sets each link's length (``arb_lever_end`` is placed by
#: the set-up's ``arb_rocker_lever_m`` from ``arb_bend``).
LINK_POINTS = {
    **dict(zip(UPRIGHT_LINKS, zip(UPRIGHT_LINK_INNER, UPRIGHT_LINK_OUTER, strict=True),
               strict=True)),
    "pushrod": ("prod_inboard", "prod_outboard"),
    "droplink": ("arb_droplink", "arb_lever_end"),
}  # fmt: skip


def link_length_words(link: str, length_m: float) -> str:
    """``"its length, 382.45 mm, is set by the hardpoints tierod_inner and tierod_outer"``."""
    inner, outer = LINK_POINTS.get(link, ("?", "?"))
    return f"its length, {length_m * 1e3:.2f} mm, is set by the hardpoints {inner} and {outer}"


TOLERANCE_M = 1e-12  #: Newton stops when every residual (a length error, m) is below this
MAX_ITERATIONS = 20
#: A converged pose turned further than this from design is another assembly branch, rad.
MAX_BRANCH_ROTATION_RAD = 1.0


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis (broadcasting; faster than ``np.cross`` here)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def skew(v: np.ndarray) -> np.ndarray:
    """Cross-product matrices of vectors, shape (..., 3) -> (..., 3, 3)."""
    out = np.zeros((*v.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def rotation_matrix(w: np.ndarray) -> np.ndarray:
    """Rodrigues: rotation matrices of rotation vectors ``w`` (rad), (..., 3) -> (..., 3, 3)."""
    angle = np.linalg.norm(w, axis=-1)[..., None, None]
    small = angle < 1e-8
    safe = np.where(small, 1.0, angle)
    k = skew(w)
    a = np.where(small, 1.0 - angle**2 / 6.0, np.sin(safe) / safe)
    b = np.where(small, 0.5 - angle**2 / 24.0, (1.0 - np.cos(safe)) / safe**2)
    return np.eye(3) + a * k + b * (k @ k)


def axis_rotation(axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Rotations by ``angle`` (rad, shape (n,)) about one unit ``axis`` -> (n, 3, 3)."""
    return rotation_matrix(np.asarray(angle, dtype=float)[..., None] * axis)


@dataclass(frozen=True)
class UprightModel:
    """What the upright solver needs, at design (aligned) position.

    Attributes
    ----------
    local : ndarray, shape (5, 3)
        Upright ends of the five links relative to the design wheel centre, m.
    inner : ndarray, shape (5, 3)
        Chassis ends of the links at zero rack travel, m.
    lengths : ndarray, shape (5,)
        Link lengths, m.
    wheel_center : ndarray, shape (3,)
        Design wheel centre, m.
    spin_axis : ndarray, shape (3,)
        Design spin axis (unit, towards +y).
    loaded_radius : float
        Wheel centre to lowest rim-plane point on the ground at design, m.
    """

    local: np.ndarray
    inner: np.ndarray
    lengths: np.ndarray
    wheel_center: np.ndarray
    spin_axis: np.ndarray
    loaded_radius: float


@dataclass
class UprightPose:
    """Solved upright poses of ``n`` points: wheel centre ``p`` (n, 3), rotation ``R`` (n, 3, 3)."""

    p: np.ndarray
    R: np.ndarray


@dataclass(frozen=True)
class Drive:
    """The sixth equation of the upright.

    ``kind == "height"``: wheel-centre z equals ``height`` (n,).
    ``kind == "ground"``: the wheel (a disc of radius ``radius``) touches the plane with
    unit normal ``normal`` (n, 3) through the origin.
    """

    kind: str
    height: np.ndarray | None = None
    normal: np.ndarray | None = None
    radius: float = 0.0


def _inner_points(model: UprightModel, rack: np.ndarray) -> np.ndarray:
    inner = np.broadcast_to(model.inner, (rack.shape[0], 5, 3)).copy()
    inner[:, 4, 1] += rack
    return inner


def residual_and_jacobian(
    model: UprightModel, pose: UprightPose, inner: np.ndarray, drive: Drive
) -> tuple[np.ndarray, np.ndarray]:
    """Residuals (n, 6), m, and Jacobian (n, 6, 6) w.r.t. (dp, dw) of the upright equations.

    Link rows are ``(|d|^2 - L^2) / (2 L)`` (about the length error), with
    ``d = p + R r - c``; their derivative is ``d/L . dp + (R r x d)/L . dw``.
    """
    a = np.einsum("nij,kj->nki", pose.R, model.local)  # (n, 5, 3)
    d = pose.p[:, None, :] + a - inner
    lengths = model.lengths
    f = np.empty((pose.p.shape[0], 6))
    jac = np.zeros((pose.p.shape[0], 6, 6))
    f[:, :5] = (np.einsum("nki,nki->nk", d, d) - lengths**2) / (2.0 * lengths)
    jac[:, :5, :3] = d / lengths[:, None]
    jac[:, :5, 3:] = cross(a, d) / lengths[:, None]
    if drive.kind == "height":
        f[:, 5] = pose.p[:, 2] - drive.height
        jac[:, 5, 2] = 1.0
    else:
        n = drive.normal
        s = pose.R @ model.spin_axis
        c = np.einsum("ni,ni->n", n, s)
        root = np.sqrt(np.maximum(1.0 - c * c, 1e-30))
        f[:, 5] = np.einsum("ni,ni->n", n, pose.p) - drive.radius * root
        jac[:, 5, :3] = n
        jac[:, 5, 3:] = (drive.radius * c / root)[:, None] * cross(s, n)
    return f, jac


def _newton(model, pose, inner, drive, max_iterations=MAX_ITERATIONS):
    """Batched Newton in place; returns a boolean mask of converged points."""
    converged = np.zeros(pose.p.shape[0], dtype=bool)
    for _ in range(max_iterations):
        f, jac = residual_and_jacobian(model, pose, inner, drive)
        error = np.max(np.abs(f), axis=1)
        converged = np.isfinite(error) & (error < TOLERANCE_M)
        if converged.all():
            break
        active = ~converged & np.isfinite(error) & (error < 1.0)
        if not active.any():
            break
        try:
            step = -np.linalg.solve(jac[active], f[active][..., None])[..., 0]
        except np.linalg.LinAlgError:
            break
        step = _limit_step(step)
        pose.p[active] += step[:, :3]
        pose.R[active] = rotation_matrix(step[:, 3:]) @ pose.R[active]
    cos_turn = 0.5 * (np.trace(pose.R, axis1=1, axis2=2) - 1.0)
    return converged & (cos_turn > np.cos(MAX_BRANCH_ROTATION_RAD))


def _limit_step(step: np.ndarray, max_translation=0.05, max_rotation=0.3) -> np.ndarray:
    """Damp Newton steps larger than 50 mm or 0.3 rad (far from the solution)."""
    scale = np.minimum(
        1.0,
        np.minimum(
            max_translation / np.maximum(np.linalg.norm(step[:, :3], axis=1), 1e-300),
            max_rotation / np.maximum(np.linalg.norm(step[:, 3:], axis=1), 1e-300),
        ),
    )
    return step * scale[:, None]


def design_pose(model: UprightModel, n: int) -> UprightPose:
    """``n`` copies of the design pose."""
    return UprightPose(np.tile(model.wheel_center, (n, 1)), np.tile(np.eye(3), (n, 1, 1)))


def tangent(model: UprightModel, pose: UprightPose, inner: np.ndarray, rhs: np.ndarray):
    """Rates (dp, dw), (n, 6), of the upright with wheel-centre height as the drive.

    ``rhs`` (n, 6) is minus the derivative of the residuals w.r.t. the swept parameter;
    ``e_6`` gives d/d(wheel-centre z).
    """
    drive = Drive("height", height=pose.p[:, 2])
    _, jac = residual_and_jacobian(model, pose, inner, drive)
    return np.linalg.solve(jac, rhs[..., None])[..., 0]


def solve_upright(
    model: UprightModel,
    drive: Drive,
    rack: np.ndarray,
    guess: UprightPose | None = None,
) -> UprightPose:
    """Upright poses for ``n`` points (the length of ``rack``), all at once.

    Parameters
    ----------
    model : UprightModel
    drive : Drive
        The sixth equation, per point.
    rack : ndarray, shape (n,)
        Displacement of the tie-rod inner point along +y, m (zero at a fixed toe link).
    guess : UprightPose, optional
        Starting poses; default a first-order prediction from design.

    Raises
    ------
    AssemblyError
        Where the links cannot all keep their lengths (naming the one that misses most)
        or Newton does not converge.
    """
    inner = _inner_points(model, rack)
    pose = guess if guess is not None else _predict(model, drive, rack)
    ok = _newton(model, pose, inner, drive)
    if not ok.all():
        _continue_from_design(model, drive, rack, pose, ~ok)
    return pose


def _predict(model: UprightModel, drive: Drive, rack: np.ndarray) -> UprightPose:
    """First-order prediction from design along wheel height and rack travel."""
    pose = design_pose(model, 1)
    inner0 = _inner_points(model, np.zeros(1))
    d_tierod = model.wheel_center + model.local[4] - inner0[0, 4]
    rhs = np.zeros((2, 6))
    rhs[0, 5] = 1.0  # wheel-centre height
    rhs[1, 4] = d_tierod[1] / model.lengths[4]  # rack travel
    pose2 = UprightPose(np.tile(pose.p, (2, 1)), np.tile(pose.R, (2, 1, 1)))
    rates = tangent(model, pose2, np.tile(inner0, (2, 1, 1)), rhs)
    if drive.kind == "height":
        dz = drive.height - model.wheel_center[2]
    else:  # height of the ground plane under the wheel, to first order
        n_ = drive.normal
        contact = model.wheel_center - model.loaded_radius * np.array([0.0, 0.0, 1.0])
        dz = -(n_ @ contact) / np.maximum(n_[:, 2], 1e-6)
    q = dz[:, None] * rates[0] + rack[:, None] * rates[1]
    return UprightPose(model.wheel_center + q[:, :3], rotation_matrix(q[:, 3:]))


def _continue_from_design(model, drive, rack, pose, failed, max_steps=64):
    """Re-solve ``failed`` points by continuation from design in growing numbers of steps."""
    index = np.flatnonzero(failed)
    steps = 4
    while index.size and steps <= max_steps:
        sub = _sub_drive(drive, index)
        sub_rack = rack[index]
        trial = design_pose(model, index.size)
        inner = _inner_points(model, sub_rack)
        ok = np.ones(index.size, dtype=bool)
        for k in range(1, steps + 1):
            frac = k / steps
            ok &= _newton(model, trial, _inner_points(model, frac * sub_rack),
                          _blend_drive(model, sub, frac))  # fmt: skip
        ok &= _newton(model, trial, inner, sub)
        pose.p[index[ok]] = trial.p[ok]
        pose.R[index[ok]] = trial.R[ok]
        index = index[~ok]
        steps *= 4
    if index.size:
        _raise_assembly_error(model, drive, rack, pose, index)


def _sub_drive(drive: Drive, index: np.ndarray) -> Drive:
    if drive.kind == "height":
        return Drive("height", height=drive.height[index])
    return Drive("ground", normal=drive.normal[index], radius=drive.radius)


def _blend_drive(model: UprightModel, drive: Drive, frac: float) -> Drive:
    """The drive a fraction ``frac`` of the way from design to ``drive``."""
    if drive.kind == "height":
        z0 = model.wheel_center[2]
        return Drive("height", height=z0 + frac * (drive.height - z0))
    n = (1.0 - frac) * np.array([0.0, 0.0, 1.0]) + frac * drive.normal
    return Drive("ground", normal=n / np.linalg.norm(n, axis=1, keepdims=True),
                 radius=drive.radius)  # fmt: skip


def _raise_assembly_error(model, drive, rack, pose, index):
    """Name the link that misses its length most at the first failing point."""
    i = int(index[0])
    sub = _sub_drive(drive, np.array([i]))
    trial = UprightPose(pose.p[[i]].copy(), pose.R[[i]].copy())
    inner = _inner_points(model, rack[[i]])
    _least_squares(model, trial, inner, sub)
    f, _ = residual_and_jacobian(model, trial, inner, sub)
    worst = int(np.argmax(np.abs(f[0, :5])))
    what = _describe_drive(sub, model) + (f", rack {rack[i] * 1e3:.1f} mm" if rack[i] else "")
    link = UPRIGHT_LINKS[worst]
    raise AssemblyError(
        f"the corner cannot assemble at {what}: the {LINK_WORDS[link]} cannot close, it "
        f"misses its length by {abs(f[0, worst]) * 1e3:.2f} mm; "
        f"{link_length_words(link, model.lengths[worst])} (links cannot reach; "
        f"{index.size} point(s) failed)"
    )


def _describe_drive(drive: Drive, model: UprightModel) -> str:
    if drive.kind == "height":
        return f"wheel travel {(drive.height[0] - model.wheel_center[2]) * 1e3:.1f} mm"
    n = drive.normal[0]
    return f"ground roll {np.degrees(np.arctan2(n[1], n[2])):.2f} deg"


def _least_squares(model, pose, inner, drive, iterations=200):
    """Levenberg-Marquardt on the upright equations with the drive weighted hard."""
    weight = np.array([1.0, 1.0, 1.0, 1.0, 1.0, 1e3])
    damping = 1e-3
    for _ in range(iterations):
        f, jac = residual_and_jacobian(model, pose, inner, drive)
        fw, jw = f * weight, jac * weight[:, None]
        jtj = np.einsum("nki,nkj->nij", jw, jw)
        g = np.einsum("nki,nk->ni", jw, fw)
        step = -np.linalg.solve(jtj + damping * np.eye(6), g[..., None])[..., 0]
        trial = UprightPose(pose.p + step[:, :3], rotation_matrix(step[:, 3:]) @ pose.R)
        f_new, _ = residual_and_jacobian(model, trial, inner, drive)
        if np.sum((f_new * weight) ** 2) < np.sum(fw**2):
            pose.p, pose.R, damping = trial.p, trial.R, damping * 0.3
        else:
            damping *= 10.0
        if damping > 1e12:
            break


# -- rotations about fixed axes ----------------------------------------------------------


def rotation_to_reach(
    axis_point: np.ndarray,
    axis: np.ndarray,
    arm_point: np.ndarray,
    target: np.ndarray,
    length: float,
    branch: float,
    link: str,
    travel_mm: np.ndarray | None = None,
) -> np.ndarray:
    """Angles ``phi`` (n,) that put the arm point at ``length`` from ``target`` (n, 3).

    The arm point turns about the line through ``axis_point`` along unit ``axis``
    (right-hand rule). ``|T - X(phi)|^2 = L^2`` reduces to ``alpha cos + beta sin = gamma``;
    ``branch`` (+1 or -1) picks the solution (the one through zero at design).

    Raises
    ------
    AssemblyError
        Naming ``link`` where the target is out of its reach.
    """
    r = arm_point - axis_point
    r_axial = (r @ axis) * axis
    r_perp = r - r_axial
    r_bin = cross(axis, r_perp)
    u = target - axis_point
    dot = (u @ axis) * (r @ axis)
    gamma = 0.5 * (np.einsum("ni,ni->n", u, u) + r @ r - length**2) - dot
    alpha, beta = u @ r_perp, u @ r_bin
    rho = np.hypot(alpha, beta)
    ratio = gamma / np.maximum(rho, 1e-300)
    bad = ~(np.abs(ratio) <= 1.0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        at = "" if travel_mm is None else f" at wheel travel {travel_mm[i]:.1f} mm"
        mean_sq = float(u[i] @ u[i] + r @ r - 2.0 * dot[i])
        if gamma[i] > 0.0:
            shortest = np.sqrt(max(mean_sq - 2.0 * rho[i], 0.0))
            miss = f"too short by {(shortest - length) * 1e3:.2f} mm"
        else:
            longest = np.sqrt(max(mean_sq + 2.0 * rho[i], 0.0))
            miss = f"too long by {(length - longest) * 1e3:.2f} mm"
        raise AssemblyError(
            f"the {LINK_WORDS.get(link, link)} cannot reach{at}: it is {miss}; "
            f"{link_length_words(link, length)}"
        )
    phi = np.arctan2(beta, alpha) + branch * np.arccos(ratio)
    return (phi + np.pi) % (2.0 * np.pi) - np.pi


def choose_branch(axis_point, axis, arm_point, target, length) -> float:
    """The branch (+1 or -1) of :func:`rotation_to_reach` that gives zero at design."""
    best, best_angle = 1.0, np.inf
    for branch in (1.0, -1.0):
        angle = rotation_to_reach(
            axis_point, axis, arm_point, target[None, :], length, branch, "link"
        )
        if abs(angle[0]) < best_angle:
            best, best_angle = branch, abs(angle[0])
    return best
