"""Vehicle templates: the kind of car a vehicle folder describes, chosen by name.

``vehicle.toml``'s ``template`` key names a loader registered in the entry-point group
``fsae_mbs.vehicle_templates`` (:data:`fsae_mbs.plugins.TEMPLATES`). The package registers
two (its ``pyproject.toml``):

- ``multibody``, the default when the key is absent: the hardpoint car of the multibody,
  kinematic and lap layers, a :class:`~fsae_mbs.vehicle.vehicle.Vehicle`
  (:func:`fsae_mbs.vehicle.folder.load_multibody`);
- ``double_track``: a car without hardpoints for the optimal-control layer, a
  :class:`~fsae_mbs.vehicle.double_track.DoubleTrackVehicle`
  (:func:`fsae_mbs.vehicle.double_track.load_double_track`; it takes no set-up).

A team's package registers its own the same way; the loader has the signature of
:class:`VehicleTemplate`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol

from fsae_mbs.errors import InputError
from fsae_mbs.io.schema import Table
from fsae_mbs.plugins import TEMPLATES
from fsae_mbs.vehicle.setup import Setup

#: The template of a ``vehicle.toml`` without a ``template`` key.
DEFAULT_TEMPLATE = "multibody"


class VehicleTemplate(Protocol):
    """A vehicle template: the loader of one kind of vehicle folder."""

    def __call__(self, folder: Path, data: Table, setup: Setup | str | Path | None):
        """Read a vehicle folder into its (frozen) vehicle object.

        Parameters
        ----------
        folder : Path
            The vehicle folder, holding ``vehicle.toml``.
        data : Table
            ``vehicle.toml`` as read (``data.file`` names it in errors); the template
            checks every key, ``template`` included, with ``data.known``.
        setup : Setup, path-like or None
            The set-up the caller asked for: a :class:`Setup`, a set-up file, or None for
            the template's default (the folder's ``setups/baseline.toml`` for a car that
            has one; a template without set-ups refuses anything but None).

        Raises
        ------
        InputError
            For any missing, unknown or out-of-range value, naming file and key.
        """


def template_loader(data: Table) -> VehicleTemplate:
    """The loader of the template ``data`` (a ``vehicle.toml``) names.

    Raises
    ------
    InputError
        For a template nobody registered, naming the file, the key ``template`` and the
        registered templates.
    """
    name = data.string("template", default=DEFAULT_TEMPLATE)
    try:
        return TEMPLATES.load(name, "template")
    except InputError as error:
        raise InputError(error.problem, file=data.file, key=data.dotted("template")) from None
