"""The example plug-in's tyre model: the PAC2002 tyre under another name and class.

Registered as ``team_pac2002`` (this package's ``pyproject.toml``). It computes the same
forces as :class:`fsae_mbs.tyre.Pac2002Tyre`; only its class tells it apart.
"""

from __future__ import annotations

from fsae_mbs.tyre import Pac2002Tyre


class TeamTyre(Pac2002Tyre):
    """A PAC2002 tyre read with ``TeamTyre.from_file(path)`` (a ``.tir`` file)."""
