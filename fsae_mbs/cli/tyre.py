"""``fsae-mbs tyre``: evaluate a ``.tir`` file at one point, or plot its curves;
``fsae-mbs tyre-fit``: fit a ``.tir`` file to the targets of a TOML file.

Inputs in engineering units at the edge (degrees, kPa), converted to SI; outputs in
ISO-W axes with unit-bearing keys.
"""

from __future__ import annotations

import argparse
import json
import math

from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.tyre.plots import write_all


def register(subparsers) -> None:
    """Add the ``tyre`` subcommand to the ``fsae-mbs`` parser."""
    parser = subparsers.add_parser(
        "tyre",
        help="evaluate or plot a PAC2002 tyre property file",
        description="Evaluate a PAC2002 / MF 5.2 .tir file at one operating point (ISO-W "
        "axes, SI outputs), or write its characteristic plots.",
    )
    parser.add_argument("tir", help="tyre property file (.tir)")
    parser.add_argument("--fz", type=float, default=None, help="vertical load, N (FNOMIN)")
    parser.add_argument("--kappa", type=float, default=0.0, help="slip ratio, - (> 0 driving)")
    parser.add_argument("--alpha-deg", type=float, default=0.0, help="slip angle, deg (ISO)")
    parser.add_argument("--gamma-deg", type=float, default=0.0, help="inclination, deg (ISO)")
    parser.add_argument("--vx", type=float, default=None, help="speed, m/s (LONGVL)")
    parser.add_argument("--pressure-kpa", type=float, default=None, help="pressure, kPa")
    parser.add_argument(
        "--road-friction",
        type=float,
        default=None,
        help="road friction factor on LMUX/LMUY (e.g. 0.75)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--plot", metavar="DIR", default=None, help="write PNG plots into DIR")
    parser.set_defaults(handler=run)
    fit = subparsers.add_parser(
        "tyre-fit",
        help="fit a PAC2002 tyre file to the targets of a TOML file",
        description="Fit PAC2002 coefficients with SciPy least squares to the targets of a "
        "TOML file (fsae_mbs.tyre.fit.load_problem), write the .tir and print the targets "
        "beside the achieved values.",
    )
    fit.add_argument("problem", help="TOML file of fixed and start values and targets")
    fit.add_argument("--out", default=None, help="the .tir to write (default: its 'output')")
    fit.add_argument("--no-fit", action="store_true", help="write the start values")
    fit.set_defaults(handler=run_fit)


def run_fit(args: argparse.Namespace) -> int:
    """Handler of ``fsae-mbs tyre-fit``; returns the exit code."""
    from fsae_mbs.tyre.fit import run  # lazy: scipy

    written, rows, result = run(args.problem, args.out, args.no_fit)
    if result is not None:
        print(f"least_squares: {result.message} ({result.evaluations} evaluations)")
    print(f"wrote {written}")
    print("| target | value | achieved |\n|---|---|---|")
    for name, target, achieved in rows:
        print(f"| {name} | {target} | {achieved} |")
    return 0


def _point(tyre, args) -> dict[str, float]:
    fz = tyre.nominal_load if args.fz is None else args.fz
    pressure = None if args.pressure_kpa is None else args.pressure_kpa * 1e3
    vx = tyre.coefficients["LONGVL"] if args.vx is None else args.vx
    out = tyre.evaluate(
        fz, args.kappa, math.radians(args.alpha_deg), math.radians(args.gamma_deg), vx, pressure
    )
    return {
        "fz_n": float(out.fz),
        "kappa": args.kappa,
        "alpha_deg": args.alpha_deg,
        "gamma_deg": args.gamma_deg,
        "vx_m_per_s": vx,
        "pressure_kpa": tyre.pressure_or_default(pressure) / 1e3,
        "fx_n": float(out.fx),
        "fy_n": float(out.fy),
        "mz_nm": float(out.mz),
        "mx_nm": float(out.mx),
        "my_nm": float(out.my),
        "kxk_n": float(out.kxk),
        "kya_n_per_rad": float(out.kya),
        "trail_m": float(out.trail),
        "mux": float(out.mux),
        "muy": float(out.muy),
        "sigma_kappa_m": float(out.sigma_kappa),
        "sigma_alpha_m": float(out.sigma_alpha),
        "loaded_radius_m": float(tyre.loaded_radius(fz, pressure)),
        "effective_rolling_radius_m": float(
            tyre.effective_rolling_radius(fz, vx=vx, pressure=pressure)
        ),
        "vertical_stiffness_n_per_m": tyre.vertical_stiffness(pressure),
    }


def run(args: argparse.Namespace) -> int:
    """Handler of ``fsae-mbs tyre``; returns the exit code."""
    tyre = Pac2002Tyre.from_tir(args.tir)
    if args.road_friction is not None:
        tyre = tyre.with_road_friction(args.road_friction)
    if args.plot is not None:
        pressure = None if args.pressure_kpa is None else args.pressure_kpa * 1e3
        for path in write_all(tyre, args.plot, pressure):
            print(path)
        return 0
    point = _point(tyre, args)
    if args.json:
        print(json.dumps({"tir": str(tyre.source), **point}, indent=2))
    else:
        print(f"{tyre.source} (FITTYP {tyre.fittyp}, ISO-W axes)")
        for key, value in point.items():
            print(f"  {key:<30} {value:14.6g}")
    return 0
