"""The ``fsae-mbs`` command: one entry point, one module per subcommand.

Every subcommand module (``fsae_mbs/cli/<command>.py``) offers ``register(subparsers)``
and imports the package's cheap modules at module level; Exudyn, CasADi, SciPy, pandas
and matplotlib load inside the handler that needs them (each such import says so), so that
``fsae-mbs --help`` or ``fsae-mbs lap`` never pays for the multibody model. The command line
is the top floor of the package: nothing below it imports it.
"""

from __future__ import annotations

import argparse
import sys

from fsae_mbs.cli import events, hardpoints, kinematics, lap, ocp, report, static, study, tyre
from fsae_mbs.cli.exit_codes import EPILOG, add_strict_option, error_code
from fsae_mbs.errors import FsaeMbsError

#: Modules that each add one or more subcommands, in the order ``--help`` lists them.
SUBCOMMAND_MODULES = (hardpoints, kinematics, tyre, static, events, lap, ocp, study, report)


def build_parser() -> argparse.ArgumentParser:
    """Parser with every subcommand."""
    parser = argparse.ArgumentParser(
        prog="fsae-mbs",
        description="Formula SAE full-vehicle simulation.",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for module in SUBCOMMAND_MODULES:
        module.register(subparsers)
    add_strict_option(parser)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the process exit code (:mod:`fsae_mbs.cli.exit_codes`)."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.handler(args) or 0)
    except FsaeMbsError as error:
        print(f"fsae-mbs {args.command}: error: {error}", file=sys.stderr)
        return error_code(error)


if __name__ == "__main__":
    sys.exit(main())
