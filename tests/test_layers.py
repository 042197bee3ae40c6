"""The package's imports only go down: each top-level part of `interact` imports only parts below
it in LAYERS (read from the source, every `import` and `from ... import`, also inside functions),
and no module imports round a loop."""

from __future__ import annotations

import ast
from pathlib import Path

import interact

ROOT = Path(interact.__file__).resolve().parent
# lowest first; a part may import the parts before it, never one after it
LAYERS = ["errors", "tolerances", "io", "body", "scene", "text", "measure", "result", "optim", "physics", "motion", "eval",
          "viz", "cli"]
TOP = {"__init__", "__main__"}   # the package's own entry points


def _modules() -> dict[str, Path]:
    out = {}
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def _imports(name: str, path: Path) -> set[str]:
    """Fully qualified interact modules that `name` imports."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")
                anchor = anchor[:len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            found.add(base)
            found |= {f"{base}.{a.name}" for a in node.names}
    return {m for m in found if m == "interact" or m.startswith("interact.")}


def _part(module: str) -> str | None:
    bits = module.split(".")
    return bits[1] if len(bits) > 1 else None


MODULES = _modules()
GRAPH = {name: {m for m in _imports(name, path) if m in MODULES} for name, path in MODULES.items()}


def test_every_part_has_a_layer():
    parts = {_part(m) for m in MODULES} - {None} - TOP
    assert parts <= set(LAYERS), f"add {sorted(parts - set(LAYERS))} to LAYERS"


def test_imports_only_go_down():
    rank = {p: i for i, p in enumerate(LAYERS)}
    wrong = []
    for name, deps in GRAPH.items():
        here = _part(name)
        if here is None or here in TOP:
            continue
        for dep in deps:
            there = _part(dep)
            if there is not None and there != here and there not in TOP and rank[there] > rank[here]:
                wrong.append(f"{name} imports {dep}")
    assert not wrong, "imports that run back up:\n" + "\n".join(sorted(wrong))


def test_no_import_circles():
    # Tarjan's strongly connected components over module imports (a package's __init__ that
    # re-exports its own submodules is not a circle: edges into a package from inside it are dropped)
    graph = {n: {d for d in deps if not n.startswith(d + ".")} for n, deps in GRAPH.items()}
    index, low, stack, on, circles = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                circles.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    assert not circles, f"import circles: {circles}"


def test_the_checker_sees_a_violation():
    """The rules above can fail: a scene module importing viz would be caught."""
    rank = {p: i for i, p in enumerate(LAYERS)}
    assert rank[_part("interact.viz.render")] > rank[_part("interact.scene.scene")]
    assert "interact.io" in _imports("interact.result", MODULES["interact.result"])
