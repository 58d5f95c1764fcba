"""The book's structure: table of contents, clean notebooks, every page on the library."""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

import pytest
import yaml

from conftest import BOOK, ROOT

PAGE_SUFFIXES = (".ipynb", ".md")


def toc_files() -> list[str]:
    """Every file named in _toc.yml, as a path without suffix relative to the root."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    found = [toc["root"]]

    def walk(node):
        if isinstance(node, dict):
            if "file" in node:
                found.append(node["file"])
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for item in node:
                walk(item)

    walk({k: v for k, v in toc.items() if k != "root"})
    return found


def book_pages() -> list[Path]:
    return sorted(
        p
        for p in BOOK.rglob("*")
        if p.suffix in PAGE_SUFFIXES
        and ".ipynb_checkpoints" not in p.parts
        and not {"_static", "_ext"} & set(p.relative_to(BOOK).parts)
    )


def notebooks() -> list[Path]:
    return [p for p in book_pages() if p.suffix == ".ipynb"]


def test_every_toc_entry_has_a_file():
    missing = []
    for entry in toc_files():
        if not any((ROOT / (entry + s)).is_file() for s in PAGE_SUFFIXES):
            missing.append(entry)
    assert not missing, f"_toc.yml names pages that do not exist: {missing}"


def test_every_page_is_in_the_toc():
    listed = {str(Path(e)) for e in toc_files()}
    absent = [
        str(p.relative_to(ROOT))
        for p in book_pages()
        if str(p.relative_to(ROOT).with_suffix("")) not in listed
    ]
    assert not absent, f"pages in book/ missing from _toc.yml: {absent}"


def test_toc_lists_each_page_once():
    entries = toc_files()
    assert len(entries) == len(set(entries)), "a page appears twice in _toc.yml"


def test_there_are_notebooks():
    assert notebooks(), "book/ holds no notebooks"


@pytest.mark.parametrize("path", notebooks(), ids=lambda p: str(p.relative_to(BOOK)))
def test_notebook_is_stored_without_outputs(path: Path):
    nb = json.loads(path.read_text())
    dirty = [
        i
        for i, cell in enumerate(nb["cells"])
        if cell["cell_type"] == "code" and (cell.get("outputs") or cell.get("execution_count"))
    ]
    assert not dirty, f"{path.name}: cells {dirty} carry outputs or execution counts; strip them"


@pytest.mark.parametrize("path", notebooks(), ids=lambda p: str(p.relative_to(BOOK)))
def test_notebook_runs_on_the_python3_kernel_and_uses_the_library(path: Path):
    nb = json.loads(path.read_text())
    assert nb["metadata"]["kernelspec"]["name"] == "python3"
    code = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "code")
    assert "lagrange_lib" in code, f"{path.name} does not call lagrange_lib"
    assert "assert " in code, f"{path.name} checks nothing: a page verifies what it states"


@pytest.mark.parametrize("path", notebooks(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_solution_in_a_notebook_is_gated(path: Path):
    """A notebook's solutions are gated (solution-start ... solution-end).

    Never the one-block ``{solution}``: the code cells that compute a solution then sit inside
    its box (folded on the site, removed in the student edition) instead of standing below it
    with their results.
    """
    for k, cell in enumerate(json.loads(path.read_text())["cells"]):
        if cell["cell_type"] == "markdown":
            source = "".join(cell["source"])
            assert "```{solution}" not in source, (
                f"{path.name}, cell {k}: an ungated {{solution}}; write it as "
                "```{solution-start} <label> ... ```{solution-end} around its text and code cells"
            )


#: The tags that fold a cell's code away on the site (MyST-NB), leaving its output.
HIDDEN_INPUT = {"hide-input", "remove-input"}


def setup_statements(source: str) -> bool:
    """Whether a code cell only sets up: imports, definitions, names, printing and figure style.

    IPython magics (``%matplotlib inline``) are set-up too. A cell that imports anything and
    then also computes or draws is a set-up cell as well: it opens the page with its imports.
    """
    code = "\n".join(line for line in source.splitlines() if not line.lstrip().startswith("%"))
    body = ast.parse(code).body
    return any(isinstance(node, ast.Import | ast.ImportFrom) for node in body)


@pytest.mark.parametrize("path", notebooks(), ids=lambda p: str(p.relative_to(BOOK)))
def test_the_setup_cell_is_folded_so_the_page_opens_with_its_text(path: Path):
    """The first code cell, when it imports (a set-up cell), is tagged hide-input or remove-input.

    On the site its code is then folded behind a toggle (its output stays), so the page opens
    with its text, not with a block of imports.
    """
    nb = json.loads(path.read_text())
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    assert code, f"{path.name} has no code cell"
    first = code[0]
    if setup_statements("".join(first["source"])):
        tags = set(first["metadata"].get("tags", []))
        assert tags & HIDDEN_INPUT, (
            f"{path.name}: the set-up cell (the first code cell, with the imports) is not tagged "
            "hide-input or remove-input, so the page opens with code"
        )


#: An exercise's opening line: its title, then its grade of one to three stars.
GRADED_EXERCISE = re.compile(r"^```\{exercise\} (?P<title>\S.*?) (?P<stars>★{1,3})$")


def exercise_openings() -> list[tuple[str, str]]:
    """(where, opening line) of every exercise in the book's pages."""
    found = []
    for path in book_pages():
        if path.suffix == ".ipynb":
            cells = json.loads(path.read_text())["cells"]
            texts = ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]
        else:
            texts = [path.read_text()]
        for text in texts:
            for line in text.splitlines():
                if line.startswith("```{exercise}"):
                    found.append((str(path.relative_to(BOOK)), line))
    return found


