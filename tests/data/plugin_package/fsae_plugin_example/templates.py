"""The example plug-in's vehicle template: the multibody car under the team's name.

Registered as ``team_multibody`` (this package's ``pyproject.toml``). It wraps the
package's own ``multibody`` template and changes one visible thing, the car's name.
"""

from __future__ import annotations

import dataclasses

from fsae_mbs.vehicle.folder import load_multibody

#: What the template puts before the name ``vehicle.toml`` gives.
NAME_PREFIX = "team "


def load_team_car(folder, data, setup):
    """The ``multibody`` template's car, its name prefixed with :data:`NAME_PREFIX`.

    Parameters
    ----------
    folder : Path
        The vehicle folder.
    data : fsae_mbs.io.schema.Table
        Its ``vehicle.toml``, as read.
    setup : Setup, path-like or None
        The set-up asked for (None: the folder's baseline).
    """
    car = load_multibody(folder, data, setup)
    return dataclasses.replace(car, name=NAME_PREFIX + car.name)
