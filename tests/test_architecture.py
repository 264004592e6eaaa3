"""The architecture of src/turbodyn, read from the source with `ast` (nothing is imported).

- no import cycles between modules (lazy imports inside functions count: they are dependencies
  too; imports under ``if TYPE_CHECKING:`` do not);
- the layers of docs/DEVELOPING.md: a module imports only from its own package or from a lower
  layer; the core (below plot/report/interop/cli) never imports matplotlib;
- nobody imports the top-level facade (``turbodyn/__init__.py``) except for ``__version__``:
  the facade is for users and imports everything lazily;
- modules stay below ~600 lines unless their docstring says why they are one concept.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PKG = "turbodyn"

#: layer of each package (or module), lowest first; docs/DEVELOPING.md draws the same
LAYERS = {
    "turbodyn.errors": 0, "turbodyn.units": 0, "turbodyn.numerics": 0,
    "turbodyn._args": 0.5,  # the API's argument converters: raise errors (0)
    "turbodyn.model": 1,
    "turbodyn.fe": 2, "turbodyn.results_io": 2,
    "turbodyn.model.summary": 2.5,  # a report on the model: its masses come from the mesh (fe)
    "turbodyn.bearings": 3,
    "turbodyn.analysis": 4, "turbodyn.transient": 4, "turbodyn.post": 4,
    "turbodyn.sweep": 4.5,  # runs the analyses (4) over many model variants
    "turbodyn.plot": 5, "turbodyn.interop": 5,
    "turbodyn.report": 6,
    "turbodyn.cli": 7,
}
PLOTTING_LAYER = 5  # matplotlib from here up only

#: cycles that exist today in files other engineers are changing; each entry is removed when
#: its fix is merged (the test then fails until it is: a stale exception is an error)
KNOWN_CYCLES: set = set()
#: imports against the layers, with the same reasons as the cycles above
KNOWN_LAYER_BREAKS: set = set()
#: modules over 600 lines owned by other branches today (their split is their issue)
KNOWN_LONG: set = set()  # every long module says why in its docstring
MAX_LINES = 600


def _modules() -> dict[str, tuple[Path, bool]]:
    out = {}
    for p in sorted((SRC / PKG).rglob("*.py")):
        parts = list(p.relative_to(SRC).with_suffix("").parts)
        is_pkg = parts[-1] == "__init__"
        if is_pkg:
            parts = parts[:-1]
        out[".".join(parts)] = (p, is_pkg)
    return out


MODULES = _modules()


def _is_type_checking(test: ast.expr) -> bool:
    return ((isinstance(test, ast.Name) and test.id == "TYPE_CHECKING")
            or (isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"))


class _Imports(ast.NodeVisitor):
    """(target module, imported names) of every import of one module, resolved to modules of
    the package (``from pkg import submodule`` counts as the submodule)."""

    def __init__(self, name: str, is_pkg: bool):
        self.name, self.is_pkg = name, is_pkg
        self.found: list[tuple[str, str]] = []  # (module, imported name or "")
        self.third_party: set[str] = set()

    def visit_If(self, node: ast.If) -> None:
        if _is_type_checking(node.test):
            for n in node.orelse:
                self.visit(n)
            return
        self.generic_visit(node)

    def _add(self, target: str, what: str) -> None:
        while target and target not in MODULES:
            target = target.rpartition(".")[0]
        if target and target != self.name:
            self.found.append((target, what))

    def visit_Import(self, node: ast.Import) -> None:
        for a in node.names:
            if a.name.split(".")[0] == PKG:
                self._add(a.name, "")
            else:
                self.third_party.add(a.name.split(".")[0])

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if node.level:
            base = self.name.split(".") if self.is_pkg else self.name.split(".")[:-1]
            base = base[:len(base) - (node.level - 1)]
            module = ".".join(base + ([node.module] if node.module else []))
        else:
            module = node.module or ""
        if module.split(".")[0] != PKG:
            self.third_party.add(module.split(".")[0])
            return
        for a in node.names:
            full = f"{module}.{a.name}"
            self._add(full if full in MODULES else module, a.name)


def _scan():
    edges, names, third = {}, {}, {}
    for m, (path, is_pkg) in MODULES.items():
        v = _Imports(m, is_pkg)
        v.visit(ast.parse(path.read_text(encoding="utf-8")))
        names[m] = v.found
        third[m] = v.third_party
        # the facade's __version__ is a constant, not a dependency on the facade
        edges[m] = {t for t, what in v.found if not (t == PKG and what == "__version__")}
    return edges, names, third


EDGES, NAMES, THIRD_PARTY = _scan()


def _cycles(edges: dict[str, set[str]]) -> list[frozenset[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(edges[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = set()
            while True:
                w = stack.pop()
                on.discard(w)
                comp.add(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(frozenset(comp))

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return out


def _layer(module: str) -> float:
    best = None
    for prefix, rank in LAYERS.items():
        if module == prefix or module.startswith(prefix + "."):
            if best is None or len(prefix) > len(best[0]):
                best = (prefix, rank)
    assert best is not None, f"{module}: no layer in LAYERS (add it, and to docs/DEVELOPING.md)"
    return best[1]


def _package(module: str) -> str:
    return ".".join(module.split(".")[:2])


def test_the_scan_sees_the_imports():
    """Guards the scanner itself: known edges, lazy ones included, TYPE_CHECKING ones not."""
    assert "turbodyn.fe.assemble" in EDGES["turbodyn.analysis.linear_system"]
    assert "turbodyn.analysis.equilibrium" in EDGES["turbodyn.plot._equilibrium"]
    assert "turbodyn.analysis.campbell" in EDGES["turbodyn.cli.cmd_campbell"]  # lazy, in run()
    # the facade: lazy by name, TYPE_CHECKING imports only, plus the numba-cache hook (a
    # module of its own that imports only os and sys at import time)
    assert EDGES[PKG] == {"turbodyn.numerics.numba_cache"}


def test_no_import_cycles():
    found = set(_cycles(EDGES))
    new = [sorted(c) for c in found - KNOWN_CYCLES]
    assert not new, f"import cycles: {new}"
    stale = [sorted(c) for c in KNOWN_CYCLES - found]
    assert not stale, f"fixed, so remove from KNOWN_CYCLES: {stale}"


def test_modules_import_only_their_own_package_or_lower_layers():
    breaks = sorted((a, b) for a, targets in EDGES.items() for b in targets
                    if a != PKG and _package(a) != _package(b) and _layer(b) >= _layer(a))
    assert set(breaks) - KNOWN_LAYER_BREAKS == set(), breaks
    assert KNOWN_LAYER_BREAKS <= set(breaks), "fixed, so remove from KNOWN_LAYER_BREAKS"


def test_core_never_imports_plotting_or_the_cli():
    core = [m for m in MODULES if m != PKG and _layer(m) < PLOTTING_LAYER]
    assert core
    bad = {m: sorted(THIRD_PARTY[m] & {"matplotlib", "mpl_toolkits", "plotly"}) for m in core}
    assert {m: v for m, v in bad.items() if v} == {}
    upward = {m: sorted(t for t in EDGES[m] if t.startswith(("turbodyn.plot", "turbodyn.cli",
                                                              "turbodyn.report")))
              for m in core}
    assert {m: v for m, v in upward.items() if v} == {}


def test_nobody_imports_the_facade_but_for_the_version():
    users = {m: sorted(what for t, what in NAMES[m] if t == PKG and what != "__version__")
             for m in MODULES}
    assert {m: v for m, v in users.items() if v} == {}


@pytest.mark.parametrize("module", sorted(MODULES))
def test_modules_are_short_or_say_why_not(module):
    path, _ = MODULES[module]
    rel = path.relative_to(SRC).as_posix()
    lines = path.read_text(encoding="utf-8").count("\n")
    if lines <= MAX_LINES or rel in KNOWN_LONG:
        return
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) or ""
    assert "kept whole on purpose" in doc, (
        f"{rel}: {lines} lines; split it, or say in its docstring why it is one concept "
        f"(\"kept whole on purpose: ...\")")
