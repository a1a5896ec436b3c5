"""No import cycles inside ``stlctl/`` (docs/design.md §7: nothing imports from a floor above).

The graph is read from the source, not from a running interpreter, so that an import inside a
function (a lazy one) counts as much as one at the top: every ``import stlctl.x`` and
``from stlctl.x import y`` anywhere in a module is an edge, ``TYPE_CHECKING`` blocks included,
and so is a string constant that names an stlctl module (``importlib.import_module`` tables
such as ``stlctl.__init__``'s lazy API).  ``from stlctl.p import name`` is an edge to the
submodule ``stlctl.p.name`` when there is one, else to the package ``stlctl.p`` itself (a
name its ``__init__`` re-exports).  Importing ``stlctl.p.m`` also runs ``stlctl/p/__init__``,
but that implicit edge is left out: it would make every package that re-exports its own
submodules a cycle.
"""

from __future__ import annotations

import ast
import itertools
from collections.abc import Iterator, Mapping
from pathlib import Path

import pytest

import stlctl

Graph = Mapping[str, Mapping[str, int]]  # module -> {module it imports: first line}


def modules(root: Path) -> dict[str, Path]:
    """Dotted name -> file of every module of the package at ``root``."""
    out: dict[str, Path] = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _owner(name: str, mods: Mapping[str, Path]) -> str | None:
    """The module ``name`` is, or the innermost package of the tree it lies in."""
    while name and name not in mods:
        name = name.rpartition(".")[0]
    return name or None


def imports(name: str, path: Path, mods: Mapping[str, Path]) -> Iterator[tuple[str, int]]:
    """``(module, line)`` for every import of a module in ``mods`` that ``name`` makes."""
    top = next(iter(mods)).partition(".")[0]
    named = {m for m in mods if "." in m}  # a string that is the top package's name is not one
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.partition(".")[0] == top and (to := _owner(alias.name, mods)):
                    yield to, node.lineno
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join([*base, *([node.module] if node.module else [])])
            else:
                source = node.module or ""
            if source.partition(".")[0] != top:
                continue
            for alias in node.names:
                sub = f"{source}.{alias.name}"
                to = sub if sub in mods else _owner(source, mods)
                if to:
                    yield to, node.lineno
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in named:
            yield node.value, node.lineno  # a module named for importlib: imported by name


def import_graph(root: Path) -> dict[str, dict[str, int]]:
    """Module -> {module it imports: line of the first such import}, self-imports left out."""
    mods = modules(root)
    graph: dict[str, dict[str, int]] = {}
    for name, path in mods.items():
        edges = graph.setdefault(name, {})
        for to, line in imports(name, path, mods):
            if to != name:
                edges.setdefault(to, line)
    return graph


def knots(graph: Graph) -> list[set[str]]:
    """The strongly connected groups of two or more modules (Tarjan's algorithm, iterative):
    each module of a group reaches every other one through imports."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    groups: list[set[str]] = []
    for start in sorted(graph):
        if start in index:
            continue
        work = [(start, iter(sorted(graph.get(start, {}))))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph.get(w, {})))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                group = set()
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    group.add(w)
                    if w == v:
                        break
                if len(group) > 1:
                    groups.append(group)
    return groups


def cycles(graph: Graph) -> list[list[str]]:
    """One cycle ``[a, b, ..., a]`` through each knot, in sorted order; empty when none."""
    return sorted(_cycle_in(graph, g) for g in knots(graph))


def _cycle_in(graph: Graph, group: set[str]) -> list[str]:
    """A shortest cycle through the first module of ``group`` (breadth-first)."""
    first = min(group)
    came: dict[str, str] = {}
    frontier = [first]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v]):
                if w == first:
                    path = [v]
                    while path[-1] != first:
                        path.append(came[path[-1]])
                    return [first, *reversed(path[:-1]), first]
                if w in group and w not in came:
                    came[w] = v
                    nxt.append(w)
        frontier = nxt
    raise AssertionError(f"no cycle in {sorted(group)}")  # pragma: no cover - Tarjan's groups


def describe(graph: Graph, cycle: list[str]) -> str:
    """``a (line 3) -> b (line 12) -> a``: each arrow with the line of the import."""
    steps = [f"{a} (line {graph[a][b]})" for a, b in itertools.pairwise(cycle)]
    return " -> ".join([*steps, cycle[-1]])


def test_no_import_cycle_in_stlctl() -> None:
    root = Path(stlctl.__file__).parent
    graph = import_graph(root)
    assert len(graph) > 100 and "stlctl.pipeline" in graph["stlctl.cli.solve_cmd"]
    found = knots(graph)
    assert not found, "import cycles in stlctl/:\n" + "\n".join(
        f"{describe(graph, _cycle_in(graph, k))}\n  (all modules of this knot: {sorted(k)})"
        for k in found
    )


def test_no_module_imports_the_package_roof() -> None:
    # stlctl/__init__ (the Python API) imports lazily from every floor: an import of it from
    # below would be a cycle through it
    graph = import_graph(Path(stlctl.__file__).parent)
    assert [m for m, edges in graph.items() if "stlctl" in edges] == []


# ------------------------------------------------------------------ the finder finds them


def _package(tmp_path: Path, files: Mapping[str, str]) -> Path:
    root = tmp_path / "pkg"
    for rel, text in {"__init__.py": "", **files}.items():
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        (root / rel).write_text(text)
    return root


@pytest.mark.parametrize(
    ("files", "expected"),
    [
        # an import inside a function is an edge
        ({"a.py": "import pkg.b\n", "b.py": "def f():\n    from pkg import a\n"}, "a b a"),
        # so is one only for type checkers
        (
            {
                "a.py": "from pkg.b import B\n",
                "b.py": "if TYPE_CHECKING:\n    from pkg.a import A\n",
            },
            "a b a",
        ),
        # a package __init__'s re-export: taking a name from the package is an edge to it
        (
            {"sub/__init__.py": "from pkg.c import x\n", "c.py": "from pkg.sub import y\n"},
            "c sub c",
        ),
        # relative imports, a three-module cycle
        (
            {
                "a.py": "from . import b\n",
                "b.py": "from .c import z\n",
                "c.py": "from .a import q\n",
            },
            "a b c a",
        ),
        # a module named by a string (importlib.import_module)
        ({"a.py": "LAZY = {'f': ('pkg.b', 'f')}\n", "b.py": "import pkg.a\n"}, "a b a"),
    ],
)
def test_the_finder_sees_each_kind_of_import(
    tmp_path: Path, files: Mapping[str, str], expected: str
) -> None:
    graph = import_graph(_package(tmp_path, files))
    found = cycles(graph)
    assert [" ".join(m.removeprefix("pkg.") for m in c) for c in found] == [expected]
    assert describe(graph, found[0]).count("(line ") == len(found[0]) - 1


def test_the_finder_passes_layers_that_import_one_way(tmp_path: Path) -> None:
    files = {
        "low.py": "import os\nX = 'pkg.nothing'\n",
        "mid/__init__.py": "from pkg.mid.m import y\n",
        "mid/m.py": "from pkg import low\nfrom ..low import X\n",  # a package's own submodule
        "top.py": "def f():\n    from pkg.mid import y\n    import pkg.mid.m\n",
    }
    graph = import_graph(_package(tmp_path, files))
    assert graph["pkg.top"] == {"pkg.mid": 2, "pkg.mid.m": 3}
    assert graph["pkg.mid.m"] == {"pkg.low": 1}
    assert cycles(graph) == []
