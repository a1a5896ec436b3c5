"""The Mission value (design §1) and its loaders, as a package:

- :mod:`.table`: the one table of keys (kind, default, range, doc) that the validator, the
  values' defaults and the JSON Schema all read;
- :mod:`.model`: the frozen values (:class:`Mission`, :class:`Robot`, options);
- :mod:`.values`, :mod:`.shapes`, :mod:`.load`: validation (``load_mission(dict)``);
- :mod:`.files`: YAML with line numbers (``load_mission_file(path)``);
- :mod:`.schema`: ``mission_schema()`` (draft 2020-12) and ``mission_to_dict(m)``, the
  normalised form that ``load_mission`` reads back.

Every problem raises :class:`stlctl.errors.MissionError` naming the file, the key path and
what was expected (spec problems keep their own class, :class:`~stlctl.errors.SpecSyntaxError`
or :class:`~stlctl.errors.SpecError`, with the file and key ``spec`` put in front).
"""

from __future__ import annotations

from stlctl.mission.files import MAX_FILE_BYTES, dump_yaml, load_mission_file, parse_yaml
from stlctl.mission.load import build, load_mission
from stlctl.mission.model import Mission, OptimizerOptions, PlannerOptions, Robot
from stlctl.mission.schema import mission_schema, mission_to_dict
from stlctl.mission.table import MISSION_VERSION, STL_KEYWORDS

# the old module's private names, still used by callers written against it (cli --set)

__all__ = [
    "MAX_FILE_BYTES",
    "MISSION_VERSION",
    "STL_KEYWORDS",
    "Mission",
    "OptimizerOptions",
    "PlannerOptions",
    "Robot",
    "build",
    "dump_yaml",
    "load_mission",
    "load_mission_file",
    "mission_schema",
    "mission_to_dict",
    "parse_yaml",
]
