"""The public API: every module imports, declares __all__, and bl's set is documented."""
import importlib
import pkgutil
import re
from pathlib import Path

import pytest

import bumplib as bl

ROOT = Path(__file__).resolve().parents[1]
# every module but the command-line entry points (importing a __main__ runs it)
MODULES = sorted(m.name for m in pkgutil.walk_packages(bl.__path__, "bumplib.")
                 if not m.name.endswith(".__main__"))


@pytest.mark.parametrize("name", MODULES)
def test_every_module_imports_and_declares_all(name):
    mod = importlib.import_module(name)
    assert hasattr(mod, "__all__"), f"{name} has no __all__"
    missing = [n for n in mod.__all__ if not hasattr(mod, n)]
    assert not missing, f"{name}.__all__ names {missing}, which it does not define"


def test_simulate_is_the_function_and_simulation_the_module():
    import bumplib.simulation

    assert callable(bl.simulate) and bl.simulate is bumplib.simulation.simulate
    assert callable(bl.sweep) and callable(bl.sweeps.grid)
    assert not any(m.endswith(".simulate") for m in MODULES)


def test_the_readme_lists_every_public_name():
    """Each name of ``bl.__all__`` has its line in the README's "Public API" table."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## Public API"):]
    section = section[:section.index("\n## ", 1)]
    listed = set(re.findall(r"`bl\.([A-Za-z_]+)", section))
    assert set(bl.__all__) <= listed, sorted(set(bl.__all__) - listed)
