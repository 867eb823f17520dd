"""Progress display (plain lines when not a terminal; on a terminal an event's closing line
stays, decided by its status) and the one-table summary."""

import io

from fsae_mbs.events.overview import summary_lines
from fsae_mbs.events.progress import EventDone, Progress
from fsae_mbs.result import Outcome, Status


def test_progress_writes_plain_lines_when_not_a_terminal():
    stream = io.StringIO()
    progress = Progress(stream)
    progress("skidpad: 40.0 km/h stable")
    progress("[1/6] tilt: passed (3 s wall)")
    lines = stream.getvalue().splitlines()
    assert len(lines) == 2 and "\r" not in stream.getvalue()
    assert lines[0].endswith("skidpad: 40.0 km/h stable")


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_on_a_terminal_only_an_events_closing_line_stays():
    stream = _Terminal()
    progress = Progress(stream)
    progress("[1/6] tilt: the words passed and NOT do not close a line")
    progress(EventDone("[1/6] tilt: failed (3 s wall)", Status.FAILED))
    progress("[2/6] brake ...")
    text = stream.getvalue()
    assert text.count("\n") == 1  # after the EventDone line only
    assert text.split("\n")[0].rstrip().endswith("tilt: failed (3 s wall)")
    assert EventDone("x", "error").status is Status.ERROR and EventDone("x", "error") == "x"


def test_summary_table_has_one_row_per_event_with_its_figures_and_reason():
    outcomes = {
        "acceleration": Outcome("acceleration", Status.PASSED, "completed",
                                summary={"vehicle": "car", "setup": "base", "quick": True,
                                         "wall_time_s": 12.0, "time_s": 4.123,
                                         "peak_long_acc_g": 1.1, "shift_times_s": [1.0, 2.0]}),
        "skidpad": Outcome("skidpad", Status.FAILED, "no stable speed",
                           summary={"wall_time_s": 3.0, "circle_time_s": None}),
        "brake": Outcome("brake", Status.ERROR, "the step diverged",
                         summary={"wall_time_s": 1.0, "lock_time_s": {"fl": None}}),
    }  # fmt: skip
    lines = summary_lines(outcomes)
    row = next(line for line in lines if line.startswith("acceleration"))
    assert "pass" in row and "4.123 s" in row and "shifts 2" in row
    row = next(line for line in lines if line.startswith("skidpad"))
    assert "FAIL" in row and "- s" in row
    row = next(line for line in lines if line.startswith("brake"))
    assert "ERROR" in row and "locks fl - s" in row
    assert "  skidpad: no stable speed" in lines
    assert lines[0] == "FSAE events: car / base, quick variants"
