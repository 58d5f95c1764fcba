"""The library's floors (DESIGN.md): no module imports one above it, and no import circles."""

from __future__ import annotations

import ast

from conftest import ROOT

FLOORS = {
    "errors": 0,
    "coordinates": 1,
    "equations": 2,
    "constraints": 2,
    "numerics": 2,
    "system": 3,
    "plotting": 4,
    "catalogue": 4,
    "widgets": 5,
    "checking": 5,
}


def imports_of(path):
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1 and node.module:
                out.add(node.module.split(".")[0])
            elif node.module and node.module.startswith("lagrange_lib."):
                out.add(node.module.split(".")[1])
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("lagrange_lib."):
                    out.add(alias.name.split(".")[1])
    return out


def test_every_module_has_a_floor():
    modules = {p.stem for p in (ROOT / "lagrange_lib").glob("*.py")} - {"__init__"}
    assert modules <= set(FLOORS), f"modules without a floor in DESIGN.md: {modules - set(FLOORS)}"


def test_no_module_imports_one_above_or_beside_it():
    for path in (ROOT / "lagrange_lib").glob("*.py"):
        if path.stem == "__init__":
            continue
        floor = FLOORS[path.stem]
        for other in imports_of(path):
            assert FLOORS[other] < floor, (
                f"{path.stem} (floor {floor}) imports {other} (floor {FLOORS[other]})"
            )
