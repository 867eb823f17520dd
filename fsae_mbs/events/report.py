"""The events' written summaries: the one-table overview (terminal, ``events_summary.*``)
and the JSON text of every ``summary.json``."""

from __future__ import annotations

from pathlib import Path

from fsae_mbs.result import json_text

KEY_FIGURES = {
    "tilt": lambda s: (
        _fmt("min Fz", s.get("min_fz_n"), "{:.0f} N")
        + f" at {_num(s.get('angle_deg_at_min'), '{:.1f}')} deg"
    ),
    "brake": lambda s: (
        "locks "
        + " ".join(f"{k} {_num(v, '{:.3f}')}" for k, v in (s.get("lock_time_s") or {}).items())
        + f" s, stop {_num(s.get('stopping_distance_m'), '{:.1f}')} m"
    ),
    "acceleration": lambda s: (
        f"75 m in {_num(s.get('time_s'), '{:.3f}')} s, peak "
        f"{_num(s.get('peak_long_acc_g'), '{:.2f}')} g, shifts {len(s.get('shift_times_s') or [])}"
    ),
    "ackermann": lambda s: f"tau_s {_num(s.get('tau_s'), '{:.4f}')}",
    "skidpad": lambda s: (
        f"{_num(s.get('circle_time_s'), '{:.3f}')} s, "
        f"{_num(s.get('speed_kph'), '{:.1f}')} km/h, {_num(s.get('lat_acc_g'), '{:.2f}')} g, "
        f"roll {_num(s.get('roll_deg'), '{:.2f}')} deg"
    ),
    "step-steer": lambda s: (
        f"K_us {_num(s.get('k_us_rad_per_g'), '{:.4f}')} rad/g, {len(s.get('points') or [])} points"
    ),
}


def _num(value, pattern: str) -> str:
    return "-" if value is None else pattern.format(value)


def _fmt(label: str, values, pattern: str) -> str:
    if not values:
        return f"{label} -"
    return f"{label} " + " ".join(f"{k} {_num(v, pattern)}" for k, v in values.items())


def summary_lines(reports: dict) -> list[str]:
    """A title (car, set-up, full or quick procedures), one row per event: name, verdict,
    wall time, key figures; then the reasons."""
    first = next(iter(reports.values())).summary
    variant = "quick variants" if first.get("quick") else "full procedures"
    title = f"FSAE events: {first.get('vehicle', '?')} / {first.get('setup', '?')}, {variant}"
    rows = [title, "", f"{'event':<13}{'result':<8}{'wall s':>8}  key figures", "-" * 96]
    notes = []
    for name, report in reports.items():
        summary = report.summary
        verdict = "pass" if summary.get("passed") else "FAIL"
        figures = KEY_FIGURES.get(name, lambda s: "")(summary)
        rows.append(f"{name:<13}{verdict:<8}{summary.get('wall_time_s', 0.0):>8.1f}  {figures}")
        notes.append(f"  {name}: {summary.get('reason', '')}")
    return [*rows, "", "reasons:", *notes]


def write_overview(reports: dict, out_dir: Path, lines: list[str]) -> Path:
    """``events_summary.json`` (every summary) and ``events_summary.txt`` (the table)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    data = {name: report.summary for name, report in reports.items()}
    file = out_dir / "events_summary.json"
    file.write_text(json_text(data))
    (out_dir / "events_summary.txt").write_text("\n".join(lines) + "\n")
    return file
