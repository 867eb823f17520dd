"""The events' one-table overview (terminal, ``events_summary.*``) from their Outcomes.

Each event's key figures come from the ``key_figures(summary)`` its definition declares
(found through :mod:`fsae_mbs.events.registry`); :func:`number` and :func:`per_item` format
them.
"""

from __future__ import annotations

from pathlib import Path

from fsae_mbs.events import registry, user_event
from fsae_mbs.result import Outcome, Status, json_text

#: The verdict column of each status.
VERDICT = {Status.PASSED: "pass", Status.FAILED: "FAIL", Status.ERROR: "ERROR"}


def key_figures(name: str, summary: dict) -> str:
    """The event's key figures for the table (a user's event file with the generic
    analysis: its own; "" for an event the registry does not know)."""
    if summary.get("analysis") == "generic":
        return user_event.key_figures(summary)
    if name not in registry.NAMES:
        return ""
    return registry.definition(name).key_figures(summary)


def summary_lines(outcomes: dict[str, Outcome]) -> list[str]:
    """A title (what was run; car, set-up, full or quick procedures), one row per event:
    name, verdict, wall time, key figures; then the reasons."""
    first = next(iter(outcomes.values())).summary
    variant = "quick variants" if first.get("quick") else "full procedures"
    title = (
        f"{heading(outcomes)}: {first.get('vehicle', '?')} / {first.get('setup', '?')}, {variant}"
    )
    rows = [title, "", f"{'event':<13}{'result':<8}{'wall s':>8}  key figures", "-" * 96]
    notes = []
    for name, outcome in outcomes.items():
        summary = outcome.summary
        figures = key_figures(name, summary)
        wall = summary.get("wall_time_s", 0.0)
        rows.append(f"{name:<13}{VERDICT[outcome.status]:<8}{wall:>8.1f}  {figures}")
        notes.append(f"  {name}: {outcome.reason}")
    failed = any(outcome.status is Status.FAILED for outcome in outcomes.values())
    return [*rows, "", "reasons:", *notes, *(FAIL_NOTE if failed else ())]


def heading(outcomes: dict[str, Outcome]) -> str:
    """What the table shows: one event file's event (its name, file and description), one
    registered event (its name and title), or "FSAE events"."""
    if len(outcomes) != 1:
        return "FSAE events"
    name, outcome = next(iter(outcomes.items()))
    summary = outcome.summary
    if "event_file" in summary:
        description = summary.get("description")
        about = f" - {description}" if description else ""
        return f"{summary.get('event_name', name)} ({Path(summary['event_file']).name}){about}"
    return f"{name} - {registry.definition(name).title}" if name in registry.NAMES else name


#: The footnote of a table with a FAIL: what the verdict means, where the criteria are.
FAIL_NOTE = (
    "",
    "FAIL: the run completed and the car did not meet the test's own criterion (a finding",
    "about the car, not an error). Each test's criterion: docs/procedures.md; there too why",
    "the reference car's brake test fails, as its source model's does.",
)


def write_overview(summaries: dict[str, dict], out_dir: Path, lines: list[str]) -> Path:
    """``events_summary.json`` (every event's JSON summary) and ``events_summary.txt`` (the
    table)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    file = out_dir / "events_summary.json"
    file.write_text(json_text(summaries))
    (out_dir / "events_summary.txt").write_text("\n".join(lines) + "\n")
    return file
