"""The exit codes of every ``fsae-mbs`` command, and the ``--strict`` option.

A verdict is not an error: a run that completes with a FAIL verdict (the car did not meet
the test's criterion) exits 0 like a PASS, unless ``--strict`` (for CI) asks that it count
as a failed command. A run that ended in ERROR (the model could not complete it) exits 1;
bad input (a file, key or option that cannot be used, refused before anything runs) exits 2,
as argparse does for a bad command line.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable

from fsae_mbs.errors import FsaeMbsError, InputError, MissingExtraError

COMPLETED = 0  #: every run completed, with a pass or a fail verdict
RUN_ERROR = 1  #: a run ended in error (with --strict: or with a fail verdict)
BAD_INPUT = 2  #: bad input or a missing optional dependency: nothing was run
INTERRUPTED = 130  #: stopped by Ctrl-C (a study keeps every finished case)

#: The table ``fsae-mbs --help`` ends with (the README has the same).
EPILOG = """\
exit codes (every command):
  0    every run completed, with a PASS or a FAIL verdict
  1    a run ended in ERROR (the model could not complete it); with --strict, also
       any FAIL verdict (for CI)
  2    bad input: a file, key or option that cannot be used, or a missing optional
       dependency; nothing was run or written
  130  interrupted (Ctrl-C); a study keeps every finished case"""

STRICT_HELP = "exit 1 on a FAIL verdict too (default: only a run that ended in ERROR)"


def exit_code(statuses: Iterable[str], strict: bool = False) -> int:
    """The exit code of a command whose runs ended with ``statuses``.

    Parameters
    ----------
    statuses : iterable of str
        One per run: ``"passed"``, ``"failed"`` or ``"error"`` (a
        :class:`~fsae_mbs.result.Status`, a string enum, will do).
    strict : bool
        Count a FAIL verdict as a failed command (``--strict``).
    """
    found = {str(status) for status in statuses}
    if "error" in found or (strict and "failed" in found):
        return RUN_ERROR
    return COMPLETED


def error_code(error: FsaeMbsError) -> int:
    """The exit code of a command stopped by ``error``: bad input, or a run's error."""
    return BAD_INPUT if isinstance(error, InputError | MissingExtraError) else RUN_ERROR


def add_strict_option(parser: argparse.ArgumentParser) -> None:
    """``--strict`` on ``parser`` and on every (sub)command below it."""
    subcommands = [
        action for action in parser._actions if isinstance(action, argparse._SubParsersAction)
    ]
    if not subcommands:
        parser.add_argument("--strict", action="store_true", help=STRICT_HELP)
    for action in subcommands:
        for child in dict.fromkeys(action.choices.values()):
            add_strict_option(child)
