"""Global approximations of a study's objectives over its factors, and their errors.

Every surrogate maps points of the unit cube (one column per factor, see
:meth:`~fsae_mbs.studies.study_file.Factor.to_unit`) to one objective, and is judged by
k-fold cross-validation: each case predicted by a model that did not see it. ``fit``
takes one objective (``y`` of shape ``(n,)``) or several (``(n, k)``, predictions
``(m, k)``): the RBF and quadratic models of several objectives share their kernel or
feature matrix, so evaluating them over many points costs about one objective's time.

- ``"mlp"``: a neural network (scikit-learn ``MLPRegressor``, two tanh layers, early
  stopping on a held-out share of the training cases), inputs and output standardised.
- ``"rbf"``: a radial basis function interpolant (scipy ``RBFInterpolator``, cubic
  kernel r^3 with a linear tail and light smoothing; as accurate as the thin-plate spline
  on the manoeuvre study, normalised CV error 0.10-0.29 against 0.12-0.30, and evaluated
  in about half the time; the linear kernel where too few cases carry the tail).
- ``"quadratic"``: a full quadratic response surface by ridge-regularised least squares.

scikit-learn is an extra (``pip install 'fsae_mbs[optimise]'``), imported when the MLP is
built.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from fsae_mbs.errors import require_extra

#: Points per prediction call (bounds the memory of the RBF and quadratic features).
CHUNK = 131072


class MlpSurrogate:
    """Neural network with early stopping (scikit-learn), standardised in and out."""

    def __init__(self, seed: int = 0, hidden: tuple[int, ...] = (32, 32)):
        self.seed, self.hidden = seed, hidden

    def fit(self, x, y) -> MlpSurrogate:
        y = np.asarray(y, dtype=float)
        if y.ndim == 2:  # one network per objective
            self.columns = [MlpSurrogate(self.seed, self.hidden).fit(x, c) for c in y.T]
            return self
        self.columns = None
        require_extra("sklearn", "optimise")
        from sklearn.compose import TransformedTargetRegressor  # lazy: sklearn
        from sklearn.neural_network import MLPRegressor  # lazy: sklearn
        from sklearn.pipeline import make_pipeline  # lazy: sklearn
        from sklearn.preprocessing import StandardScaler  # lazy: sklearn

        network = MLPRegressor(
            hidden_layer_sizes=self.hidden,
            activation="tanh",
            alpha=1e-3,
            learning_rate_init=3e-3,
            max_iter=4000,
            early_stopping=True,
            validation_fraction=0.15,
            n_iter_no_change=60,
            random_state=self.seed,
        )
        self.model = TransformedTargetRegressor(
            regressor=make_pipeline(StandardScaler(), network), transformer=StandardScaler()
        ).fit(np.asarray(x), np.asarray(y))
        return self

    def predict(self, x) -> np.ndarray:
        if self.columns is not None:
            return np.column_stack([c.predict(x) for c in self.columns])
        return self.model.predict(np.asarray(x))


class RbfSurrogate:
    """Cubic radial basis functions with a linear tail (scipy)."""

    def __init__(self, seed: int = 0, smoothing: float = 1e-3):
        self.smoothing = smoothing

    def fit(self, x, y) -> RbfSurrogate:
        from scipy.interpolate import RBFInterpolator  # lazy: scipy

        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        self.mean = y.mean(axis=0)
        self.scale = np.where(y.std(axis=0) > 0.0, y.std(axis=0), 1.0)  # each objective
        tail = len(x) > x.shape[1] + 1  # a linear tail needs d + 1 points
        self.model = RBFInterpolator(
            x,
            (y - self.mean) / self.scale,
            kernel="cubic" if tail else "linear",  # cubic needs the tail; linear does not
            degree=1 if tail else 0,
            smoothing=self.smoothing,
        )
        return self

    def predict(self, x) -> np.ndarray:
        return self.mean + self.scale * self.model(np.asarray(x, dtype=float))


class QuadraticSurrogate:
    """Full quadratic response surface (constant, linear, squares and cross terms)."""

    def __init__(self, seed: int = 0, ridge: float = 1e-6):
        self.ridge = ridge

    @staticmethod
    def features(x) -> np.ndarray:
        x = np.asarray(x, dtype=float) - 0.5
        rows, dims = x.shape
        upper = np.triu_indices(dims)
        return np.hstack([np.ones((rows, 1)), x, x[:, upper[0]] * x[:, upper[1]]])

    def fit(self, x, y) -> QuadraticSurrogate:
        a = self.features(x)
        gram = a.T @ a
        gram += self.ridge * np.trace(gram) / gram.shape[0] * np.eye(gram.shape[0])
        self.coefficients = np.linalg.solve(gram, a.T @ np.asarray(y, dtype=float))
        return self

    def predict(self, x) -> np.ndarray:
        return self.features(x) @ self.coefficients


SURROGATE_CLASSES = {"mlp": MlpSurrogate, "rbf": RbfSurrogate, "quadratic": QuadraticSurrogate}
LABELS = {"mlp": "neural network (MLP)", "rbf": "radial basis functions", "quadratic": "quadratic"}


def make_surrogate(kind: str, seed: int = 0):
    """An unfitted surrogate of ``kind`` (``"mlp"``, ``"rbf"``, ``"quadratic"``)."""
    return SURROGATE_CLASSES[kind](seed=seed)


def predict(model, x) -> np.ndarray:
    """``model.predict`` over many points, in chunks of :data:`CHUNK` spread over a thread
    per core (scipy's RBF kernel loop and numpy release the GIL)."""
    x = np.asarray(x, dtype=float)
    chunks = [x[i : i + CHUNK] for i in range(0, len(x), CHUNK)]
    if len(chunks) == 1:
        return model.predict(x)
    with ThreadPoolExecutor(os.cpu_count() or 1) as pool:
        return np.concatenate(list(pool.map(model.predict, chunks)))


def cross_validated(kind: str, x, y, folds: int = 5, seed: int = 0) -> np.ndarray:
    """Out-of-fold predictions of ``y`` (one objective): each case by the surrogate
    trained on the other folds (shuffled k-fold)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    order = np.random.default_rng(seed).permutation(len(y))
    predicted = np.empty_like(y)
    for test in np.array_split(order, folds):
        train = np.setdiff1d(order, test)
        model = make_surrogate(kind, seed).fit(x[train], y[train])
        predicted[test] = model.predict(x[test])
    return predicted


def approximation_errors(actual, predicted) -> dict[str, float]:
    """The approximation errors of predictions against the model's values.

    Returns
    -------
    dict
        ``mean_relative_error``: mean of ``|predicted - actual| / |actual|``;
        ``normalised_std``: standard deviation of the error over that of the values
        (0 perfect, 1 no better than the mean); ``correlation``: Pearson's r between
        predicted and actual.
    """
    actual, predicted = np.asarray(actual, dtype=float), np.asarray(predicted, dtype=float)
    error = predicted - actual
    spread = actual.std()
    with np.errstate(divide="ignore", invalid="ignore"):
        relative = np.abs(error) / np.abs(actual)
    return {
        "mean_relative_error": float(np.mean(relative[np.isfinite(relative)]))
        if np.isfinite(relative).any()
        else float("nan"),
        "normalised_std": float(error.std() / spread) if spread > 0 else float("nan"),
        "correlation": float(np.corrcoef(actual, predicted)[0, 1]) if spread > 0 else float("nan"),
    }
