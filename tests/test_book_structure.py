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


def files_in(node) -> list[str]:
    """The files named in a part of _toc.yml, in order, nested sections included."""
    if isinstance(node, list):
        return [f for item in node for f in files_in(item)]
    if isinstance(node, dict):
        own = [node["file"]] if "file" in node else []
        return own + [f for key, value in node.items() if key != "file" for f in files_in(value)]
    return []


def chapter_pages() -> list[str]:
    """The pages listed under the caption "The chapter" of _toc.yml, nested sections included."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    (part,) = [p for p in toc["parts"] if p.get("caption") == "The chapter"]
    return files_in(part["chapters"])


#: The longest opening paragraph, in characters of its source with the line breaks as spaces:
#: about three lines of 120 characters (the intros have 289 to 341 now), so that a fourth line
#: fails.
INTRO_MAX = 400

#: The line under a title that names the section of the source a page follows.
SOURCE_NOTE = re.compile(r"^\*Sections? [^*]+ of the source\.\*$")
EQ_LABEL = re.compile(r"\$\$\s*\((eq-[^)\s]+)\)")
EQ_CITATION = re.compile(r"\{eq\}`([^`]+)`")


def chapter_notebooks() -> list[Path]:
    """The chapter's pages (notebooks all)."""
    return [ROOT / f"{e}.ipynb" for e in chapter_pages()]


def markdown_sources(path: Path) -> list[str]:
    cells = json.loads(path.read_text())["cells"]
    return ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]


def opening_paragraph(first_cell: str) -> str:
    """The first paragraph after the title (and the source note under it, if there is one)."""
    lines = first_cell.splitlines()
    titles = [k for k, line in enumerate(lines) if line.startswith("# ")]
    assert titles, "the first markdown cell has no title line '# ...'"
    paragraphs = "\n".join(lines[titles[0] + 1 :]).split("\n\n")
    paragraphs = [p.strip() for p in paragraphs if p.strip()]
    if paragraphs and SOURCE_NOTE.match(paragraphs[0]):
        paragraphs = paragraphs[1:]
    return paragraphs[0] if paragraphs else ""


def labels_outside_solutions(sources: list[str]) -> set[str]:
    """The equation labels a page defines in its text, not in a (gated) solution.

    A solution is dropped from the student edition, and a citation of its equation would break.
    """
    labels, inside = set(), False
    for source in sources:
        opening = source.lstrip()
        if opening.startswith("```{solution-start}"):
            inside = True
        elif opening.startswith("```{solution-end}"):
            inside = False
        elif not inside:
            labels |= set(EQ_LABEL.findall(source))
    return labels


def test_the_chapter_pages_are_found():
    pages = chapter_notebooks()
    assert len(pages) >= 7 and all(p.is_file() for p in pages), pages
    assert ROOT / "book/hamilton_principle.ipynb" in pages  # a nested section counts


@pytest.mark.parametrize("path", chapter_notebooks(), ids=lambda p: str(p.relative_to(BOOK)))
def test_a_chapter_page_opens_with_what_it_shows(path: Path):
    """After the title, a short paragraph (about three lines) says what the chapter page shows."""
    intro = opening_paragraph(markdown_sources(path)[0])
    assert intro, f"{path.name}: no paragraph after the title"
    assert not re.match(r"(\$\$|```|:::|#|[-*+] |\d+\. |\||\(sec-)", intro), (
        f"{path.name}: the page opens with {intro[:40]!r}, not with a paragraph of prose"
    )
    length = len(" ".join(intro.split()))
    assert 100 <= length <= INTRO_MAX, (
        f"{path.name}: the opening paragraph has {length} characters; say what the page shows "
        f"in about three lines (100 to {INTRO_MAX} characters)"
    )


@pytest.mark.parametrize("path", chapter_notebooks(), ids=lambda p: str(p.relative_to(BOOK)))
def test_a_chapter_page_ends_with_a_summary_of_its_equations(path: Path):
    """The last markdown cell is '## Summary', citing three or more of the page's own equations."""
    sources = markdown_sources(path)
    summary = sources[-1].strip()
    assert summary.startswith("## Summary\n"), (
        f"{path.name}: the last markdown cell is not a '## Summary': {summary[:60]!r}"
    )
    cited = EQ_CITATION.findall(summary)
    assert len(cited) >= 3, f"{path.name}: the summary cites {len(cited)} equations, not 3 or more"
    defined = labels_outside_solutions(sources)
    foreign = sorted(set(cited) - defined)
    assert not foreign, (
        f"{path.name}: the summary cites {foreign}, not equations of this page's text "
        "(defined elsewhere, or only inside a solution)"
    )


#: The tags under which a cell's code is not shown on the page (removed, or folded away).
CODE_NOT_SHOWN = {"remove-input", "remove-cell", "hide-input"}
#: The tag of a shown cell whose function or class definition is what its page teaches. Use it
#: sparingly: a helper that only serves the page goes into lagrange_lib or a hidden cell.
LESSON = "lesson"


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


@pytest.mark.parametrize("path", notebooks(), ids=lambda p: str(p.relative_to(BOOK)))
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
        if cell["cell_type"] != "code":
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