def test_every_exercise_is_titled_and_graded():
    """Each exercise says what it is about and how hard it is: "Title ★★" (see the legend)."""
    openings = exercise_openings()
    assert len(openings) >= 59
    bad = [f"{where}: {line!r}" for where, line in openings if not GRADED_EXERCISE.match(line)]
    assert not bad, "exercises without a title and a grade of ★ to ★★★:\n" + "\n".join(bad)
    grades = {len(GRADED_EXERCISE.match(line)["stars"]) for _, line in openings}
    assert grades == {1, 2, 3}


def test_the_exercises_page_explains_the_grades():
    legend = (BOOK / "applications" / "exercises.md").read_text()
    for stars in ("★", "★★", "★★★"):
        assert f"| {stars} |" in legend


#: The tags under which a cell's code is not shown on the page (removed, or folded away).
CODE_NOT_SHOWN = {"remove-input", "remove-cell", "hide-input"}
#: The tag of a shown cell whose function or class definition is what its page teaches. Use it
#: sparingly: a helper that only serves the page goes into lagrange_lib or a hidden cell.
LESSON = "lesson"
#: Expected exceptions, to be removed when their work is merged: a page relative to book/, or
#: one cell of a page as "page#cell-id". constraints.ipynb is being split into pages of their
#: own by another engineer; the Kapitza exercise of the moving support (its two code cells)
#: is being rewritten by the lead.
NOT_YET = {
    "constraints.ipynb",
    "applications/exercises_moving_support.ipynb#cell-41",
    "applications/exercises_moving_support.ipynb#cell-42",
}


def shown_code_problems(cell: dict) -> list[str]:
    """What a shown code cell must not hold: top-level definitions (unless a lesson), asserts.

    A definition is a function or a class at the top of the cell; an assert is any ``assert``
    outside a definition (in a loop too). Verification goes into a cell of its own tagged
    remove-input, a helper into lagrange_lib or a hidden cell.
    """
    source = "".join(cell["source"])
    code = "\n".join(
        line for line in source.splitlines() if not line.lstrip().startswith(("%", "!"))
    )
    tree = ast.parse(code)
    problems = []
    if LESSON not in cell["metadata"].get("tags", []):
        for node in tree.body:
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                problems.append(f"defines {node.name} (line {node.lineno})")

    def asserts(node) -> list[int]:
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef | ast.Lambda):
            return []
        found = [node.lineno] if isinstance(node, ast.Assert) else []
        for child in ast.iter_child_nodes(node):
            found += asserts(child)
        return found

    problems += [f"asserts (line {line})" for line in asserts(tree)]
    return problems


def _not_yet(path: Path):
    name = str(path.relative_to(BOOK))
    marks = [pytest.mark.xfail(reason=f"{name} is in NOT_YET")] if name in NOT_YET else []
    return pytest.param(path, marks=marks, id=name)


@pytest.mark.parametrize("path", [_not_yet(p) for p in notebooks()])
def test_shown_code_defines_no_helper_and_verifies_nothing(path: Path):
    """A shown code cell computes and shows; it defines no helper and holds no assert.

    Shown means not tagged remove-input, remove-cell or hide-input. A helper used by two pages
    belongs in lagrange_lib (with its test), one used by a page alone in a hidden cell; a cell
    that verifies is tagged remove-input, and a cell that computes a result keeps the result
    shown and moves its asserts into a remove-input cell after it. The tag ``lesson`` lets a
    definition show where the definition is what the page teaches.
    """
    name = str(path.relative_to(BOOK))
    bad = []
    for k, cell in enumerate(json.loads(path.read_text())["cells"]):
        if cell["cell_type"] != "code" or f"{name}#{cell.get('id')}" in NOT_YET:
            continue
        if CODE_NOT_SHOWN & set(cell["metadata"].get("tags", [])):
            continue
        bad += [f"cell {k} ({cell.get('id')}): {p}" for p in shown_code_problems(cell)]
    assert not bad, f"{name}: shown code cells with a helper or a check:\n" + "\n".join(bad)


def test_the_shown_code_check_sees_definitions_and_asserts():
    def cell(source, *tags):
        return {"cell_type": "code", "source": source, "metadata": {"tags": list(tags)}}

    assert shown_code_problems(cell("x = 1\nx")) == []
    assert shown_code_problems(cell("def f():\n    assert True\n")) == ["defines f (line 1)"]
    assert shown_code_problems(cell("class A:\n    pass\n")) == ["defines A (line 1)"]
    assert shown_code_problems(cell("def f():\n    assert True\n", LESSON)) == []
    assert shown_code_problems(
        cell("%matplotlib inline\nfor k in range(2):\n    assert k < 2")
    ) == ["asserts (line 2)"]
    # A lambda or a function nested in a definition is not a top-level helper.
    assert shown_code_problems(cell("sorted([2, 1], key=lambda v: -v)")) == []
