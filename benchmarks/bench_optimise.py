"""Speed of the surrogate search: 10^6 surrogate evaluations plus the non-dominated
filter (target: under 10 s together). Not a test.

    python benchmarks/bench_optimise.py [--cases 256] [--factors 13] [--samples 1048576]

Fits each surrogate to ``--cases`` points of a smooth three-objective trade-off in
``--factors`` dimensions, evaluates it on ``--samples`` Sobol points and filters the
Pareto set of two and of three objectives, timing each step. As in ``study optimise``,
the objectives that share a surrogate kind share one model (the RBF's kernel matrix and
the quadratic's features are built once for all of them).
"""

import argparse
import time

import numpy as np
from scipy.stats import qmc

from fsae_mbs.studies.pareto import pareto_mask
from fsae_mbs.studies.surrogates import SURROGATE_CLASSES, make_surrogate, predict


def objectives(x: np.ndarray) -> np.ndarray:
    """Three smooth objectives in conflict over the unit cube (columns 0-2 matter most)."""
    rest = 0.1 * np.sum((x[:, 3:] - 0.5) ** 2, axis=1)
    return np.column_stack(
        [
            (x[:, 0] - 0.2) ** 2 + (x[:, 1] - 0.3) ** 2 + rest,
            (x[:, 0] - 0.8) ** 2 + (x[:, 2] - 0.6) ** 2 + rest,
            (x[:, 1] - 0.7) ** 2 + (x[:, 2] - 0.2) ** 2 + 0.5 * rest,
        ]
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=256)
    parser.add_argument("--factors", type=int, default=13)
    parser.add_argument("--samples", type=int, default=2**20)
    args = parser.parse_args()
    train = qmc.Sobol(args.factors, seed=0).random(args.cases)
    y = objectives(train)
    started = time.perf_counter()
    points = qmc.Sobol(args.factors, seed=1).random(args.samples)
    print(f"Sobol sample {args.samples} x {args.factors}: {time.perf_counter() - started:.2f} s")
    print(f"{'surrogate':>10} {'fit s':>7} {'eval s':>7} {'filter2 s':>9} {'front2':>7} "
          f"{'filter3 s':>9} {'front3':>7} {'total3 s':>8}")  # fmt: skip
    for kind in SURROGATE_CLASSES:
        started = time.perf_counter()
        model = make_surrogate(kind).fit(train, y)  # the three objectives, as the search does
        fitted = time.perf_counter()
        predicted = predict(model, points)
        evaluated = time.perf_counter()
        two = pareto_mask(predicted[:, :2])
        filtered2 = time.perf_counter()
        three = pareto_mask(predicted)
        filtered3 = time.perf_counter()
        print(
            f"{kind:>10} {fitted - started:7.2f} {evaluated - fitted:7.2f} "
            f"{filtered2 - evaluated:9.2f} {two.sum():7d} {filtered3 - filtered2:9.2f} "
            f"{three.sum():7d} {evaluated - fitted + filtered3 - filtered2:8.2f}"
        )


if __name__ == "__main__":
    main()
