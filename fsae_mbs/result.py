"""The result of a run: named channels with units in their names, plus metadata.

Shared by the multibody layer, the events and the reduced (lap-time) layers; no Exudyn.
Channel names end in their unit (``time_s``, ``fz_fl_n``, ``camber_fl_deg``,
``engine_speed_rpm``); unitless channels (``slip_ratio_fl``, ``throttle``, ``gear``) say
so by their name. Every channel is a float array of the same length.

File format
-----------
``result.save("run.csv")`` writes a CSV file whose header row is the channel names (so the
units travel with the data and any spreadsheet, pandas or MATLAB reads it) with the
values in full precision (the shortest digits that read back exactly, written by
Arrow's CSV writer), and a JSON sidecar ``run.json`` with the metadata (vehicle and
set-up hash, package version, solver settings, why the run stopped). CSV with
unit-bearing headers is the project's format for every table and diffs as text; a
``.npz`` path instead stores the same channels and metadata in one compressed numpy file
(about 10x smaller, for large studies).

The Outcome contract
--------------------
Every analysis (each event, the static solve, the lap, the optimal-control lap) returns one
:class:`Outcome`: its name, a :class:`Status` (passed / failed / error) with the reason
text beside it, a JSON summary (units in the key names), flat scalar :attr:`Outcome.metrics`
for studies, optional channel sets (:class:`Result`) and the vehicle and set-up hashes.
Computing writes no files; :meth:`Outcome.save` does. :func:`to_jsonable` is the one
converter to JSON-ready data.
"""

from __future__ import annotations

import csv
import dataclasses
import enum
import hashlib
import io
import json
import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError

FORMAT_VERSION = 1


