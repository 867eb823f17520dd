"""The quick skidpad over a fine sweep of the front anti-roll lever, and its figure: limit
entry speed and circle time against the lever, this tree's search beside an older one's.

    python benchmarks/skidpad_lever_sweep.py --sweep OUT.json [--levers 0.046 0.048 ...]
    python benchmarks/skidpad_lever_sweep.py --plot NEW.json [--old OLD.json] --out FILE.png
    python benchmarks/skidpad_lever_sweep.py --against OLD_TREE --out FILE.png

``--sweep`` runs the sweep with the package on the path (this tree, or the one
``PYTHONPATH`` points to) and writes each lever's summary. ``--against`` runs it with
``OLD_TREE`` (for example ``git archive <commit> fsae_mbs | tar -x -C OLD_TREE``) and with
this tree, each in its own subprocess, then draws the figure (docs/procedures.md,
Skidpad). Each lever is one limit search, 4-6 quick skidpad runs.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CAR = REPO / "vehicles" / "fsae_reference"
LEVERS_M = (0.046, 0.048, 0.050, 0.052, 0.054)
KEY = "front.arb_rocker_lever_m"


def sweep(levers, out: Path) -> None:
    """Run the quick skidpad at each front lever; write ``{lever: summary}`` to ``out``."""
    from fsae_mbs import load_vehicle
    from fsae_mbs.events import run_event

    base = load_vehicle(CAR)
    rows = {}
    for lever in levers:
        car = base.with_setup(base.setup.with_values({KEY: lever}))
        start = time.perf_counter()
        summary = run_event("skidpad", car, quick=True).summary
        summary = json.loads(json.dumps(summary, default=str))
        summary["bench_wall_s"] = time.perf_counter() - start
        rows[f"{lever:.3f}"] = summary
        search = summary["search"]
        print(f"lever {lever:.3f} m: limit {search['limit_speed_kph']:.3f} km/h, circle "
              f"{summary['circle_time_s']:.4f} s, {summary['runs']} runs, "
              f"{summary['simulated_time_s']:.1f} s simulated, {summary['bench_wall_s']:.1f} s "
              "wall", flush=True)  # fmt: skip
    out.write_text(json.dumps(rows, indent=1) + "\n")


def series(rows: dict):
    """(lever mm, limit km/h, circle time s, lateral acceleration g) of a sweep."""
    levers = sorted(rows, key=float)
    return (
        [1e3 * float(lever) for lever in levers],
        [rows[lever]["search"]["limit_speed_kph"] for lever in levers],
        [rows[lever]["circle_time_s"] for lever in levers],
        [rows[lever]["lat_acc_g"] for lever in levers],
    )


def plot(new: dict, old: dict | None, out: Path) -> Path:
    """Limit entry speed and circle time against the front lever, new and old."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, (top, bottom) = plt.subplots(2, 1, figsize=(7.0, 6.4), sharex=True)
    lever, limit, circle, _ = series(new)
    top.plot(lever, limit, "C0o-", label="zero of the stability margin (to 0.05 km/h)")
    bottom.plot(lever, circle, "C0o-", label="at the limit (margin's zero)")
    if old is not None:
        lever_old, limit_old, circle_old, _ = series(old)
        top.plot(lever_old, limit_old, "C3s--", label="bisection to 1.5 km/h (before)")
        bottom.plot(lever_old, circle_old, "C3s--",
                    label="run at the bisection's limit (before)")  # fmt: skip
    top.set(ylabel="limit entry speed [km/h]",
            title="Quick skidpad, reference car: front anti-roll lever sweep")  # fmt: skip
    bottom.set(xlabel="front anti-roll rocker lever [mm] (longer: softer bar)",
               ylabel="first-circle time [s]")  # fmt: skip
    for axis in (top, bottom):
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=8)
        axis.ticklabel_format(useOffset=False)
    figure.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out, dpi=110)
    plt.close(figure)
    return out


def run_tree(tree: Path, levers, out: Path) -> dict:
    """The sweep with the package of ``tree``, in a subprocess."""
    command = [sys.executable, __file__, "--sweep", str(out),
               "--levers", *(str(lever) for lever in levers)]  # fmt: skip
    subprocess.run(command, check=True, env={**os.environ, "PYTHONPATH": str(tree)}, cwd=tree)
    return json.loads(out.read_text())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweep", type=Path, help="run the sweep, write its summaries here")
    parser.add_argument("--levers", type=float, nargs="+", default=LEVERS_M)
    parser.add_argument("--plot", type=Path, help="this tree's sweep (JSON) to draw")
    parser.add_argument("--old", type=Path, help="an older tree's sweep (JSON) beside it")
    parser.add_argument("--against", type=Path, help="an older tree: run both and draw")
    parser.add_argument("--out", type=Path, default=Path("skidpad_limit_sweep.png"))
    args = parser.parse_args()
    if args.sweep is not None:
        sweep(args.levers, args.sweep)
        return
    if args.against is not None:
        work = Path(tempfile.mkdtemp(prefix="skidpad_sweep_"))
        old = run_tree(args.against, args.levers, work / "old.json")
        new = run_tree(REPO, args.levers, work / "new.json")
        print(f"sweeps in {work}")
    else:
        new = json.loads(args.plot.read_text())
        old = json.loads(args.old.read_text()) if args.old else None
    print(f"wrote {plot(new, old, args.out)}")


if __name__ == "__main__":
    main()
