"""Wall time of every FSAE event on the reference car, against its simulated time.

Target (issue 5): each event in at most 3x its simulated duration of wall time. The skidpad
counts all the runs of its limit-speed search. Prints one row per event; not a test.

    python benchmarks/bench_events.py [--quick] [--events tilt brake ...] [--out DIR]
"""

import argparse
import tempfile
import time
from pathlib import Path

from fsae_mbs import load_vehicle
from fsae_mbs.events import NAMES, run_event

CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--events", nargs="*", default=list(NAMES))
    parser.add_argument("--out", default=None, help="keep the outputs here")
    args = parser.parse_args()
    vehicle = load_vehicle(CAR)
    out = Path(args.out or tempfile.mkdtemp(prefix="bench_events_"))
    print(f"{'event':<13}{'runs':>5}{'sim s':>9}{'wall s':>9}{'wall/sim':>10}  result")
    tau_s = None
    for name in args.events:
        options = {"tau_s": tau_s} if name == "step-steer" else {}
        start = time.perf_counter()
        report = run_event(name, vehicle, quick=args.quick, **options)
        wall = time.perf_counter() - start
        report.save(out / name)
        summary = report.summary
        if name == "ackermann":
            tau_s = summary.get("tau_s")
        simulated = summary["simulated_time_s"]
        ratio = wall / simulated if simulated else float("nan")
        verdict = "pass" if report.passed else f"{report.status.value.upper()}: {report.reason}"
        print(
            f"{name:<13}{summary['runs']:>5}{simulated:>9.2f}{wall:>9.1f}{ratio:>10.2f}  {verdict}"
        )
    print(f"outputs in {out}")


if __name__ == "__main__":
    main()
