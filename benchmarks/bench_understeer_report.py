"""Wall time of the full understeer report of one set-up on the reference car.

Target: under 2 minutes on one core for one set-up (the Ackermann test, the
step-steer series, the constant-radius test and its camber-free rerun, the figures and
the HTML, PDF, CSV and JSON). Prints the time of each run and the total, wall and CPU
(the process's own time, which is what one free core would take). Not a test.

    python benchmarks/bench_understeer_report.py [--quick] [--setup FILE] [--out DIR]
"""

import argparse
import tempfile
import time
from pathlib import Path

from fsae_mbs.report import understeer_report
from fsae_mbs.report.runs import run_setup
from fsae_mbs.vehicle.folder import load_setup, load_vehicle

CAR = Path(__file__).resolve().parents[1] / "vehicles" / "fsae_reference"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--setup", default=None)
    parser.add_argument("--out", default=None, help="keep the report here")
    args = parser.parse_args()
    vehicle = load_vehicle(CAR, setup=load_setup(args.setup) if args.setup else None)
    out = Path(args.out or tempfile.mkdtemp(prefix="bench_understeer_"))
    wall, cpu = time.perf_counter(), time.process_time()
    runs = [run_setup(vehicle, quick=args.quick)]
    understeer_report.write(runs, out, quick=args.quick)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"{'run':<28}{'sim s':>8}{'wall s':>8}  status")
    for key, outcome in runs[0].outcomes.items():
        summary = outcome.summary
        print(
            f"{key:<28}{summary['simulated_time_s']:>8.1f}{summary['wall_time_s']:>8.1f}"
            f"  {outcome.status.value}"
        )
    print(f"total: {wall:.1f} s wall, {cpu:.1f} s CPU (target: under 120 s); report in {out}")


if __name__ == "__main__":
    main()
