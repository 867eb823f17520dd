"""The ``fsae-mbs`` command: one entry point, one module per subcommand.

Each subcommand lives beside the code it drives (``fsae_mbs/<room>/cli.py``) and offers
``register(subparsers)``; those modules import only argparse at module level, so that
``fsae-mbs lap`` never pays for Exudyn.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from fsae_mbs.errors import FsaeMbsError

#: Modules that each add one or more subcommands.
SUBCOMMAND_MODULES = (
    "fsae_mbs.io.cli",
    "fsae_mbs.kinematics.cli",
    "fsae_mbs.tyre.cli",
    "fsae_mbs.mbs.cli",
    "fsae_mbs.events.cli",
    "fsae_mbs.lapsim.cli",
    "fsae_mbs.ocp.cli",
    "fsae_mbs.studies.cli",
    "fsae_mbs.report.cli",
)


def build_parser() -> argparse.ArgumentParser:
    """Parser with every subcommand whose module is present."""
    parser = argparse.ArgumentParser(
        prog="fsae-mbs", description="Formula SAE full-vehicle simulation."
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in SUBCOMMAND_MODULES:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as error:
            if error.name == name:
                continue  # that room has no command yet
            raise
        module.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the process exit code."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except FsaeMbsError as error:
        print(f"fsae-mbs {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
