"""What ``fsae-mbs kinematics`` does: load the car, compute the design metrics or a sweep,
print them as a table, JSON or CSV, and draw the sweep."""

from __future__ import annotations

import json

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.kinematics.report import (
    design_report,
    design_table,
    parse_range,
    plot_sweep,
    setup_summary,
    sweep_data,
    sweep_table,
    write_csv,
    write_design_csv,
)
from fsae_mbs.result import to_jsonable
from fsae_mbs.vehicle.folder import load_setup, load_vehicle


def run_kinematics_command(args) -> int:
    """The ``fsae-mbs kinematics`` handler (its arguments: :mod:`fsae_mbs.cli.kinematics`)."""
    setup = load_setup(args.setup) if args.setup else None
    vehicle = load_vehicle(args.vehicle_dir, setup=setup)
    title = f"{vehicle.name}, set-up '{vehicle.setup.name}'"
    if args.sweep is None:
        if args.plot:
            raise InputError("--plot draws a sweep: give --sweep bump|roll|steer", key="--plot")
        axles = [args.axle] if args.axle else ["front", "rear"]
        report = design_report(vehicle, axles)
        if args.json:
            print(json.dumps(to_jsonable(report), indent=2))
        elif args.csv:
            write_design_csv(report, args.csv)
            print(f"wrote design metrics to {args.csv}")
        else:
            heading = f"Suspension kinematics at design: {title}"
            print(design_table(report, heading, setup_summary(vehicle, axles)))
        return 0
    values, axles = _sweep_values(args, vehicle)
    data = sweep_data(vehicle, args.sweep, axles, values)
    sweep_title = f"{args.sweep} sweep: {title}"
    if args.json:
        print(json.dumps(to_jsonable(data)))
    elif args.csv:
        write_csv(data, args.csv)
        print(f"wrote {args.sweep} sweep to {args.csv}")
    else:
        print(sweep_table(data, args.sweep, sweep_title))
    if args.plot:
        plot_sweep(data, args.sweep, args.plot, sweep_title)
        if not args.json:
            print(f"wrote plot to {args.plot}")
    return 0


def _sweep_values(args, vehicle) -> tuple[np.ndarray, list[str]]:
    option, text = {
        "bump": ("--travel-mm", args.travel_mm),
        "roll": ("--roll-deg", args.roll_deg),
        "steer": ("--rack-mm", args.rack_mm),
    }[args.sweep]
    values = parse_range(text, option)
    if args.sweep == "steer":
        if args.axle == "rear" or not vehicle.front.steered:
            raise InputError("the steer sweep is of the steered front axle", key="--axle")
        limit = vehicle.steering.rack_travel_limit_m * 1e3
        if np.any(np.abs(values) > limit):
            raise InputError(f"rack travel beyond the rack's +-{limit:.0f} mm", key=option)
        return values, ["front"]
    return values, [args.axle] if args.axle else ["front", "rear"]
