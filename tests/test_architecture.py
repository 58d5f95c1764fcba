"""The library's floors: the one authority on which module may import which.

A module imports only from modules on lower floors (never its own floor or above), so there
are no import circles. The README quotes the floors from here (a test checks the quote), and
the heavy front-end libraries stay up where they are used: matplotlib from the plotting floor
up, ipywidgets in the widgets only.
"""

from __future__ import annotations

import ast

import pytest

from conftest import ROOT

#: The floors, lowest first.
FLOORS: dict[str, int] = {
    "errors": 0,
    "coordinates": 1,
    "_plain": 2,
    "_simplify": 2,
    "sketch": 2,
    "equations": 3,
    "constraints": 3,
    "numerics": 3,
    "oscillations": 3,
    "system": 4,
    "javascript": 4,
    "plotting": 5,
    "catalogue": 5,
    "widgets": 6,
    "checking": 6,
    "live": 7,
}
#: Third-party packages allowed only from a floor up: {package: lowest floor}.
HEAVY = {
    "matplotlib": FLOORS["plotting"],
    "PIL": FLOORS["plotting"],  # Pillow, which matplotlib requires: the player's frames
    "ipywidgets": FLOORS["widgets"],
    "IPython": FLOORS["widgets"],
}

LIBRARY = ROOT / "lagrange_lib"


def modules() -> list[str]:
    return sorted(p.stem for p in LIBRARY.glob("*.py") if p.stem != "__init__")


def _module_of(name: str) -> tuple[str, str | None]:
    """("library", module) for lagrange_lib or one of its modules, else ("external", package)."""
    if name == "lagrange_lib":
        return "library", "lagrange_lib"  # the whole package
    if name.startswith("lagrange_lib."):
        return "library", name.split(".")[1]
    return "external", name.split(".")[0]


def imports_of(source: str) -> tuple[set[str], set[str]]:
    """(library modules imported, third-party top-level packages imported) by a module."""
    found: dict[str, set] = {"library": set(), "external": set()}
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            # from .x import y, or from . import x
            names = [node.module] if node.module else [a.name for a in node.names]
            found["library"].update(n.split(".")[0] for n in names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            kind, module = _module_of(node.module)
            found[kind].add(module)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                kind, module = _module_of(alias.name)
                found[kind].add(module)
    return found["library"], found["external"]


def floors_text() -> str:
    """The floors as the README writes them: `a`; `b`, `c`; …"""
    levels = sorted(set(FLOORS.values()))
    return "; ".join(", ".join(f"`{m}`" for m in FLOORS if FLOORS[m] == level) for level in levels)


def test_every_module_has_a_floor():
    missing = set(modules()) - set(FLOORS)
    assert not missing, f"modules without a floor in tests/test_architecture.py: {missing}"
    assert not set(FLOORS) - set(modules()), "a floor names a module that does not exist"


@pytest.mark.parametrize("name", modules())
def test_module_imports_only_from_lower_floors(name):
    library, external = imports_of((LIBRARY / f"{name}.py").read_text())
    floor = FLOORS[name]
    assert "lagrange_lib" not in library, (
        f"{name} imports the package lagrange_lib itself; import the module it needs"
    )
    for other in library:
        assert other in FLOORS, f"{name} imports {other}, which has no floor"
        assert FLOORS[other] < floor, (
            f"{name} (floor {floor}) imports {other} (floor {FLOORS[other]}): "
            "imports go down the floors only"
        )
    for package, lowest in HEAVY.items():
        assert package not in external or floor >= lowest, (
            f"{name} (floor {floor}) imports {package}, which belongs on floor {lowest} and up"
        )


def test_the_checks_see_every_form_of_import():
    # The detector itself, on the forms a module could use.
    library, external = imports_of(
        "from lagrange_lib import System\nimport lagrange_lib.system\nfrom . import numerics\n"
        "from .plotting import x\nfrom lagrange_lib.widgets import y\nimport matplotlib.pyplot\n"
    )
    assert library == {"lagrange_lib", "system", "numerics", "plotting", "widgets"}
    assert external == {"matplotlib"}


def test_the_readme_quotes_the_floors():
    readme = (ROOT / "README.md").read_text()
    assert floors_text() in " ".join(readme.split()), (
        "the README's list of floors differs from tests/test_architecture.py; write it as:\n"
        + floors_text()
    )
