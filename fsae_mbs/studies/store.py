"""The study store: a folder of Parquet files, one row per case, written as cases finish.

Layout of a study folder::

    study.toml        the study file as run (a copy)
    study.json        the resolved study (absolute paths, base set-up, factors, objectives)
    cases/            Parquet files: case-<id>.parquet as each case finishes, merged into
                      part-<time>.parquet at the end of a run
    channels/<id>/    channel CSVs per case (when the study asks for them)

Every file in ``cases/`` has the same schema (:func:`schema`), so the folder is one
dataset as it is: ``pandas.read_parquet("DIR/cases")``,
``polars.read_parquet("DIR/cases/*.parquet")``,
``duckdb.sql("select * from 'DIR/cases/*.parquet'")``. Each file is written to a hidden
temporary name and renamed, so an interrupted run never leaves a half-written file and
readers skip the temporary ones. Writing (:class:`StudyStore`) and reading
(:class:`StudyReader`) are separate objects.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import os
import shutil
import time
import uuid
from pathlib import Path

from fsae_mbs._version import __version__
from fsae_mbs.errors import InputError
from fsae_mbs.result import json_text, to_jsonable
from fsae_mbs.studies.analyses import AnalysisSpec
from fsae_mbs.studies.cases import CaseRecord
from fsae_mbs.studies.study_file import Design, Factor, Objective, OptimiseSpec, Study, _constraint

CASES = "cases"
STUDY_JSON = "study.json"
#: Columns every store has, in order, before the factor, objective and constraint columns.
FIXED_COLUMNS = (
    "case_id",
    "case_index",
    "status",
    "feasible",
    "reason",
    "error",
    "wall_time_s",
    "analysis_time_s",
    "attempts",
    "worker",
    "finished_at",
    "analysis",
    "vehicle_files_hash",
    "vehicle_hash",
    "setup_hash",
    "package_version",
)


def schema(study: Study):
    """The Arrow schema of a study's rows."""
    import pyarrow as pa  # lazy: pyarrow

    fields = [
        ("case_id", pa.string()),
        ("case_index", pa.int64()),
        ("status", pa.string()),
        ("feasible", pa.bool_()),
        ("reason", pa.string()),
        ("error", pa.string()),
        ("wall_time_s", pa.float64()),
        ("analysis_time_s", pa.float64()),
        ("attempts", pa.int64()),
        ("worker", pa.string()),
        ("finished_at", pa.timestamp("ms", tz="UTC")),
        ("analysis", pa.string()),
        ("vehicle_files_hash", pa.string()),
        ("vehicle_hash", pa.string()),
        ("setup_hash", pa.string()),
        ("package_version", pa.string()),
    ]
    fields += [(f.name, pa.float64() if f.numeric else pa.string()) for f in study.factors]
    fields += [(o.name, pa.float64()) for o in study.objectives]
    fields += [(c.name, pa.bool_()) for c in study.constraints]
    fields.append(("metrics_json", pa.string()))
    return pa.schema(fields)


def evaluate_record(study: Study, metrics: dict, passed: bool) -> dict:
    """The objective values, constraint verdicts and feasibility of one case's metrics."""
    values = {o.name: o.value(metrics) for o in study.objectives}
    checks = {c.name: c.holds(metrics, passed) for c in study.constraints}
    finite = all(math.isfinite(v) for v in values.values())
    return {**values, **checks, "feasible": bool(finite and all(checks.values()))}


def row(study: Study, record: CaseRecord, files_hash: str) -> dict:
    """One store row of a case's record."""
    passed = record.status == "passed"
    has_outcome = record.status in ("passed", "failed")
    derived = evaluate_record(study, record.metrics, passed)
    if not has_outcome:
        derived["feasible"] = False
    return {
        "case_id": record.case_id,
        "case_index": record.index,
        "status": record.status,
        "reason": record.reason,
        "error": record.error,
        "wall_time_s": record.wall_time_s,
        "analysis_time_s": record.analysis_time_s,
        "attempts": record.attempts,
        "worker": record.worker,
        "finished_at": datetime.datetime.now(datetime.UTC),
        "analysis": study.analysis.label,
        "vehicle_files_hash": files_hash,
        "vehicle_hash": record.vehicle_hash,
        "setup_hash": record.setup_hash,
        "package_version": __version__,
        **{f.name: record.factors.get(f.name) for f in study.factors},
        **derived,
        "metrics_json": json.dumps(to_jsonable(record.metrics), sort_keys=True),
    }


