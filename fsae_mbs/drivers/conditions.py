"""End conditions of a mini-event: a signal tested against a value, held for a while.

As in Adams/Car, conditions of the same named ``group`` must all hold together; a
condition without a group stands alone. The mini-event ends when any one group holds.
Signals are named as in :mod:`fsae_mbs.drivers.signals`.
"""

from __future__ import annotations

import operator
from collections import defaultdict, deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial

from fsae_mbs.drivers.interface import VehicleState
from fsae_mbs.drivers.signals import signal_reader
from fsae_mbs.errors import InputError

TESTS = (">", "<", "==", "steady")


@dataclass(frozen=True)
class EndCondition:
    """``signal test value`` held for ``hold_s``.

    Attributes
    ----------
    signal : str
        Signal name (``time_s`` is time since the mini-event start; see
        :func:`~fsae_mbs.drivers.signals.signal_value`).
    test : str
        ``">"``, ``"<"``, ``"=="`` (within ``tolerance``) or ``"steady"`` (the signal's
        spread, max - min, over the last ``hold_s`` within ``tolerance``; ``value`` unused).
    value : float
        Threshold, in the signal's unit.
    tolerance : float
        Half-band of ``"=="``, or largest spread of ``"steady"``, in the signal's unit.
    hold_s : float
        How long the test must hold without a break, s.
    group : str
        Conditions sharing a non-empty group must hold at once; "" stands alone.
    """

    signal: str
    test: str
    value: float = 0.0
    tolerance: float = 0.0
    hold_s: float = 0.0
    group: str = ""

    def __post_init__(self):
        if self.test not in TESTS:
            raise InputError(f"test '{self.test}' is not one of {', '.join(TESTS)}", key="test")
        if self.hold_s < 0.0 or self.tolerance < 0.0:
            raise InputError("hold_s and tolerance must not be negative", key=self.signal)
        if self.test == "steady" and self.hold_s <= 0.0:
            raise InputError("a 'steady' test needs a positive hold_s window", key=self.signal)


def time_over(duration_s: float) -> EndCondition:
    """End after ``duration_s`` in the mini-event."""
    return EndCondition("time_s", ">", duration_s)


class ConditionMonitor:
    """Tracks the end conditions of one mini-event from its start.

    Parameters
    ----------
    conditions : sequence of EndCondition
    start_time_s, start_distance_m : float
        Time and distance at the mini-event start.
    """

    def __init__(
        self, conditions: Sequence[EndCondition], start_time_s: float, start_distance_m: float
    ):
        self.conditions = tuple(conditions)
        self.start_time_s, self.start_distance_m = start_time_s, start_distance_m
        self._since: list[float | None] = [None] * len(self.conditions)
        self._history: list[deque] = [deque() for _ in self.conditions]
        # per condition: the signal's reader, the instant test (None: steady), the hold, s
        self._checks = tuple(
            (signal_reader(c.signal, start_time_s, start_distance_m), _instant_test(c),
             c.hold_s - 1e-12)
            for c in self.conditions
        )  # fmt: skip
        groups: dict[object, list[int]] = defaultdict(list)
        for index, condition in enumerate(self.conditions):
            groups[condition.group or index].append(index)
        self._groups = tuple(groups.values())  # indices of each group, in order of first member

    def update(self, state: VehicleState) -> EndCondition | None:
        """Feed a new state; returns a condition of the group that now holds, else None."""
        now, since = state.time_s, self._since
        holding = []
        for index, (read, test, hold_s) in enumerate(self._checks):
            value = read(state)
            if test is None:
                holding.append(self._steady(index, now, value))
                continue
            if not test(value):  # the hold starts again
                since[index] = None
            elif since[index] is None:
                since[index] = now
            holding.append(since[index] is not None and now - since[index] >= hold_s)
        for members in self._groups:
            if all(map(holding.__getitem__, members)):
                return self.conditions[members[0]]
        return None

    def _steady(self, index: int, now: float, value: float) -> bool:
        condition, history = self.conditions[index], self._history[index]
        history.append((now, value))
        while now - history[0][0] > condition.hold_s + 1e-12:
            history.popleft()
        if now - self.start_time_s < condition.hold_s - 1e-12:
            return False
        values = [sample for _, sample in history]
        return max(values) - min(values) <= condition.tolerance


def _instant_test(condition: EndCondition) -> Callable[[float], bool] | None:
    """The test of a ``>``, ``<`` or ``==`` condition as a function of the value (None for
    ``steady``); it pickles."""
    if condition.test == ">":
        return partial(operator.lt, condition.value)  # value > condition.value
    if condition.test == "<":
        return partial(operator.gt, condition.value)  # value < condition.value
    if condition.test == "==":
        return partial(_within, condition.value, condition.tolerance)
    return None


def _within(target: float, tolerance: float, value: float) -> bool:
    return abs(value - target) <= tolerance
