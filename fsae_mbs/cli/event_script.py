"""Shared body of the runnable scripts in the repository's ``events/`` folder."""

from __future__ import annotations

import argparse
from pathlib import Path

from fsae_mbs.cli.events import common_options, run_one
from fsae_mbs.cli.exit_codes import EPILOG, STRICT_HELP, error_code
from fsae_mbs.errors import FsaeMbsError


def main(name: str, default_vehicle: Path, argv: list[str] | None = None) -> int:
    """Run event ``name`` from the command line (``--quick``, ``--setup``, ``--out``)."""
    parser = argparse.ArgumentParser(
        description=f"FSAE {name} test on the full-vehicle model",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    common_options(parser, default_vehicle)
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--strict", action="store_true", help=STRICT_HELP)
    args = parser.parse_args(argv)
    args.name = name
    try:
        return run_one(args)
    except FsaeMbsError as error:
        print(f"{name}: error: {error}")
        return error_code(error)
