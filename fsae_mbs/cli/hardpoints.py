"""``fsae-mbs import-hardpoints``: Adams/Car ``.sub`` hardpoints into a hardpoint table."""

from __future__ import annotations

import argparse

from fsae_mbs.io.adams_sub import import_sub_hardpoints


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``import-hardpoints`` subcommand."""
    parser = subparsers.add_parser(
        "import-hardpoints",
        help="import the [HARDPOINT] data of an Adams/Car .sub file into a hardpoint CSV",
    )
    parser.add_argument("sub_file", help="Adams/Car subsystem file (.sub)")
    parser.add_argument("csv_file", help="hardpoint table to write (name,symmetry,x_mm,y_mm,z_mm)")
    parser.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    points = import_sub_hardpoints(args.sub_file, args.csv_file)
    print(f"wrote {len(points)} hardpoints to {args.csv_file}")
    return 0
