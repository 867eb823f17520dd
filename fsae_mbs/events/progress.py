"""Progress display on stderr: one updating line on a terminal, plain lines otherwise.

A line that closes an event is an :class:`EventDone` (a string that carries the event's
status): the display keeps it on screen and moves to a new line.
"""

from __future__ import annotations

import sys
import time

from fsae_mbs.result import Status


class EventDone(str):
    """A progress line that closes an event, with the event's :class:`Status`.

    Still a plain string to any other progress callable (``print``, ``list.append``).
    """

    status: Status

    def __new__(cls, text: str, status: Status):
        line = super().__new__(cls, text)
        line.status = Status(status)
        return line


class Progress:
    """Callable progress reporter: ``progress("skidpad: 42 km/h stable")``.

    Parameters
    ----------
    stream : file, optional
        Where to write (default ``sys.stderr``).
    """

    def __init__(self, stream=None):
        self.stream = stream or sys.stderr
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = time.perf_counter()
        self._width = 0

    def __call__(self, message: str) -> None:
        line = f"[{time.perf_counter() - self.start:6.0f} s] {message}"
        if self.tty:
            self.stream.write("\r" + line.ljust(self._width))
            self._width = len(line)
            if isinstance(message, EventDone):
                self.stream.write("\n")
                self._width = 0
        else:
            self.stream.write(line + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.tty and self._width:
            self.stream.write("\n")
            self.stream.flush()