class StudyStore:
    """Writes a study's rows into its folder (one file per finished case).

    Parameters
    ----------
    folder : path-like
        The study folder (created).
    study : Study
    resume : bool
        Continue a study already in ``folder``; otherwise a folder holding cases is refused.
    """

    def __init__(self, folder, study: Study, resume: bool = False):
        self.folder = Path(folder)
        self.study = study
        self.cases_dir = self.folder / CASES
        existing = list(self.cases_dir.glob("*.parquet")) if self.cases_dir.is_dir() else []
        if existing and not resume:
            raise InputError(
                "holds a study already: give --resume to continue it or another --out",
                file=self.folder,
            )
        if resume and existing:
            stored = StudyReader(self.folder).study
            if [f.name for f in stored.factors] != [f.name for f in study.factors]:
                raise InputError(
                    "the stored study has other factors: use another --out", file=self.folder
                )
        self.cases_dir.mkdir(parents=True, exist_ok=True)
        self._schema = schema(study)
        _atomic_text(self.folder / STUDY_JSON, json_text(study_to_json(study)))
        if study.source.is_file() and study.source.resolve() != (self.folder / "study.toml"):
            shutil.copyfile(study.source, self.folder / "study.toml")

    def stored_ids(self) -> set[str]:
        """Ids of the cases already in the store."""
        if not any(self.cases_dir.glob("*.parquet")):
            return set()
        return set(StudyReader(self.folder).raw()["case_id"])

    def write(self, record: CaseRecord, files_hash: str) -> Path:
        """Append one case: ``cases/case-<id>.parquet``, written whole then renamed."""
        import pyarrow as pa  # lazy: pyarrow
        import pyarrow.parquet as pq  # lazy: pyarrow

        table = pa.Table.from_pylist([row(self.study, record, files_hash)], schema=self._schema)
        path = self.cases_dir / f"case-{record.case_id}.parquet"
        temporary = self.cases_dir / f".{path.name}.tmp"
        pq.write_table(table, temporary)
        os.replace(temporary, path)
        return path

    def compact(self) -> Path | None:
        """Merge the one-case files into one ``part-<time>.parquet`` (same rows)."""
        import pyarrow.parquet as pq  # lazy: pyarrow

        singles = sorted(self.cases_dir.glob("case-*.parquet"))
        if len(singles) < 2:
            return None
        table = _concat(singles)
        # unique: two runs of one process may compact within the same second
        stamp = time.strftime("%Y%m%dT%H%M%S") + f"-{os.getpid()}-{uuid.uuid4().hex[:8]}"
        path = self.cases_dir / f"part-{stamp}.parquet"
        temporary = self.cases_dir / f".{path.name}.tmp"
        pq.write_table(table, temporary)
        os.replace(temporary, path)
        for single in singles:
            single.unlink()
        return path


def _concat(paths):
    """The files' rows as one table. Files written before the study's objectives or
    constraints were edited have other derived columns: a column one file lacks is null
    there (:meth:`StudyReader.table` recomputes them from ``metrics_json``)."""
    import pyarrow as pa  # lazy: pyarrow
    import pyarrow.parquet as pq  # lazy: pyarrow

    return pa.concat_tables([pq.read_table(p) for p in paths], promote_options="default")


