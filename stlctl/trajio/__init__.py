"""Trajectory files: the readers ``stlctl check`` uses and the ``trajectory.csv`` writer.

Formats read (design §4): a ``trajectory.json`` (``format: "stlctl.trajectory/1"``, mission
embedded), a JSON list of ``t, x, y[, theta]`` rows, or a CSV with a header naming the columns
``t, x, y[, theta][, v, omega]`` (any order, matched without case).  ``-`` reads standard input
(the format is told from the text).

Decisions:

- **Other headers.** ``columns`` (``--columns t=time,x=px,y=py,theta=yaw``) names the file's
  column (CSV) or key (JSON rows) for each of ours; the others keep their own names.
- **Controls in a CSV.** With both ``v`` and ``omega`` columns, rows ``0..N-2`` hold the input
  applied from that sample to the next; the last row's are not used (:func:`trajectory_csv`
  leaves them empty).  ``check`` then judges bounds and eq. (23) as for JSON.
- **Non-uniform timestamps** (CSV and JSON rows, with :func:`read_trajectory`'s ``resample``):
  the samples are resampled onto the mission's ``tau`` at ``t = k*tau`` for ``k = 0 ..
  floor(t_end/tau)`` by linear interpolation of ``x`` and ``y`` and of the *unwrapped* heading
  (``numpy.unwrap``, kept unwrapped), and a note says so.  Controls do not resample and are
  dropped (with a note).  The spec, collisions and workspace are then judged on the resampled
  samples and their segments; the speed check below uses the file's own samples.
  ``stlctl.trajectory/1`` files must be uniform (their ``tau`` says so).
- **Speed from positions** (:func:`fast_steps`, files without controls): a step whose distance
  over its duration exceeds ``v_max = max |v bounds|`` by more than :data:`SPEED_RTOL`.

Modules: ``text`` (file and stdin text, numbers), ``columns`` (``--columns``), ``json_read``
(format 1 and JSON rows; header and matrix readers shared with teams), ``csv_read``,
``read`` (:func:`read_trajectory`, resampling, :func:`fast_steps`), ``write``.
"""

from stlctl.trajio.columns import CSV_COLUMNS, parse_columns
from stlctl.trajio.json_read import Loaded
from stlctl.trajio.read import (
    SPEED_RTOL,
    TrajectoryFile,
    fast_steps,
    load_trajectory,
    read_trajectory,
)
from stlctl.trajio.text import MAX_FILE_BYTES, STDIN, number
from stlctl.trajio.write import trajectory_csv

__all__ = [
    "CSV_COLUMNS",
    "MAX_FILE_BYTES",
    "SPEED_RTOL",
    "STDIN",
    "Loaded",
    "TrajectoryFile",
    "fast_steps",
    "load_trajectory",
    "number",
    "parse_columns",
    "read_trajectory",
    "trajectory_csv",
]
