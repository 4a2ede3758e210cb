"""The core and the application apart: ``import quatplan`` (the core) works with numpy and
scipy alone, no core module imports :mod:`quatplan.app`, and no module of the package imports
another in a cycle, at any level (a function-level import included)."""

import ast
import json
import subprocess
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parent.parent / "quatplan"
#: What only the application needs (its extra), and the test suite's own oracles.
NOT_IN_THE_CORE = (
    "sympy",
    "matplotlib",
    "plotly",
    "nbconvert",
    "nbformat",
    "nbclient",
    "papermill",
    "IPython",
    "PIL",
    "jupyter_client",
    "interpolatepy",
    "toppra",
    "quatplan.app",
)


def _name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
# quatplan/__main__.py is the command line's launcher (``python -m quatplan``), not a module of
# the library: ``import quatplan`` never runs it, and it runs quatplan.app.cli.
CORE = sorted(m for m in MODULES if not m.startswith("quatplan.app") and m != "quatplan.__main__")


def _imports(module: str) -> list[tuple[str, int]]:
    """The package's modules that ``module`` imports, anywhere in it, with the line."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            names = [f"{target}.{a.name}" for a in node.names]
            found += [(n if n in MODULES else target, node.lineno) for n in names]
        elif isinstance(node, ast.Import):
            found += [(a.name, node.lineno) for a in node.names]
    return [(t, line) for t, line in found if t.split(".")[0] == "quatplan"]


def test_the_core_imports_with_numpy_and_scipy_alone():
    # every core module imported in a fresh interpreter in which the application's
    # dependencies cannot be imported at all (as after `pip install quatplan` without extras)
    code = f"""
import importlib, importlib.abc, json, sys
BLOCKED = {[m for m in NOT_IN_THE_CORE if not m.startswith("quatplan")]!r}
class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ImportError(f"{{name}} is not installed (blocked by the test)")
sys.meta_path.insert(0, Block())
for m in {CORE!r}:
    importlib.import_module(m)
print(json.dumps(sorted(sys.modules)))
"""
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    loaded = json.loads(run.stdout)
    leaked = [m for m in loaded if any(m == b or m.startswith(b + ".") for b in NOT_IN_THE_CORE)]
    assert leaked == []
    assert "quatplan.timing" in loaded and "quatplan.poses_io" in loaded


def test_no_core_module_imports_the_application():
    found = [
        f"{MODULES[m].relative_to(PACKAGE.parent)}:{line} imports {target}"
        for m in CORE
        for target, line in _imports(m)
        if target.startswith("quatplan.app")
    ]
    assert found == []


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles of a graph: Tarjan's strongly connected components of more than one
    module (or a module importing itself)."""
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in graph.get(v, ()):
                cycles.append(sorted(component))

    for v in graph:
        if v not in index:
            visit(v)
    return sorted(cycles)


def test_no_import_cycle_at_any_level():
    assert _cycles({m: {t for t, _ in _imports(m)} for m in MODULES}) == []


def test_the_cycle_check_can_fail():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a", "d"}, "e": {"a"}}
    assert _cycles(graph) == [["a", "b", "c"], ["d"]]
    assert _cycles({"a": {"b"}, "b": set()}) == []
    # a function-level import is an edge: the command line imports the report builder only
    # inside the function that runs `report`
    top_level = {
        n.module
        for n in ast.parse(MODULES["quatplan.app.cli.report"].read_text()).body
        if isinstance(n, ast.ImportFrom)
    }
    assert "html_report" not in top_level
    assert "quatplan.app.html_report" in {t for t, _ in _imports("quatplan.app.cli.report")}


def _untyped(function) -> list[str]:
    import inspect

    sig = inspect.signature(function)
    missing = [
        p.name
        for p in sig.parameters.values()
        if p.name != "self"
        and p.annotation is inspect.Parameter.empty
        and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]
    if sig.return_annotation is inspect.Signature.empty:
        missing.append("return")
    return missing


def test_the_public_api_is_typed():
    # every function of quatplan's top level, and the public methods of the classes users
    # call, annotate every parameter and the return (mypy checks them against the bodies in
    # CI; quatplan/py.typed tells type checkers of users' code to read them)
    import inspect

    import quatplan as qp

    assert (PACKAGE / "py.typed").is_file()
    untyped = {
        name: _untyped(obj)
        for name in qp.__all__
        if inspect.isfunction(obj := getattr(qp, name)) and _untyped(obj)
    }
    for cls in (qp.Curve, qp.ChartCurve, qp.ToolPath, qp.Motion):
        for name, f in inspect.getmembers(cls, inspect.isfunction):
            public = not name.startswith("_") or name == "__call__"
            constructor = name == "__init__" and cls is not qp.Motion  # time_optimal builds it
            if (public or constructor) and _untyped(f):
                untyped[f"{cls.__name__}.{name}"] = _untyped(f)
    assert untyped == {}
