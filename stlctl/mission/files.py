"""Reading a mission YAML file with the (line, column) of every key path, for messages."""

from __future__ import annotations

import stat
from pathlib import Path
from typing import Any

import yaml

from stlctl.errors import MissionError
from stlctl.mission.load import build
from stlctl.mission.model import Mission
from stlctl.mission.values import join

MAX_FILE_BYTES = 16 * 2**20  # far beyond any real mission; refuses runaway inputs


def load_mission_file(path: str | Path) -> Mission:
    """Read a YAML mission file (``yaml.safe_load`` semantics) with ``file:line`` in errors.

    Occupancy maps (``obstacles: [{occupancy: map.yaml}]``) are found relative to the file.
    """
    name = str(path)
    p = Path(path)
    try:
        if p.exists() and not p.is_dir():
            st = p.stat()
            if not stat.S_ISREG(st.st_mode):
                raise MissionError("is not a regular file; expected a mission YAML file", file=name)
            if st.st_size > MAX_FILE_BYTES:
                raise MissionError(
                    f"is {st.st_size / 2**20:.0f} MiB; a mission file is at most "
                    f"{MAX_FILE_BYTES // 2**20} MiB",
                    file=name,
                )
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MissionError("no such file; expected a mission YAML file", file=name) from None
    except IsADirectoryError:
        raise MissionError("is a directory; expected a mission YAML file", file=name) from None
    except UnicodeDecodeError:
        raise MissionError("is not UTF-8 text; expected a mission YAML file", file=name) from None
    except OSError as exc:
        raise MissionError(f"cannot be read ({exc.strerror or exc})", file=name) from None
    data, marks = parse_yaml(text, name)
    return build(data, name, marks)


def parse_yaml(text: str, name: str) -> tuple[Any, dict[str, tuple[int, int]]]:
    """``yaml.safe_load`` plus the (line, column) of every key path, both 1-based.

    Parsed by libyaml (``yaml.CSafeLoader``, the same nodes, marks and constructor as
    PyYAML's, ~7x faster: a field mission's comment header alone cost ~20 ms in the Python
    scanner) when PyYAML has it; a file it refuses, or anything else that goes wrong there, is
    parsed again by PyYAML's own loader, whose words every message keeps."""
    fast = getattr(yaml, "CSafeLoader", None)
    if fast is not None:
        try:
            return _parse(text, fast)
        except Exception:  # PyYAML's own loader below says what is wrong
            pass
    return _parse_or_explain(text, name)


def _parse(text: str, loader_type: Any) -> tuple[Any, dict[str, tuple[int, int]]]:
    loader = loader_type(text)
    try:
        node = loader.get_single_node()
        marks: dict[str, tuple[int, int]] = {}
        if node is not None:
            _record_marks(node, "", marks, set())
        data = loader.construct_document(node) if node is not None else None
    finally:
        loader.dispose()
    return data, marks


def _parse_or_explain(text: str, name: str) -> tuple[Any, dict[str, tuple[int, int]]]:
    """PyYAML's pure loader, its errors as :class:`MissionError` naming the file."""
    loader: yaml.SafeLoader | None = None
    try:
        loader = yaml.SafeLoader(text)  # the reader checks for unprintable characters here
        node = loader.get_single_node()
        marks: dict[str, tuple[int, int]] = {}
        if node is not None:
            _record_marks(node, "", marks, set())
        data = loader.construct_document(node) if node is not None else None
    except MissionError as exc:
        raise exc.located(name) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        what = ": ".join(s for s in (exc.context, exc.problem) if s) or "cannot be parsed"
        raise MissionError(
            f"invalid YAML: {what}",
            file=name,
            line=mark.line + 1 if mark else None,
            column=mark.column + 1 if mark else None,
        ) from None
    except yaml.YAMLError as exc:
        raise MissionError(f"invalid YAML: {exc}", file=name) from None
    except RecursionError:
        raise MissionError("invalid YAML: nested too deeply", file=name) from None
    except (ValueError, TypeError, OverflowError) as exc:
        raise MissionError(f"invalid YAML value: {exc}", file=name) from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, marks


def _record_marks(
    node: yaml.Node, path: str, marks: dict[str, tuple[int, int]], seen: set[int]
) -> None:
    marks.setdefault(path, (node.start_mark.line + 1, node.start_mark.column + 1))
    if id(node) in seen:
        return
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        keys: dict[str, int] = {}
        for k, v in node.value:
            if not isinstance(k, yaml.ScalarNode) or k.tag == "tag:yaml.org,2002:merge":
                continue
            key = str(k.value)
            child = join(path, key)
            line = k.start_mark.line + 1
            if key in keys:
                raise MissionError(
                    f"duplicate key '{key}' (first given on line {keys[key]})",
                    path=child,
                    line=line,
                )
            keys[key] = line
            marks.setdefault(child, (line, k.start_mark.column + 1))
            _record_marks(v, child, marks, seen)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _record_marks(item, f"{path}[{i}]", marks, seen)


def dump_yaml(data: Any) -> str:
    """``data`` as the YAML stlctl writes (``mission.yaml``): block style for mappings, flow
    style for lists of scalars, keys in order; libyaml's emitter when PyYAML has it (an
    occupancy map's hundreds of polygons take a third of the time), the same text."""
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
    return yaml.dump(data, Dumper=dumper, sort_keys=False, default_flow_style=None)


__all__ = ["MAX_FILE_BYTES", "dump_yaml", "load_mission_file", "parse_yaml"]
