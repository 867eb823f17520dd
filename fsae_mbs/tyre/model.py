"""The tyre protocol every layer relies on, and tyre models chosen by name.

A tyre model is a class registered in the entry-point group ``fsae_mbs.tyre_models``
(:data:`fsae_mbs.plugins.TYRE_MODELS`). The package registers two (its ``pyproject.toml``):

- ``PAC2002``: :class:`~fsae_mbs.tyre.pac2002.Pac2002Tyre`, Magic Formula 5.2 and 6.1
  ``.tir`` files (FITTYP 6, 21, 61);
- ``simple_pacejka``: :class:`~fsae_mbs.tyre.simple_pacejka.SimplePacejkaTyre`, the
  load-interpolated tyre of the double-track F1 car, given as numbers.

Its instances satisfy :class:`TyreModel`; the class builds them with one of two class
methods, after where a ``vehicle.toml`` gives the tyre:

- ``from_file(path)``: a property file, ``[tyre] file = ...`` (the ``multibody`` template);
- ``from_dict(values, file=None)``: the numbers of the ``[tyre]`` table itself (the
  ``double_track`` template).

``[tyre] model = "..."`` names the model; without it a property file gets the model its
``PROPERTY_FILE_FORMAT`` names when one of that name is registered, else ``PAC2002``
(:func:`model_of_property_file`), and a table of numbers gets ``simple_pacejka``.
The multibody and kinematic layers also call the PAC2002 surface beyond the protocol
(``operating_point``, ``vertical_force``, ``for_side``, ...): a tyre for the multibody car
subclasses :class:`~fsae_mbs.tyre.pac2002.Pac2002Tyre`.

Frame: ISO / TYDEX-W wheel axes (x along the wheel heading in the road plane, y left,
z up along the road normal); SI units.
"""

from __future__ import annotations

from pathlib import Path
from typing import Protocol, runtime_checkable

from fsae_mbs.errors import InputError
from fsae_mbs.io.teimorbit import read_teimorbit
from fsae_mbs.plugins import TYRE_MODELS

#: The model of a tyre given as a property file whose format names no registered model.
DEFAULT_FILE_MODEL = "PAC2002"
#: The model of a tyre given as numbers in a ``[tyre]`` table.
DEFAULT_TABLE_MODEL = "simple_pacejka"


@runtime_checkable
class SteadyStateForces(Protocol):
    """Steady-state forces and moments at the contact point, ISO-W axes.

    Arrays of the broadcast input shape (floats for scalar inputs).

    Attributes
    ----------
    fx, fy : ndarray or float
        Longitudinal and lateral force, N (``fy < 0`` for ``alpha > 0`` on a normal tyre).
    fz : ndarray or float
        The vertical load the forces belong to (the input, limited to >= 0), N.
    mz : ndarray or float
        Aligning moment, N m (0 for a model without one).
    mux, muy : ndarray or float
        Peak friction coefficients of the pure-slip curves at this load, -.
    """

    fx: object
    fy: object
    fz: object
    mz: object
    mux: object
    muy: object


@runtime_checkable
class TyreModel(Protocol):
    """What the layers call on any tyre: steady-state forces and the road's friction.

    Attributes
    ----------
    unloaded_radius : float
        Free radius of the tyre, m (the wheel's size for the layers that need one).
    """

    @property
    def unloaded_radius(self) -> float: ...

    def evaluate(
        self, fz, kappa=0.0, alpha=0.0, gamma=0.0, vx=None, pressure=None
    ) -> SteadyStateForces:
        """Steady-state forces and moments, vectorised (inputs broadcast together).

        A model without camber, speed or pressure terms accepts and ignores them.

        Parameters
        ----------
        fz : float or array
            Vertical load, N (< 0 is read as 0).
        kappa : float or array
            Longitudinal slip ratio, - (> 0 driving; -1 locked wheel).
        alpha : float or array
            Slip angle, rad (ISO sign: ``tan(alpha) = V_cy / |V_cx|``).
        gamma : float or array
            Inclination angle, rad (ISO sign: top leaning to the right is positive).
        vx : float or array, optional
            Longitudinal speed of the wheel centre, m/s; default the model's own.
        pressure : float or array, optional
            Inflation pressure, Pa; default the model's own.
        """
        ...

    def with_road_friction(self, factor: float) -> TyreModel:
        """The same tyre on a road of ``factor`` times the friction of its test surface."""
        ...


#: The members of :class:`TyreModel`, named in the error of a tyre that lacks one.
TYRE_MEMBERS = ("evaluate", "with_road_friction", "unloaded_radius")


def tyre_model(name: str, file: str | Path | None = None, key: str = "tyre.model") -> type:
    """The tyre model class registered as ``name``.

    Raises
    ------
    InputError
        For a name nobody registered, naming ``file``, ``key`` and the registered models.
    """
    try:
        return TYRE_MODELS.load(name, key)
    except InputError as error:
        raise InputError(error.problem, file=file, key=key) from None


def model_of_property_file(path: str | Path) -> str:
    """The registered model a property file asks for (:data:`DEFAULT_FILE_MODEL` if none).

    The file's ``PROPERTY_FILE_FORMAT`` when a model of that name is registered; any
    other format, or none, gets ``PAC2002``, which reads the FITTYP 6, 21 and 61 files and
    names the line of any other FITTYP.
    """
    document = read_teimorbit(path)
    for block in document.blocks("MODEL"):
        fmt = block.get("PROPERTY_FILE_FORMAT")
        if fmt is not None and str(fmt).strip() in TYRE_MODELS:
            return str(fmt).strip()
    return DEFAULT_FILE_MODEL


def tyre_from_file(path: str | Path, model: str | None = None, file=None, key="tyre.model"):
    """The tyre of a property file, built by the model named (default: the file's own).

    Parameters
    ----------
    path : path-like
        The property file (``.tir``).
    model : str, optional
        A registered tyre model; default :func:`model_of_property_file`.
    file : path-like, optional
        The file that named the model (``vehicle.toml``), for errors.
    key : str
        The key that named the model, for errors.

    Raises
    ------
    InputError
        An unknown model, a model not read from a file, or an unreadable property file.
    """
    name = model_of_property_file(path) if model is None else model
    cls = tyre_model(name, file, key)
    if not hasattr(cls, "from_file"):
        raise InputError(
            f"tyre model {name!r} is not read from a property file (it has no from_file)",
            file=file,
            key=key,
        )
    return checked_tyre(cls.from_file(path), name, file, key)


def checked_tyre(tyre, name: str, file=None, key: str = "tyre.model"):
    """``tyre`` itself, once it is known to satisfy :class:`TyreModel`.

    Raises
    ------
    InputError
        Naming the model, ``file`` and ``key``, and the protocol's missing members.
    """
    if isinstance(tyre, TyreModel):
        return tyre
    missing = [member for member in TYRE_MEMBERS if not hasattr(tyre, member)]
    raise InputError(
        f"tyre model {name!r} builds a {type(tyre).__name__} without {', '.join(missing)} "
        "(fsae_mbs.tyre.model.TyreModel)",
        file=file,
        key=key,
    )


__all__ = [
    "DEFAULT_FILE_MODEL",
    "DEFAULT_TABLE_MODEL",
    "SteadyStateForces",
    "TyreModel",
    "checked_tyre",
    "model_of_property_file",
    "tyre_from_file",
    "tyre_model",
]
