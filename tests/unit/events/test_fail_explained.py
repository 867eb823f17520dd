"""A FAIL verdict is explained where a user meets it: the events table's footnote says
what a FAIL is and where the criteria (and the reference car's brake FAIL) are told."""

from __future__ import annotations

from fsae_mbs.events.overview import summary_lines
from fsae_mbs.result import Outcome, Status


def _table(status: Status) -> list[str]:
    outcomes = {
        "tilt": Outcome("tilt", Status.PASSED, "completed", summary={"wall_time_s": 1.0}),
        "brake": Outcome("brake", status, "not every wheel locked (fl, fr did not)",
                         summary={"wall_time_s": 1.0, "lock_time_s": {"fl": None}}),
    }  # fmt: skip
    return summary_lines(outcomes)


def test_a_table_with_a_fail_says_what_it_means():
    """Guards the footnote: the bundled car's brake FAIL was explained only in
    docs/studies.md, nowhere a user running the events meets it."""
    text = "\n".join(_table(Status.FAILED))
    assert "FAIL: the run completed and the car did not meet the test's own criterion" in text
    assert "docs/procedures.md" in text and "reference car's brake test fails" in text


def test_a_table_without_a_fail_has_no_footnote():
    assert not any(line.startswith("FAIL:") for line in _table(Status.PASSED))
    assert not any(line.startswith("FAIL:") for line in _table(Status.ERROR))
