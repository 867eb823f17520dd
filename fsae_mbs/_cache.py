"""Where the package keeps files between runs: the tyres' peak tables and the optimal
control's compiled functions.

``$FSAE_MBS_CACHE`` names one folder for all of them (``off``: keep none); without it
each kind has its own folder under ``$XDG_CACHE_HOME/fsae_mbs`` (``~/.cache/fsae_mbs``).
"""

from __future__ import annotations

import os
from pathlib import Path

#: Environment variable naming the cache folder ("off": nothing is kept).
CACHE_ENV = "FSAE_MBS_CACHE"


def cache_folder(kind: str) -> Path | None:
    """The folder of one kind of cached file (``"tyre_limits"``, ``"ocp"``), or None
    when the cache is off."""
    setting = os.environ.get(CACHE_ENV)
    if setting == "off":
        return None
    if setting:
        return Path(setting).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "fsae_mbs" / kind
