"""Characteristic plots of a tyre (matplotlib, Agg): PNG files in a folder.

Frame: ISO-W. The plots show ``-Fy`` against ``alpha`` (so that the usual cornering
curve rises to the right) and say so on the axis.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fsae_mbs.figures import pyplot, save

DEG = np.pi / 180.0


def _figure():
    plt = pyplot()

    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    ax.grid(True, alpha=0.3)
    return fig, ax


def _save(fig, folder: Path, name: str) -> Path:
    return save(fig, folder / name)


def _loads(tyre) -> list[float]:
    return [round(f * tyre.nominal_load, -1) for f in (0.5, 1.0, 1.5)]


def _against_slip_angle(tyre, ax, output: str, sign: float, pressure) -> None:
    """One output over slip angle at several loads (solid) and inclinations (dashed)."""
    alpha = np.linspace(-15.0, 15.0, 301)
    cases = [(fz, 0.0, "-") for fz in _loads(tyre)]
    cases += [(tyre.nominal_load, gamma, "--") for gamma in (-3.0, 3.0)]
    for fz, gamma, style in cases:
        out = tyre.evaluate(fz, 0.0, alpha * DEG, gamma * DEG, pressure=pressure)
        label = f"Fz {fz:.0f} N, gamma {gamma:+.0f} deg" if gamma else f"Fz {fz:.0f} N, gamma 0"
        ax.plot(alpha, sign * getattr(out, output), style, label=label)
    ax.legend(fontsize=8)


def lateral_force(tyre, folder: Path, pressure=None) -> Path:
    """-Fy against slip angle at several loads (solid) and inclinations (dashed)."""
    fig, ax = _figure()
    _against_slip_angle(tyre, ax, "fy", -1.0, pressure)
    ax.set(xlabel="slip angle alpha (deg, ISO)", ylabel="-Fy (N, ISO-W)", title="Lateral force")
    return _save(fig, folder, "fy_alpha.png")


def aligning_moment(tyre, folder: Path, pressure=None) -> Path:
    """Mz against slip angle at several loads and inclinations."""
    fig, ax = _figure()
    _against_slip_angle(tyre, ax, "mz", 1.0, pressure)
    ax.set(xlabel="slip angle alpha (deg, ISO)", ylabel="Mz (N m, ISO-W)", title="Aligning moment")
    return _save(fig, folder, "mz_alpha.png")


def longitudinal_force(tyre, folder: Path, pressure=None) -> Path:
    """Fx against slip ratio at several loads."""
    fig, ax = _figure()
    kappa = np.linspace(-0.5, 0.5, 401)
    for fz in _loads(tyre):
        ax.plot(kappa, tyre.evaluate(fz, kappa, pressure=pressure).fx, label=f"Fz {fz:.0f} N")
    ax.set(xlabel="slip ratio kappa (-)", ylabel="Fx (N)", title="Longitudinal force")
    ax.legend(fontsize=8)
    return _save(fig, folder, "fx_kappa.png")


def friction_ellipse(tyre, folder: Path, pressure=None) -> Path:
    """Combined slip: Fx against -Fy along lines of constant alpha and constant kappa."""
    fig, ax = _figure()
    fz = tyre.nominal_load
    kappa = np.linspace(-0.4, 0.4, 201)
    for alpha in (0.0, 2.0, 4.0, 6.0, 8.0, 12.0):
        out = tyre.evaluate(fz, kappa, alpha * DEG, pressure=pressure)
        ax.plot(-out.fy, out.fx, label=f"alpha {alpha:.0f} deg")
    alpha = np.linspace(0.0, 15.0, 151) * DEG
    for k in (-0.2, -0.1, -0.05, 0.05, 0.1, 0.2):
        out = tyre.evaluate(fz, k, alpha, pressure=pressure)
        ax.plot(-out.fy, out.fx, ":", color="grey", linewidth=0.8)
    ax.set(
        xlabel="-Fy (N)",
        ylabel="Fx (N)",
        title=f"Combined slip at Fz {fz:.0f} N (dotted: constant kappa)",
        aspect="equal",
    )
    ax.legend(fontsize=8)
    return _save(fig, folder, "friction_ellipse.png")


def pressure_effect(tyre, folder: Path) -> Path | None:
    """-Fy and Fx curves at several inflation pressures (None without pressure model)."""
    if not tyre.has_pressure_model:
        return None
    low, high = tyre.ranges["pressure"]
    nominal = tyre.nominal_pressure
    pressures = [
        p for p in (0.8 * nominal, nominal, 1.2 * nominal, 1.43 * nominal) if low <= p <= high
    ]
    fig, ax = _figure()
    alpha = np.linspace(0.0, 15.0, 151)
    fz = tyre.nominal_load
    for p in pressures:
        fy = tyre.evaluate(fz, 0.0, alpha * DEG, pressure=p).fy
        ax.plot(
            alpha, -fy, label=f"{p / 1e3:.0f} kPa (Cz {tyre.vertical_stiffness(p) / 1e3:.0f} kN/m)"
        )
    ax.set(
        xlabel="slip angle alpha (deg, ISO)",
        ylabel="-Fy (N)",
        title=f"Inflation pressure, Fz {fz:.0f} N",
    )
    ax.legend(fontsize=8)
    return _save(fig, folder, "pressure.png")


def write_all(tyre, folder: str | Path, pressure=None) -> list[Path]:
    """Write every plot into ``folder`` (created if needed); returns the PNG paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = [
        lateral_force(tyre, folder, pressure),
        aligning_moment(tyre, folder, pressure),
        longitudinal_force(tyre, folder, pressure),
        friction_ellipse(tyre, folder, pressure),
        pressure_effect(tyre, folder),
    ]
    return [p for p in paths if p is not None]
