"""Surrogates of several objectives at once equal one surrogate per objective.

The Pareto search fits the objectives that chose the same kind as one model (the RBF
kernel matrix and the quadratic features are built once); the interpolation and the
least-squares problems are linear in the data, so each column must come out as its own
fit would (to round-off).
"""

import numpy as np
import pytest
from scipy.stats import qmc

from fsae_mbs.studies.surrogates import make_surrogate, predict


def _data():
    x = qmc.Sobol(4, seed=3).random(64)
    y = np.column_stack([
        np.sin(3 * x[:, 0]) + x[:, 1] ** 2,
        100.0 + 20.0 * x[:, 2] * x[:, 3],  # another scale and offset: standardised apart
    ])  # fmt: skip
    return x, y, qmc.Sobol(4, seed=4).random(256)


@pytest.mark.parametrize("kind", ["rbf", "quadratic"])
def test_a_shared_model_predicts_each_objective_as_its_own_would(kind):
    x, y, points = _data()
    together = predict(make_surrogate(kind).fit(x, y), points)
    apart = np.column_stack([predict(make_surrogate(kind).fit(x, c), points) for c in y.T])
    assert together.shape == (256, 2)
    np.testing.assert_allclose(together, apart, rtol=1e-9, atol=1e-9)


@pytest.mark.slow  # trains a neural network per objective
def test_the_network_fits_one_network_per_objective():
    pytest.importorskip("sklearn")
    x, y, points = _data()
    together = make_surrogate("mlp").fit(x, y).predict(points)
    apart = make_surrogate("mlp").fit(x, y[:, 1]).predict(points)
    np.testing.assert_allclose(together[:, 1], apart, rtol=1e-12)