class Result:
    """Channels (name -> 1-D float array, equal lengths) and metadata.

    Parameters
    ----------
    channels : Mapping[str, array-like]
        Channel name (unit in the name) -> values; ``time_s`` first by convention.
    metadata : Mapping, optional
        JSON-serialisable data about the run.

    Examples
    --------
    >>> r = Result({"time_s": [0.0, 0.1], "speed_m_per_s": [10.0, 10.5]})
    >>> r["speed_m_per_s"][-1], r.final("speed_m_per_s")
    (10.5, 10.5)
    """

    def __init__(self, channels: Mapping[str, Iterable[float]], metadata: Mapping | None = None):
        data = {}
        length = None
        for name, values in channels.items():
            array = np.asarray(values, dtype=float).reshape(-1)
            if length is None:
                length = array.size
            elif array.size != length:
                raise InputError(
                    f"channel has {array.size} values, others have {length}", key=str(name)
                )
            array.setflags(write=False)
            data[str(name)] = array
        self._data = data
        self.metadata = dict(metadata or {})

    # -- access ----------------------------------------------------------------------
    @property
    def channels(self) -> tuple[str, ...]:
        """Channel names, in order."""
        return tuple(self._data)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(f"no channel '{name}' (see result.channels)") from None

    def __contains__(self, name: object) -> bool:
        return name in self._data

    def __len__(self) -> int:
        """Number of samples (rows)."""
        return next(iter(self._data.values())).size if self._data else 0

    def final(self, name: str) -> float:
        """Last value of a channel."""
        values = self[name]
        if values.size == 0:
            raise ValueError(f"channel '{name}' is empty")
        return float(values[-1])

    def at(self, time_s: float, name: str) -> float:
        """A channel linearly interpolated at ``time_s`` (needs a ``time_s`` channel)."""
        return float(np.interp(time_s, self["time_s"], self[name]))

    def window(self, start_s: float, end_s: float) -> Result:
        """The rows with ``start_s <= time_s <= end_s``, same metadata."""
        keep = (self["time_s"] >= start_s) & (self["time_s"] <= end_s)
        return Result({k: v[keep] for k, v in self._data.items()}, self.metadata)

    def __repr__(self) -> str:
        return f"Result({len(self)} samples, {len(self._data)} channels)"

    # -- files -----------------------------------------------------------------------
    def save(self, path: str | Path) -> Path:
        """Write to ``path``: ``.csv`` (+ ``.json`` sidecar) or ``.npz``. Returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        meta = {"format_version": FORMAT_VERSION, **self.metadata}
        if path.suffix == ".npz":
            np.savez_compressed(
                path, __metadata__=np.array(json.dumps(to_jsonable(meta))), **self._data
            )
            return path
        if path.suffix != ".csv":
            raise InputError("result files end in .csv or .npz", file=path)
        # Arrow's C++ writer: shortest round-trip digits, 8x faster than the csv module.
        import pyarrow as pa  # lazy: pyarrow
        import pyarrow.csv as arrow_csv  # lazy: pyarrow

        header = io.StringIO()
        csv.writer(header, lineterminator="\n").writerow(self.channels)
        with path.open("wb") as handle:
            handle.write(header.getvalue().encode())
            if self._data:
                options = arrow_csv.WriteOptions(include_header=False)
                arrow_csv.write_csv(pa.table(self._data), handle, options)
        sidecar(path).write_text(json.dumps(to_jsonable(meta), indent=2))
        return path

    @classmethod
    def load(cls, path: str | Path) -> Result:
        """Read a file written by :meth:`save`.

        Raises
        ------
        InputError
            For a missing or malformed file (naming the file and the row).
        """
        path = Path(path)
        if not path.is_file():
            raise InputError("file not found", file=path)
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as data:
                meta = json.loads(str(data["__metadata__"])) if "__metadata__" in data else {}
                channels = {k: data[k] for k in data.files if k != "__metadata__"}
            return cls(channels, meta)
        with path.open(newline="") as handle:
            rows = list(csv.reader(handle))
        if not rows:
            raise InputError("empty result file", file=path)
        names = rows[0]
        try:
            values = np.array([[float(v) for v in row] for row in rows[1:]], dtype=float)
        except ValueError as error:
            raise InputError(f"non-numeric value ({error})", file=path) from None
        if values.size and values.shape[1] != len(names):
            raise InputError("rows and header differ in length", file=path)
        values = values.reshape(-1, len(names))
        meta_path = sidecar(path)
        meta = json.loads(meta_path.read_text()) if meta_path.is_file() else {}
        return cls({name: values[:, i] for i, name in enumerate(names)}, meta)


def sidecar(path: Path) -> Path:
    """The JSON metadata file beside a CSV result."""
    return path.with_suffix(".json")


def to_jsonable(value):
    """Plain JSON-ready data: mappings and sequences converted item by item, NumPy scalars
    and arrays as numbers and lists, non-finite floats as None, paths as strings, enums
    as their value, dataclasses as mappings of their fields."""
    if isinstance(value, enum.Enum):
        return to_jsonable(value.value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, list | tuple):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, Path):
        return str(value)
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return str(value)


def json_text(value) -> str:
    """``value`` as indented JSON text (via :func:`to_jsonable`) with a final newline."""
    return json.dumps(to_jsonable(value), indent=2) + "\n"


def _canonical(value):
    """Plain, ordered data for hashing (floats to 12 significant digits)."""
    if dataclasses.is_dataclass(value):
        return {f.name: _canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))}
    if isinstance(value, np.ndarray):
        return [_canonical(v) for v in value.tolist()]
    if isinstance(value, list | tuple):
        return [_canonical(v) for v in value]
    if isinstance(value, bool | int | str) or value is None:
        return value
    if isinstance(value, float | np.floating):
        return float(f"{float(value):.12g}") if math.isfinite(value) else str(value)
    if isinstance(value, Path):
        return value.name
    return str(value)


def data_hash(value, exclude: Iterable[str] = ()) -> str:
    """A stable SHA-256 (first 16 hex digits) of a dataclass tree's data.

    Parameters
    ----------
    value : object
        Dataclasses, mappings, arrays, numbers, strings.
    exclude : iterable of str
        Top-level field names left out (e.g. ``("setup", "source_dir")`` for a vehicle).
    """
    data = _canonical(value)
    if isinstance(data, dict):
        data = {k: v for k, v in data.items() if k not in set(exclude)}
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class Status(enum.StrEnum):
    """How an analysis ended: it ran and met its criterion, ran and did not, or could not run."""

    PASSED = "passed"
    FAILED = "failed"
    ERROR = "error"


#: Saves an outcome's plots into a folder and returns the files; a module-level function,
#: so that an Outcome stays picklable.
PlotWriter = Callable[["Outcome", Path], list[Path]]


@dataclass
class Outcome:
    """What one analysis found: the contract every event, lap and solve returns.

    Parameters
    ----------
    name : str
        The analysis (``"skidpad"``, ``"lap"``, ``"ocp"``, ``"static"``).
    status : Status
        Passed, failed or error; :attr:`reason` says why in words.
    reason : str
        Why the analysis ended as it did (read by people; code reads :attr:`status`).
    summary : dict
        The analysis's figures, units in the key names; may nest (per-wheel tables,
        steady-state points). Its JSON form is :meth:`to_json`.
    channels : dict of str to Result
        Optional channel sets by file stem (``"result"``, ``"driver_trace"``).
    vehicle_hash, setup_hash : str
        :func:`data_hash` of the vehicle (without its set-up) and of the set-up.
    plots : PlotWriter, optional
        Writes the analysis's plots; called by :meth:`save`.
    """

    name: str
    status: Status
    reason: str = ""
    summary: dict = field(default_factory=dict)
    channels: dict[str, Result] = field(default_factory=dict)
    vehicle_hash: str = ""
    setup_hash: str = ""
    plots: PlotWriter | None = None

    def __post_init__(self):
        self.status = Status(self.status)

    @classmethod
    def for_vehicle(cls, name: str, vehicle, status: Status, reason: str = "", **fields):
        """An outcome carrying ``vehicle``'s hashes (see :func:`vehicle_hashes`)."""
        return cls(name, status, reason, **vehicle_hashes(vehicle), **fields)

    @property
    def passed(self) -> bool:
        """True when the status is :attr:`Status.PASSED`."""
        return self.status is Status.PASSED

    @property
    def metrics(self) -> dict[str, float]:
        """Flat scalar figures for studies: the summary's numbers and booleans, with one
        level of per-item tables flattened as ``"key.item"`` (``"lock_time_s.fl"``)."""
        flat = {}
        for key, value in self.summary.items():
            if isinstance(value, Mapping):
                for item, inner in value.items():
                    if _is_scalar(inner):
                        flat[f"{key}.{item}"] = float(inner)
            elif _is_scalar(value):
                flat[key] = float(value)
        return flat

    def to_json(self) -> dict:
        """The JSON summary: :attr:`summary` with ``status``, ``reason`` and the hashes."""
        data = dict(self.summary)
        data["status"] = self.status.value
        data["reason"] = self.reason
        data.setdefault("vehicle_hash", self.vehicle_hash)
        data.setdefault("setup_hash", self.setup_hash)
        return to_jsonable(data)

    def save(self, folder: str | Path, summary_name: str = "summary.json") -> list[Path]:
        """Write the channel sets (CSV), the plots and the JSON summary into ``folder``; the
        summary lists every file written (itself last) under ``files``. Returns them."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        files = [result.save(folder / f"{stem}.csv") for stem, result in self.channels.items()]
        if self.plots is not None:
            files += self.plots(self, folder)
        files.append(folder / summary_name)
        files[-1].write_text(json_text({**self.to_json(), "files": [str(f) for f in files]}))
        return files


def _is_scalar(value) -> bool:
    return isinstance(value, bool | int | float | np.number) and not isinstance(value, str)


def vehicle_hashes(vehicle) -> dict[str, str]:
    """``{"vehicle_hash", "setup_hash"}`` of a vehicle: its data without the set-up (and
    without where it was loaded from) with its tyre's coefficients, and its set-up."""
    data = data_hash(vehicle, exclude=("setup", "source_dir", "extra", "tyre"))
    tyre = getattr(vehicle, "tyre", None)
    return {
        "vehicle_hash": data_hash({"data": data, "tyre": getattr(tyre, "coefficients", None)}),
        "setup_hash": data_hash(vehicle.setup.to_dict()),
    }


__all__ = [
    "Outcome", "Result", "Status", "data_hash", "json_text", "sidecar", "to_jsonable",
    "vehicle_hashes",
]  # fmt: skip
