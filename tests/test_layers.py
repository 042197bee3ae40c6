"""The package's imports only go down: each top-level part of `interact` imports only parts below
it in LAYERS, each part of `text` only parts below it in TEXT_LAYERS (read from the source, every
`import` and `from ... import`, also inside functions); no modules import each other in a loop,
and at no level of the package do its sub-packages."""

from __future__ import annotations

import ast
from pathlib import Path

import interact

ROOT = Path(interact.__file__).resolve().parent
# lowest first; a part may import the parts before it, never one after it
LAYERS = ["open3d_import", "errors", "tolerances", "io", "body", "scene", "text", "measure", "checks", "result", "optim", "physics",
          "motion", "eval", "viz", "cli"]
TEXT_LAYERS = ["encoder", "words", "pose", "language"]   # inside `text`: encoder, word lists, pose meaning, language
TOP = {"__init__", "__main__"}   # the package's own entry points


def modules(root: Path) -> dict[str, Path]:
    """Dotted module name -> file, for the package at `root`."""
    out = {}
    for path in root.rglob("*.py"):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def imports(name: str, path: Path, package: str) -> set[str]:
    """Fully qualified modules of `package` that module `name` imports."""
    tree = ast.parse(path.read_text(), filename=str(path))
    here = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = here.split(".")
                anchor = anchor[:len(anchor) - (node.level - 1)]
                base = ".".join(anchor + ([base] if base else []))
            found.add(base)
            found |= {f"{base}.{a.name}" for a in node.names}
    return {m for m in found if m == package or m.startswith(package + ".")}


def graph(root: Path) -> dict[str, set[str]]:
    """Module -> the package's modules it imports."""
    mods = modules(root)
    return {name: {m for m in imports(name, path, root.name) if m in mods} for name, path in mods.items()}


def part(module: str, depth: int = 1) -> str | None:
    """The part of `module` `depth` levels below the package (`interact.text.pose.score`, 2 -> `pose`)."""
    bits = module.split(".")
    return bits[depth] if len(bits) > depth else None


def upward(g: dict[str, set[str]], layers: list[str], inside: str | None = None) -> list[str]:
    """Imports that run up `layers`: between the top-level parts, or between the parts of the
    sub-package `inside`."""
    depth = 1 if inside is None else 2
    rank = {p: i for i, p in enumerate(layers)}
    wrong = []
    for name, deps in g.items():
        if inside is not None and part(name) != inside:
            continue
        here = part(name, depth)
        if here is None or here in TOP:
            continue
        for dep in deps:
            if inside is not None and part(dep) != inside:
                continue
            there = part(dep, depth)
            if there is not None and there != here and there not in TOP and rank[there] > rank[here]:
                wrong.append(f"{name} imports {dep}")
    return sorted(wrong)


def circles(g: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one node (Tarjan). A package's __init__ that
    re-exports its own submodules is not a circle: edges into a package from inside it are dropped."""
    g = {n: {d for d in deps if not n.startswith(d + ".")} for n, deps in g.items()}
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in g.get(v, ()):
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
                out.append(sorted(comp))

    for v in list(g):
        if v not in index:
            visit(v)
    return out


def subpackage_circles(g: dict[str, set[str]], packages: set[str]) -> list[list[str]]:
    """Circles between the sub-packages of one package: every module inside a sub-package counts
    as that sub-package (`interact.text.pose.score` -> `interact.text.pose`), at every level."""
    out = []
    for pkg in sorted(packages):
        subs = {p for p in packages if p.rsplit(".", 1)[0] == pkg}
        if len(subs) < 2:
            continue

        def owner(m):
            return next((s for s in subs if m == s or m.startswith(s + ".")), None)

        contracted: dict[str, set[str]] = {s: set() for s in subs}
        for name, deps in g.items():
            a = owner(name)
            if a is not None:
                contracted[a] |= {b for b in map(owner, deps) if b is not None and b != a}
        out += circles(contracted)
    return out


def packages(root: Path) -> set[str]:
    return {name for name, path in modules(root).items() if path.name == "__init__.py"}


GRAPH = graph(ROOT)


def test_every_part_has_a_layer():
    parts = {part(m) for m in GRAPH} - {None} - TOP
    assert parts <= set(LAYERS), f"add {sorted(parts - set(LAYERS))} to LAYERS"
    text = {part(m, 2) for m in GRAPH if part(m) == "text"} - {None} - TOP
    assert text <= set(TEXT_LAYERS), f"add {sorted(text - set(TEXT_LAYERS))} to TEXT_LAYERS"


def test_imports_only_go_down():
    wrong = upward(GRAPH, LAYERS) + upward(GRAPH, TEXT_LAYERS, inside="text")
    assert not wrong, "imports that run back up:\n" + "\n".join(wrong)


def test_no_import_circles():
    assert not circles(GRAPH), f"import circles: {circles(GRAPH)}"


def test_no_circles_between_subpackages():
    found = subpackage_circles(GRAPH, packages(ROOT))
    assert not found, f"sub-packages that import each other: {found}"


def test_the_checker_sees_a_violation(tmp_path):
    """A package with a scene module importing viz, a text.pose module importing text.language,
    two modules importing each other and two sub-packages importing each other: every rule fails."""
    pkg = tmp_path / "interact"
    files = {
        "__init__.py": "",
        "scene/__init__.py": "",
        "scene/scene.py": "from interact.viz.render import draw\n",
        "viz/__init__.py": "",
        "viz/render.py": "def draw():\n    from . import colours\n",
        "viz/colours.py": "from interact.viz import render\n",
        "text/__init__.py": "",
        "text/pose/__init__.py": "",
        "text/pose/score.py": "from interact.text.language import parse\n",
        "text/language/__init__.py": "",
        "text/language/parse.py": "import interact.text.pose.score\n",
    }
    for rel, src in files.items():
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        (pkg / rel).write_text(src)
    g = graph(pkg)
    assert upward(g, LAYERS) == ["interact.scene.scene imports interact.viz.render"]
    assert "interact.text.pose.score imports interact.text.language.parse" in upward(g, TEXT_LAYERS, inside="text")
    assert ["interact.viz.colours", "interact.viz.render"] in circles(g)
    assert subpackage_circles(g, packages(pkg)) == [["interact.text.language", "interact.text.pose"]]
