"""Set-up studies: a study file, designs, a runner on any executor and a Parquet store.

Cheap to import: each name loads its module on first use. See ``docs/studies.md``.

Quick use::

    from fsae_mbs.studies import LocalPool, StudyReader, load_study, run_study

    study = load_study("studies/skidpad_camber_arb.toml")
    run_study(study, "runs/skidpad", LocalPool(workers=2))
    StudyReader("runs/skidpad").table()
"""

from fsae_mbs._lazy import lazy_names

_EXPORTS = {
    "Study": "fsae_mbs.studies.study_file",
    "load_study": "fsae_mbs.studies.study_file",
    "make_cases": "fsae_mbs.studies.designs",
    "run_analysis": "fsae_mbs.studies.analyses",
    "run_study": "fsae_mbs.studies.runner",
    "LocalPool": "fsae_mbs.studies.executors",
    "InProcess": "fsae_mbs.studies.executors",
    "DaskExecutor": "fsae_mbs.studies.executors",
    "StudyReader": "fsae_mbs.studies.store",
    "StudyStore": "fsae_mbs.studies.store",
    "pareto_mask": "fsae_mbs.studies.pareto",
}
__getattr__, __dir__ = lazy_names(__name__, _EXPORTS)

__all__ = sorted(_EXPORTS)
