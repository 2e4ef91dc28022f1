"""The layering of docs/architecture.md, checked: every bumplib module belongs to a layer, and
imports only from its own layer or the ones below it; module-level imports have no cycles.

A new module must be placed in LAYERS (and in the architecture document's picture) — the test
fails until it is, so the document cannot drift from the code."""
import ast
from collections import defaultdict
from graphlib import CycleError, TopologicalSorter
from pathlib import Path

import pytest

import bumplib

ROOT = Path(bumplib.__file__).parent

# layer number -> module names (a package name covers its submodules); the same table as the
# picture in docs/architecture.md, bottom to top
LAYERS = {
    0: ("constants", "paths", "files", "display", "plausibility", "registry", "published",
        "assumptions", "params", "blas", "workers", "liftoff"),
    1: ("roads", "knots", "comfort", "recordings", "measured", "synthetic"),
    2: ("lagrange", "discretisation", "numeric"),
    3: ("models",),
    4: ("grid_road", "scan_plan", "scan", "quiet", "simulation", "road_batch", "stacks",
        "reducers", "sweeps", "cluster", "unilateral"),
    5: ("equivalent_quarter_car", "identify"),
    6: ("plotting", "ledger"),
    7: ("papers", "bump_map", "crossing", "exercises", "mechanics", "tryit", "explorer",
        "validation", "bumplib"),
}
# imports made inside a function on purpose, against the direction of the layers: none may
# be added without a reason here
UPWARD_ON_PURPOSE = {}


def _modules():
    out = {}
    for path in sorted(ROOT.rglob("*.py")):
        parts = ["bumplib", *path.relative_to(ROOT).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _imports(name, path):
    """(imported bumplib module, at module level?) for every import in ``path``."""
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    top = set(map(id, tree.body))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            base = ".".join(package[:len(package) - node.level + 1]) if node.level else ""
            stem = ".".join(p for p in (base, node.module or "") if p)
            for alias in node.names:
                target = next((m for m in (f"{stem}.{alias.name}", stem) if m in MODULES), None)
                if target and target != name:
                    found.append((target, id(node) in top))
        elif isinstance(node, ast.Import):
            found += [(a.name, id(node) in top) for a in node.names
                      if a.name in MODULES and a.name != name]
    return found


def layer(name):
    short = name.removeprefix("bumplib.") if name != "bumplib" else "bumplib"
    for number, names in LAYERS.items():
        if short in names or short.split(".")[0] in names:
            return number
    return None


def test_every_module_has_a_layer():
    missing = [m for m in MODULES if layer(m) is None]
    assert not missing, f"place these modules in LAYERS and docs/architecture.md: {missing}"


def test_imports_flow_down_the_layers():
    upward = []
    for name, path in MODULES.items():
        for target, _ in _imports(name, path):
            if layer(target) > layer(name) and (name, target) not in UPWARD_ON_PURPOSE:
                upward.append(f"{name} (layer {layer(name)}) imports {target} "
                              f"(layer {layer(target)})")
    assert not upward, "\n".join(upward)


def test_module_level_imports_have_no_cycle():
    graph = defaultdict(set)
    for name, path in MODULES.items():
        graph[name] |= {t for t, at_top in _imports(name, path) if at_top}
    try:
        tuple(TopologicalSorter(graph).static_order())
    except CycleError as err:
        pytest.fail(f"import cycle: {' -> '.join(err.args[1])}")


def test_the_architecture_document_names_every_layer_module():
    text = (ROOT.parent / "docs" / "architecture.md").read_text(encoding="utf-8")
    absent = [m for names in LAYERS.values() for m in names
              if m != "bumplib" and m not in text]
    assert not absent, f"docs/architecture.md does not mention {absent}"
