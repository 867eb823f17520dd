"""Math backends for equations written once: numpy by default, CasADi on request.

The force equations of :mod:`fsae_mbs.tyre.magic_formula` (and the differential's law,
:mod:`fsae_mbs.vehicle.differential`) are written once against a :class:`MathBackend`,
the few element-wise operations they need. :data:`NUMPY` evaluates them on arrays (the
package's tyre), :data:`FLOAT` on plain Python floats (per-step laws of the full model,
where numpy scalars cost time); :mod:`fsae_mbs.tyre.casadi_pac2002` passes a CasADi-backed
one to build symbolic expressions for the optimal-control layer. This module imports
numpy only, never CasADi. No frame: it holds no physics.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np


@dataclass(frozen=True, slots=True)
class MathBackend:
    """The element-wise operations the Magic Formula equations use.

    Each field is a function with numpy's meaning (``where(condition, a, b)``,
    ``minimum(a, b)``, ``maximum(a, b)``, ``sign(x)`` with ``sign(0) = 0``, angles in rad).
    """

    where: Callable
    minimum: Callable
    maximum: Callable
    arctan: Callable
    sin: Callable
    cos: Callable
    tan: Callable
    sign: Callable
    abs: Callable
    sqrt: Callable
    exp: Callable

    @classmethod
    def from_module(cls, module, **renamed: str) -> MathBackend:
        """The backend of ``module``, whose functions carry numpy's names but ``renamed``.

        ``renamed`` maps a field to the module's own name for it, e.g. ``arctan="atan"``.
        """
        names = {field.name: renamed.pop(field.name, field.name) for field in fields(cls)}
        if renamed:
            raise TypeError(f"MathBackend has no fields {sorted(renamed)}")
        return cls(**{field: getattr(module, name) for field, name in names.items()})


NUMPY = MathBackend.from_module(np)


def _where(condition, if_true, if_false):
    """``if_true`` where ``condition`` holds, else ``if_false`` (one float)."""
    return if_true if condition else if_false


def _sign(x: float) -> float:
    """-1, 0 or 1 (``sign(0) = 0``, as numpy's)."""
    return 0.0 if x == 0.0 else math.copysign(1.0, x)


#: The same operations on plain floats (the standard library's, numpy's meanings).
FLOAT = MathBackend(
    where=_where, minimum=min, maximum=max, arctan=math.atan, sin=math.sin, cos=math.cos,
    tan=math.tan, sign=_sign, abs=abs, sqrt=math.sqrt, exp=math.exp,
)  # fmt: skip
