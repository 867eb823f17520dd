"""Plug-in registries: events, vehicle templates and tyre models found through entry points.

A team's own package adds an event, a car template or a tyre model without editing this
one, by declaring an entry point in its ``pyproject.toml``, as pytest finds its plug-ins::

    [project.entry-points."fsae_mbs.events"]
    hairpin = "team_events.hairpin"            # a module declaring an event

    [project.entry-points."fsae_mbs.vehicle_templates"]
    kart = "team_cars.kart:load_kart"          # a loader of a vehicle folder

    [project.entry-points."fsae_mbs.tyre_models"]
    MF52 = "team_tyres.mf52:Mf52Tyre"          # a tyre class with ``from_file``

fsae_mbs registers its own events, templates and tyres the same way (its
``pyproject.toml``), so a plug-in is a peer, not a patch. Nothing is imported until a
name is loaded: listing the names reads package metadata only.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from importlib.metadata import EntryPoint, entry_points

from fsae_mbs.errors import InputError, did_you_mean

#: Entry-point group of each kind of plug-in.
EVENTS_GROUP = "fsae_mbs.events"
TEMPLATES_GROUP = "fsae_mbs.vehicle_templates"
TYRE_MODELS_GROUP = "fsae_mbs.tyre_models"


@dataclass(frozen=True)
class Registry:
    """The plug-ins of one entry-point group.

    Parameters
    ----------
    group : str
        Entry-point group, e.g. :data:`EVENTS_GROUP`.
    kind : str
        What one plug-in is, for messages ("event", "vehicle template", "tyre model").
    """

    group: str
    kind: str

    def names(self) -> tuple[str, ...]:
        """Every registered name, in the order the installed packages declare them."""
        return tuple(_entry_points(self.group))

    def declared(self) -> dict[str, str]:
        """Name -> the value its first declaration names (``module`` or ``module:object``),
        without refusing a name declared twice: :meth:`entry_point` does that on use, so
        one bad plug-in does not stop every other name from loading."""
        return {name: points[0].value for name, points in _entry_points(self.group).items()}

    def __contains__(self, name: str) -> bool:
        return name in _entry_points(self.group)

    def entry_point(self, name: str, key: str | None = None) -> EntryPoint:
        """The entry point of ``name``.

        Raises
        ------
        InputError
            For a name nobody registered: the message lists the registered names and the
            nearest one; ``key`` names the file key or option that gave the name.
        """
        found = _entry_points(self.group)
        if name in found:
            first, *others = found[name]
            if others:
                where = " and ".join(f"{_package(p)} ({p.value})" for p in (first, *others))
                raise InputError(
                    f"{self.kind} {name!r} is registered twice, by {where}: uninstall one "
                    "of the packages or rename its entry point", key=key or name
                )  # fmt: skip
            return first
        known = ", ".join(found) or "none"
        hint = did_you_mean(name, found)
        raise InputError(
            f"unknown {self.kind} {name!r} (registered: {known}){hint}", key=key or name
        )

    def load(self, name: str, key: str | None = None):
        """The object ``name`` refers to (a module, class or function), imported now."""
        return self.entry_point(name, key).load()


@cache
def _entry_points(group: str) -> dict[str, list[EntryPoint]]:
    """Name -> the distinct entry points of that name in a group (read once per process:
    metadata scans are slow). One package seen twice on the path counts once."""
    found: dict[str, list[EntryPoint]] = {}
    for point in entry_points(group=group):
        same = found.setdefault(point.name, [])
        if all(point.value != other.value for other in same):
            same.append(point)
    return found


def _package(point: EntryPoint) -> str:
    """The name of the installed package that declares ``point``."""
    return point.dist.name if point.dist is not None else "an unnamed package"


def refresh() -> None:
    """Forget the entry points read so far (after installing a plug-in in this process)."""
    _entry_points.cache_clear()


EVENTS = Registry(EVENTS_GROUP, "event")
TEMPLATES = Registry(TEMPLATES_GROUP, "vehicle template")
TYRE_MODELS = Registry(TYRE_MODELS_GROUP, "tyre model")
