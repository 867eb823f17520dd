"""Errors that name what was wrong: the file, the key or row, and the problem."""

from __future__ import annotations

import difflib
import importlib.util
from collections.abc import Iterable
from pathlib import Path


def did_you_mean(word: str, choices: Iterable[str], n: int = 1) -> str:
    """``"; did you mean 'x'?"`` for the choice nearest ``word`` (difflib; up to ``n``,
    nearest first: ``'x' or 'y'``), else ""."""
    nearest = difflib.get_close_matches(word, list(choices), n=n, cutoff=0.6)
    return f"; did you mean {' or '.join(map(repr, nearest))}?" if nearest else ""


class FsaeMbsError(Exception):
    """Base class of every error the package raises on purpose."""


class InputError(FsaeMbsError, ValueError):
    """Bad input data: a file, a key or a parameter that cannot be used.

    Parameters
    ----------
    problem : str
        What is wrong, in words a user can act on.
    file : path-like, optional
        The file the bad value came from.
    key : str, optional
        The key, row or parameter inside that file (dotted for nested tables).
    """

    def __init__(self, problem: str, file: str | Path | None = None, key: str | None = None):
        self.problem = problem
        self.file = None if file is None else Path(file)
        self.key = key
        where = []
        if file is not None:
            where.append(str(file))
        if key is not None:
            where.append(f"'{key}'")
        prefix = ": ".join(where)
        super().__init__(f"{prefix}: {problem}" if prefix else problem)


class AssemblyError(FsaeMbsError):
    """A mechanism that cannot be assembled (a link too short to reach, say)."""


class SimulationError(FsaeMbsError):
    """A simulation that had to stop: divergence, a wheel leaving the road, ...

    Parameters
    ----------
    message : str
        The cause.
    time_s : float, optional
        Simulated time at which the run stopped, s.
    partial : object, optional
        Whatever result channels were computed up to then (a ``Result``).
    """

    def __init__(self, message: str, time_s: float | None = None, partial=None):
        self.time_s = time_s
        self.partial = partial
        at = "" if time_s is None else f" at t = {time_s:.4f} s"
        super().__init__(f"simulation stopped{at}: {message}")


class MissingExtraError(FsaeMbsError):
    """An optional dependency that the asked-for feature needs is not installed."""


def require_extra(module: str, extra: str) -> None:
    """Raise :class:`MissingExtraError` unless ``module`` can be imported.

    Parameters
    ----------
    module : str
        The import name (e.g. ``"casadi"``).
    extra : str
        The package extra that installs it (e.g. ``"ocp"`` for ``fsae_mbs[ocp]``).
    """
    if importlib.util.find_spec(module) is None:
        raise MissingExtraError(
            f"this needs the optional dependency '{module}': pip install 'fsae_mbs[{extra}]'"
        )
