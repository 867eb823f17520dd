"""Speed of the study engine: parallel speed-up and per-case overhead, side by side.

Targets: 2 local workers at least 1.8x one worker on a study of at least 8 full
events; per-case overhead (process start, vehicle load, model build, static solve, store)
under 5 % of a full event's wall time. Runs the same brake-test study (8 cases over the
front brake balance) with 1 and with 2 workers, then times one model build with its
static solve in this process. Prints a table; not a test.

    python benchmarks/bench_studies.py [--quick] [--cases 8] [--event brake]

The engine's overhead per case is the 1-worker run's wall time, less the analyses' own
wall time and less the run's one-off start of the pool's fork server (timed apart),
divided by the cases; the model build and static solve are timed apart (they sit inside
each event's wall time). The brake test is the shortest full FSAE event, so its
percentages are the worst case; they are also given against the mean full event of
``fsae-mbs events`` (``--suite-event-s``, measured by ``benchmarks/bench_events.py``).
"""

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

from fsae_mbs import load_vehicle
from fsae_mbs.studies.executors import LocalPool
from fsae_mbs.studies.runner import run_study
from fsae_mbs.studies.store import StudyReader
from fsae_mbs.studies.study_file import load_study

REPO = Path(__file__).resolve().parents[1]
CAR = REPO / "vehicles" / "fsae_reference"


def write_study(folder: Path, event: str, cases: int, quick: bool) -> Path:
    levels = ", ".join(f"{v:.4f}" for v in np.linspace(0.55, 0.70, cases))
    path = folder / "bench.toml"
    path.write_text(f"""schema_version = 1
name = "bench_{event}"
[vehicle]
folder = "{CAR}"
[analysis]
kind = "event"
event = "{event}"
quick = {"true" if quick else "false"}
[[objectives]]
metric = "wall_time_s"
[[factors]]
key = "brake_balance_front"
levels = [{levels}]
""")
    return path


def timed_run(study, out: Path, workers: int) -> tuple[float, float]:
    """(run wall time, summed analysis wall time), s."""
    started = time.perf_counter()
    summary = run_study(study, out, LocalPool(workers), progress=False)
    wall = time.perf_counter() - started
    table = StudyReader(out).raw()
    assert summary.done == len(table), "every case stored"
    bad = table[table["status"] == "error"]
    if len(bad):
        print(f"  {len(bad)} cases failed: {bad['reason'].iloc[0]}")
    return wall, float(table["analysis_time_s"].sum())


def pool_start_s(study) -> float:
    """Wall time of starting the local pool's fork server (once per run, not per case), s."""
    from fsae_mbs.studies.executors import _context
    from fsae_mbs.studies.runner import study_tasks

    started = time.perf_counter()
    process = _context(study_tasks(study)[:1]).Process(target=time.sleep, args=(0.0,))
    process.start()
    process.join()
    return time.perf_counter() - started


def build_and_static_s() -> float:
    """Wall time of one vehicle load, model build and static solve, s."""
    from fsae_mbs.mbs import solve_static

    started = time.perf_counter()
    solve_static(load_vehicle(CAR))
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="quick events (not the target)")
    parser.add_argument("--cases", type=int, default=8)
    parser.add_argument("--event", default="brake")
    parser.add_argument(
        "--suite-event-s",
        type=float,
        default=None,
        metavar="S",
        help="mean wall time of a full FSAE event, s, for a second percentage",
    )
    args = parser.parse_args()
    folder = Path(tempfile.mkdtemp(prefix="bench_studies_"))
    study = load_study(write_study(folder, args.event, args.cases, args.quick))
    kind = "quick" if args.quick else "full"
    print(f"{args.cases} {kind} {args.event} events per run")
    start = pool_start_s(study)
    one, analysis_one = timed_run(study, folder / "one", 1)
    two, _ = timed_run(study, folder / "two", 2)
    per_event = analysis_one / args.cases
    overhead = (one - analysis_one - start) / args.cases
    build = build_and_static_s()
    print(f"{'pool start (once per run)':<34}{start:>9.2f} s")
    print(f"{'1 worker':<34}{one:>9.1f} s")
    print(f"{'2 workers':<34}{two:>9.1f} s   speed-up {one / two:.2f}x (target >= 1.8x)")
    print(f"{'mean event wall time':<34}{per_event:>9.2f} s")
    print(
        f"{'engine overhead per case':<34}{overhead:>9.3f} s   {100 * overhead / per_event:.1f} %"
        " of an event (process start, vehicle load, store)"
    )
    print(
        f"{'model build + static solve':<34}{build:>9.3f} s   {100 * build / per_event:.1f} %"
        " of an event (inside the event's time)"
    )
    total = overhead + build
    print(f"{'per-case overhead, all':<34}{total:>9.3f} s   {100 * total / per_event:.1f} % "
          f"of this event (target < 5 %)")  # fmt: skip
    if args.suite_event_s:
        print(f"{'':<34}{'':>11}   {100 * total / args.suite_event_s:.1f} % of the mean full "
              f"FSAE event ({args.suite_event_s:.1f} s)")  # fmt: skip


if __name__ == "__main__":
    main()