def _atomic_text(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(f".{path.name}.tmp")
    temporary.write_text(text)
    os.replace(temporary, path)


# -- the resolved study, as JSON ----------------------------------------------------------


def study_to_json(study: Study) -> dict:
    """The resolved study as JSON-ready data (what :func:`study_from_json` reads)."""
    return to_jsonable(
        {
            "schema_version": 1,
            "name": study.name,
            "description": study.description,
            "source": str(study.source.resolve()),
            "vehicle_dir": str(study.vehicle_dir),
            "base_setup": study.base_setup,
            "road_friction": study.road_friction,
            "analysis": study.analysis.to_dict(),
            "objectives": [
                {"metric": o.metric, "goal": o.goal, "target": o.target} for o in study.objectives
            ],
            "constraints": [c.text for c in study.constraints],
            "factors": [
                {"name": f.name, "keys": list(f.keys), "levels": list(f.levels)}
                for f in study.factors
            ],
            "design": {
                "kind": study.design.kind,
                "samples": study.design.samples,
                "seed": study.design.seed,
                "file": None if study.design.file is None else str(study.design.file),
            },
            "time_limit_s": study.time_limit_s,
            "retries": study.retries,
            "save_channels": study.save_channels,
            "optimise": dataclasses.asdict(study.optimise),
        }
    )


def study_from_json(data: dict, source: Path) -> Study:
    """The :class:`Study` of a store's ``study.json``."""
    analysis = dict(data["analysis"])
    analysis.pop("track", None)
    analysis["events"] = tuple(analysis.get("events", ()))
    track = data["analysis"].get("track")
    design = dict(data["design"])
    return Study(
        name=data["name"],
        description=data.get("description", ""),
        source=Path(data["source"]),
        vehicle_dir=Path(data["vehicle_dir"]),
        base_setup=data["base_setup"],
        road_friction=data.get("road_friction"),
        analysis=AnalysisSpec(**analysis, track=None if track is None else Path(track)),
        objectives=tuple(Objective(**o) for o in data["objectives"]),
        constraints=tuple(_constraint(t, i, source) for i, t in enumerate(data["constraints"])),
        factors=tuple(
            Factor(f["name"], tuple(f["keys"]), tuple(f["levels"])) for f in data["factors"]
        ),
        design=Design(
            design["kind"],
            design["samples"],
            design["seed"],
            None if design["file"] is None else Path(design["file"]),
        ),
        time_limit_s=data.get("time_limit_s"),
        retries=int(data.get("retries", 1)),
        save_channels=bool(data.get("save_channels", False)),
        optimise=OptimiseSpec(
            **{
                k: tuple(v) if isinstance(v, list) else v
                for k, v in data.get("optimise", {}).items()
            }
        ),
    )


def case_columns(study: Study, constraints: bool = True) -> list[str]:
    """The columns a case table shows: id, status, factors, objectives (and constraints)."""
    return [
        "case_id",
        "status",
        "feasible",
        *[f.name for f in study.factors],
        *[o.name for o in study.objectives],
        *([c.name for c in study.constraints] if constraints else []),
        "wall_time_s",
    ]


class StudyReader:
    """Reads a study folder: the study and its table of cases.

    Parameters
    ----------
    folder : path-like
        A folder written by ``fsae-mbs study run``.
    """

    def __init__(self, folder):
        self.folder = Path(folder)
        file = self.folder / STUDY_JSON
        if not file.is_file():
            raise InputError("not a study folder (no study.json)", file=self.folder)
        self.study = study_from_json(json.loads(file.read_text()), file)

    def raw(self):
        """Every stored row as a pandas DataFrame, one per case id (the last written)."""
        import pandas as pd  # lazy: pandas

        files = sorted((self.folder / CASES).glob("*.parquet"))
        if not files:
            return pd.DataFrame(columns=[field.name for field in schema(self.study)])
        frame = _concat(files).to_pandas()
        frame = frame.sort_values("finished_at").drop_duplicates("case_id", keep="last")
        return frame.sort_values("case_index").reset_index(drop=True)

    def table(self):
        """The cases, objectives and constraints recomputed from the stored metrics with
        the study's current definitions (so an objective may be changed after the run)."""
        frame = self.raw()
        if frame.empty:
            return frame
        derived = [
            evaluate_record(self.study, json.loads(text), status == "passed")
            for text, status in zip(frame["metrics_json"], frame["status"], strict=True)
        ]
        for column in derived[0] if derived else ():
            frame[column] = [d[column] for d in derived]
        frame.loc[~frame["status"].isin(["passed", "failed"]), "feasible"] = False
        return frame

    def metrics(self):
        """One column per metric of the analysis (from ``metrics_json``), per case."""
        import pandas as pd  # lazy: pandas

        frame = self.raw()
        data = [json.loads(text) for text in frame["metrics_json"]]
        return pd.DataFrame(data, index=frame["case_id"])
