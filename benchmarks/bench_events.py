"""Wall time of every FSAE event on the reference car, and old code against new side by side.

Target: each event in at most 3x its simulated duration of wall time. The skidpad
counts all the runs of its limit-speed search. Not a test; it prints its figures.

    python benchmarks/bench_events.py [--quick] [--events tilt brake ...] [--out DIR]
    python benchmarks/bench_events.py --against OLD_TREE [--repeats 3] [--quick]

``--against`` runs every event (full procedures unless ``--quick``) once per repeat with
the package in ``OLD_TREE`` (for example ``git archive <commit> | tar -x -C OLD_TREE``) and
with this tree, each in its own subprocess with ``PYTHONPATH`` pointing there, old and new
alternating so that both see the same load on a shared machine. It prints the median wall
time of each event, old and new, and every numeric summary figure of both with its
relative difference. ``--json FILE`` is the worker mode the comparison uses.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CAR = REPO / "vehicles" / "fsae_reference"
#: Summary entries that describe the run rather than the car's behaviour.
NOT_FIGURES = ("runs", "passed", "reason", "quick", "wall", "vehicle", "setup", "procedure")


def run_events(names, quick, out):
    """Run the events in order; yield (name, wall s, report)."""
    from fsae_mbs import load_vehicle
    from fsae_mbs.events import run_event

    vehicle = load_vehicle(CAR)
    tau_s = None
    for name in names:
        options = {"tau_s": tau_s} if name == "step-steer" else {}
        start = time.perf_counter()
        report = run_event(name, vehicle, quick=quick, **options)
        wall = time.perf_counter() - start
        if out is not None and hasattr(report, "save"):  # an Outcome (older trees wrote files)
            report.save(Path(out) / name)
        if name == "ackermann":
            tau_s = report.summary.get("tau_s")
        yield name, wall, report


def figures(summary, prefix=""):
    """The numeric entries of a summary, nested keys joined by '.'."""
    found = {}
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if any(word in key for word in NOT_FIGURES):
            continue
        if isinstance(value, dict):
            found.update(figures(value, name + "."))
        elif isinstance(value, list | tuple):
            for i, item in enumerate(value):
                if isinstance(item, int | float) and not isinstance(item, bool):
                    found[f"{name}[{i}]"] = float(item)
        elif isinstance(value, int | float) and not isinstance(value, bool):
            found[name] = float(value)
    return found


def table(names, quick, out):
    print(f"{'event':<13}{'runs':>5}{'sim s':>9}{'wall s':>9}{'wall/sim':>10}  result")
    for name, wall, report in run_events(names, quick, out):
        summary = report.summary
        simulated = summary["simulated_time_s"]
        ratio = wall / simulated if simulated else float("nan")
        verdict = "pass" if summary["passed"] else f"FAIL: {summary['reason']}"
        print(
            f"{name:<13}{summary['runs']:>5}{simulated:>9.2f}{wall:>9.1f}{ratio:>10.2f}  {verdict}"
        )
    print(f"outputs in {out}")


def worker(names, quick, out, json_file):
    rows = {}
    for name, wall, report in run_events(names, quick, out):
        rows[name] = {"wall_s": wall, "figures": figures(report.summary)}
    Path(json_file).write_text(json.dumps(rows))


def run_tree(tree, names, quick, json_file):
    command = [sys.executable, __file__, "--json", str(json_file), "--events", *names]
    if quick:
        command.append("--quick")
    env = {**os.environ, "PYTHONPATH": str(tree)}
    subprocess.run(command, check=True, env=env, cwd=tree)
    return json.loads(Path(json_file).read_text())


def relative(new, old):
    if old == new:
        return 0.0
    if old == 0.0 or not (math.isfinite(old) and math.isfinite(new)):
        return math.inf
    return (new - old) / abs(old)


def compare(old_tree, names, quick, repeats):
    work = Path(tempfile.mkdtemp(prefix="bench_events_"))
    runs = {"old": [], "new": []}
    for k in range(repeats):
        for label, tree in (("old", old_tree), ("new", REPO)):
            runs[label].append(run_tree(tree, names, quick, work / f"{label}{k}.json"))
    print(f"\nper-event wall time, median of {repeats} (old code: {old_tree})")
    print(f"{'event':<13}{'old s':>9}{'new s':>9}{'old/new':>9}")
    totals = {"old": 0.0, "new": 0.0}
    for name in names:
        walls = {
            label: statistics.median(run[name]["wall_s"] for run in runs[label]) for label in runs
        }
        for label in totals:
            totals[label] += walls[label]
        print(f"{name:<13}{walls['old']:>9.1f}{walls['new']:>9.1f}"
              f"{walls['old'] / walls['new']:>9.2f}")  # fmt: skip
    print(f"{'all':<13}{totals['old']:>9.1f}{totals['new']:>9.1f}"
          f"{totals['old'] / totals['new']:>9.2f}")  # fmt: skip
    print("\nsummary figures (first repeat; the runs are deterministic)")
    print(f"{'event':<13}{'figure':<44}{'old':>14}{'new':>14}{'rel. diff':>11}")
    for name in names:
        old, new = runs["old"][0][name]["figures"], runs["new"][0][name]["figures"]
        for key in sorted(set(old) | set(new)):
            a, b = old.get(key, math.nan), new.get(key, math.nan)
            print(f"{name:<13}{key:<44}{a:>14.6g}{b:>14.6g}{relative(b, a):>10.3%} ")


def main() -> None:
    from fsae_mbs.events.registry import FSAE_NAMES

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--events", nargs="*", default=list(FSAE_NAMES))
    parser.add_argument("--out", default=None, help="keep the outputs here")
    parser.add_argument("--against", type=Path, help="tree of the old code to compare with")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help=argparse.SUPPRESS)
    args = parser.parse_args()
    out = Path(args.out or tempfile.mkdtemp(prefix="bench_events_"))
    if args.json:
        worker(args.events, args.quick, out, args.json)
    elif args.against:
        compare(args.against.resolve(), args.events, args.quick, args.repeats)
    else:
        table(args.events, args.quick, out)


if __name__ == "__main__":
    main()
