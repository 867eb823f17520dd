"""Cases as tasks: the picklable work item, its id, and what one worker does with it.

A worker receives a :class:`CaseTask` (plain data: the vehicle folder, the set-up values,
the analysis), builds its own vehicle from the files, runs the analysis and returns a
:class:`CaseRecord`; no Exudyn object ever crosses a process. Anything the analysis
raises becomes a record with status ``"error"`` and the traceback, so a study goes on.
"""

from __future__ import annotations

import hashlib
import json
import os
import socket
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from fsae_mbs._version import __version__
from fsae_mbs.result import Status, to_jsonable
from fsae_mbs.studies.analyses import AnalysisSpec, run_analysis
from fsae_mbs.vehicle import Setup
from fsae_mbs.vehicle.folder import load_vehicle

#: Vehicle-folder files that are not vehicle data (left out of the case id).
_NOT_DATA = (".md", ".py", ".pyc", ".txt")


@dataclass(frozen=True)
class CaseTask:
    """One case to run: everything a worker needs, as plain data.

    Attributes
    ----------
    case_id : str
        See :func:`case_id`.
    index : int
        Position in the study's design.
    factors : dict
        ``{factor name: value}`` of this case.
    vehicle_dir : Path
        The vehicle folder the worker loads.
    setup : dict
        The full set-up in its file form (:meth:`Setup.to_dict`).
    road_friction : float, optional
        Road friction override; None keeps the vehicle's.
    analysis : AnalysisSpec
    channels_dir : Path, optional
        Where to save the outcome's channels (``<dir>/<case_id>/``); None: not saved.
    """

    case_id: str
    index: int
    factors: dict
    vehicle_dir: Path
    setup: dict
    road_friction: float | None
    analysis: AnalysisSpec
    channels_dir: Path | None = None


@dataclass
class CaseRecord:
    """What came back from one case (one row of the store)."""

    case_id: str
    index: int
    factors: dict
    status: str
    reason: str = ""
    error: str = ""
    metrics: dict = field(default_factory=dict)
    wall_time_s: float = 0.0
    analysis_time_s: float = 0.0
    vehicle_hash: str = ""
    setup_hash: str = ""
    worker: str = ""
    attempts: int = 1

    @classmethod
    def failed(cls, task: CaseTask, error: str, wall_time_s: float = 0.0, attempts: int = 1):
        """A record of a case that produced no outcome (killed, timed out, lost)."""
        return cls(
            task.case_id,
            task.index,
            task.factors,
            Status.ERROR.value,
            error=error,
            wall_time_s=wall_time_s,
            attempts=attempts,
        )


def vehicle_files_hash(folder: Path) -> str:
    """SHA-256 (16 hex digits) of the vehicle folder's data files, set-ups excluded.

    The set-up enters a case id through its values; everything else the car is made of
    (``vehicle.toml``, hardpoint and curve CSVs, the tyre file) through this hash, so a
    changed file makes new case ids.
    """
    digest = hashlib.sha256()
    folder = Path(folder)
    for path in sorted(p for p in folder.rglob("*") if p.is_file()):
        relative = path.relative_to(folder)
        if relative.parts[0] == "setups" or "__pycache__" in relative.parts:
            continue
        if path.suffix in _NOT_DATA:
            continue
        digest.update(str(relative.as_posix()).encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def case_id(files_hash: str, setup: dict, road_friction, analysis: AnalysisSpec) -> str:
    """The id of a case: a hash of the vehicle files, the set-up values, the road, the
    analysis and the package version (the set-up's name does not count)."""
    values = {k: v for k, v in setup.items() if k != "name"}
    data = {
        "vehicle": files_hash,
        "setup": values,
        "road_friction": road_friction,
        "analysis": analysis.identity(),
        "version": __version__,
    }
    text = json.dumps(to_jsonable(data), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def evaluate(task: CaseTask) -> CaseRecord:
    """Run one case in this process: load the vehicle, run the analysis, never raise.

    The worker function of every executor (process pool, Dask).
    """
    started = time.perf_counter()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    record = CaseRecord(task.case_id, task.index, task.factors, Status.ERROR.value, worker=worker)
    try:
        setup = Setup.from_dict(task.setup, source=f"case {task.case_id}")
        vehicle = load_vehicle(task.vehicle_dir, setup=setup).on_road(task.road_friction)
        analysis_started = time.perf_counter()
        outcome = run_analysis(task.analysis, vehicle)
        record.analysis_time_s = time.perf_counter() - analysis_started
        record.status = outcome.status.value
        record.reason = outcome.reason
        record.metrics = {k: float(v) for k, v in outcome.metrics.items()}
        record.vehicle_hash, record.setup_hash = outcome.vehicle_hash, outcome.setup_hash
        if task.channels_dir is not None and outcome.channels:
            folder = Path(task.channels_dir) / task.case_id
            for stem, result in outcome.channels.items():
                result.save(folder / f"{stem}.csv")
    except Exception as error:  # noqa: BLE001 - a failing case is data, the study goes on
        record.status = Status.ERROR.value
        record.reason = f"{type(error).__name__}: {error}"
        record.error = traceback.format_exc()
    record.wall_time_s = time.perf_counter() - started
    return record
