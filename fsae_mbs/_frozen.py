"""Read-only building blocks for frozen data that still pickles.

The vehicle, its set-up and the events are frozen dataclasses sent to process-pool and
Dask workers, so everything they hold must pickle. :class:`types.MappingProxyType` does
not; :class:`FrozenMap` is the read-only mapping used instead. :class:`ValueEquality` gives
frozen dataclasses holding NumPy arrays an ``==`` that compares the arrays element by
element (the generated one raises on them).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Iterator, Mapping

import numpy as np


class FrozenMap(Mapping):
    """A read-only mapping that pickles (unlike :class:`types.MappingProxyType`).

    Holds its own copy of the items given; no method changes it. Equal to any mapping with
    the same items (a ``dict`` included); not hashable, like ``dict``.

    Parameters
    ----------
    items : mapping or iterable of (key, value) pairs, optional
    """

    __slots__ = ("_items",)

    def __init__(self, items: Mapping | Iterable[tuple] = (), /):
        object.__setattr__(self, "_items", dict(items))

    def __getitem__(self, key):
        return self._items[key]

    def __iter__(self) -> Iterator:
        return iter(self._items)

    def __len__(self) -> int:
        return len(self._items)

    def __repr__(self) -> str:
        return f"FrozenMap({self._items!r})"

    def __setattr__(self, name, value):
        raise AttributeError("a FrozenMap is read-only")

    def __delattr__(self, name):
        raise AttributeError("a FrozenMap is read-only")

    def __reduce__(self):
        return FrozenMap, (self._items,)

    __hash__ = None  # type: ignore[assignment]


def values_equal(a, b) -> bool:
    """``a == b`` as one bool; arrays equal when of the same shape and elements."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and np.array_equal(a, b)
    return bool(a == b)


class ValueEquality:
    """Mixin of a dataclass declared with ``eq=False``: ``==`` compares the fields (those
    with ``compare=True``) with :func:`values_equal`, so array fields compare by value.
    Such objects are not hashable."""

    __slots__ = ()

    def __eq__(self, other) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        return all(
            values_equal(getattr(self, f.name), getattr(other, f.name))
            for f in dataclasses.fields(self)
            if f.compare
        )

    __hash__ = None  # type: ignore[assignment]
