"""``stlctl batch``: many missions x seeds on a process pool or a Dask cluster (design §5).

One *run* is one mission file and one seed.  The parent loads every mission file (a broken one
becomes that run's ``error``, the others still run), sends each run out as plain data (a *job*:
the normalised mission dict of :func:`~stlctl.mission.mission_to_dict`, the seed and the
options) to :func:`run_one`, and gets plain data back (every output file's contents, the
report).  The same :func:`run_one` runs in the local process pool and on Dask workers, so both
engines give byte-identical ``trajectory.json`` for the same mission and seed (decision 8).
The parent writes each run's folder ``OUT/<mission name>/seed-<n>/`` with the staging+rename
scheme of :mod:`stlctl.outputs`: a folder is there whole or not at all, also after Ctrl-C.

Decisions:

- Without ``seeds`` each mission runs once with its own ``planner.seed``.
- Plots are off by default (batch is for CI and sweeps; PNGs cost time and artifact space);
  with ``plots=True`` the worker draws them and sends the PNG bytes back.
- A mission file that does not load is one run (seed ``None``, whatever the seeds) and
  writes no folder (like ``solve``, which exits 2 before
  writing); its run has ``output: null``.  A run whose worker raised writes none either.
- ``resume`` skips a run whose folder holds a complete result: ``report.json`` says
  ``solved`` with the same seed, and ``trajectory.json``'s embedded mission is the current
  mission and passes ``check`` (:func:`completed`).
- Two mission files with the same ``name`` get distinct folders (``name-2``, ...), with a
  warning; the same file given twice runs once.
- Folder search skips hidden folders and the output folder itself (which holds
  ``mission.yaml`` files of earlier runs).

Modules: :mod:`~stlctl.batch.runs` (seeds, files, runs, jobs), :mod:`~stlctl.batch.worker`
(:func:`run_one`), :mod:`~stlctl.batch.engines` (process pool, Dask),
:mod:`~stlctl.batch.runner` (resume, folders, :class:`Batch`), :mod:`~stlctl.batch.report`
(summary, JSON, JUnit).
"""

from stlctl.batch.engines import DASK_HINT, DaskEngine, Engine, LocalEngine
from stlctl.batch.report import (
    JSON_FORMAT,
    batch_json,
    exit_code,
    junit_xml,
    summary,
    write_text_atomic,
)
from stlctl.batch.runner import Batch, Outcome, completed, run_batch, write_files
from stlctl.batch.runs import (
    DEFAULT_OUT,
    JOB_FORMAT,
    Run,
    default_jobs,
    find_missions,
    make_job,
    parse_seeds,
    plan_runs,
)
from stlctl.batch.worker import RESULT_FORMAT, run_one
from stlctl.errors import BatchError

__all__ = [
    "DASK_HINT",
    "DEFAULT_OUT",
    "JOB_FORMAT",
    "JSON_FORMAT",
    "RESULT_FORMAT",
    "Batch",
    "BatchError",
    "DaskEngine",
    "Engine",
    "LocalEngine",
    "Outcome",
    "Run",
    "batch_json",
    "completed",
    "default_jobs",
    "exit_code",
    "find_missions",
    "junit_xml",
    "make_job",
    "parse_seeds",
    "plan_runs",
    "run_batch",
    "run_one",
    "summary",
    "write_files",
    "write_text_atomic",
]
