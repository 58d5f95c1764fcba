"""The editions of the book: full, student, answer key, and the take-home kit of notebooks.

One module holds what makes an edition, so that the student site, the student PDF, the
answer key and the kit cannot disagree about what a solution is. It is used two ways.

From the project root, with the project's environment (the Makefile calls these)::

    python book/_ext/editions.py config EDITION     # _build/EDITION_config.yml (book, student,
                                                    # solutions)
    python book/_ext/editions.py pdfs               # the three built PDFs into _build/pdf
    python book/_ext/editions.py kit                # _build/kit/lagrangian-formalism-notebooks.zip
    python book/_ext/editions.py downloads [--all]  # the PDFs and the kit into the built sites

As a local Sphinx extension (``_config.yml``) it does nothing in the full edition; with
``hide_solutions`` (the student edition) the ``.ipynb`` download of each page is the notebook
with its solutions removed, and the tag ``student`` is set for ``{only}`` blocks; with
``answer_key`` each page keeps only its exercises, each followed by its solution.

A solution is what sphinx-exercise calls one: a ``{solution}`` block in a markdown cell, or
everything from a ``{solution-start}`` cell to its ``{solution-end}`` cell, the code cells
between included (the gated form, which the book uses wherever a solution computes).
"""

from __future__ import annotations

import copy
import hashlib
import json
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "_build"
NAME = "lagrangian-formalism"
KIT = BUILD / "kit" / f"{NAME}-notebooks.zip"
PDF = BUILD / "pdf"
#: The editions printed by `make pdf`, each built under _build/print/<edition>.
PRINTED = {"book": NAME, "student": f"{NAME}-student", "solutions": f"{NAME}-solutions"}
#: Where each edition's site is built (`make book`, `make student`).
SITES = {"full": BUILD / "html", "student": BUILD / "student" / "_build" / "html"}
#: The files each site offers on its landing page: the student site has no solutions.
DOWNLOADS = {
    "full": [
        f"{NAME}.pdf",
        f"{NAME}-student.pdf",
        f"{NAME}-solutions.pdf",
        f"{NAME}-notebooks.zip",
    ],
    "student": [f"{NAME}-student.pdf", f"{NAME}-notebooks.zip"],
}

# A fenced directive: ``` or ::: (three or more), the directive's name in braces.
_FENCE = r"^(?P<fence>`{3,}|:{3,})\{%s\}[^\n]*\n(?:.*?\n)??(?P=fence)[ \t]*$\n?"
_SOLUTION_BLOCK = re.compile(_FENCE % "solution", re.M | re.S)
_GATE_START = re.compile(_FENCE % "solution-start", re.M | re.S)
_GATE_END = re.compile(_FENCE % "solution-end", re.M | re.S)


class EditionError(RuntimeError):
    """A notebook whose solutions cannot be removed cleanly (an unmatched gate)."""


# --- notebooks without solutions --------------------------------------------------------


def _text(cell) -> str:
    source = cell.get("source", "")
    return "".join(source) if isinstance(source, list) else source


def _with_text(cell, text: str):
    cell = copy.deepcopy(cell)
    cell["source"] = text
    return cell


def _strip_markdown(text: str, gated: bool, where: str) -> tuple[str, bool]:
    """A markdown cell's text that stays, and whether a gate is open after the cell."""
    if gated:
        end = _GATE_END.search(text)
        if not end:
            return "", True
        text = text[end.end() :]
    start = _GATE_START.search(text)
    if start:
        if _GATE_END.search(text, start.end()):
            raise EditionError(
                f"{where}: a solution-start and its solution-end share one cell; "
                "give each its own markdown cell."
            )
        return _SOLUTION_BLOCK.sub("", text[: start.start()]), True
    return _SOLUTION_BLOCK.sub("", text), False


def strip_solutions(notebook: dict, where: str = "notebook") -> dict:
    """The notebook without its solutions, their code cells, or any output.

    A markdown cell loses its ``{solution}`` blocks; the cells from a ``{solution-start}``
    to the next ``{solution-end}`` go, except for any text in those two cells before the
    start or after the end. Raises :class:`EditionError` on a gate that does not close.
    """
    cells, gated = [], False
    for cell in notebook.get("cells", []):
        if cell.get("cell_type") == "markdown":
            text, gated = _strip_markdown(_text(cell), gated, where)
            if text.strip():
                cells.append(_with_text(cell, text))
        elif not gated:
            kept = copy.deepcopy(cell)
            if kept.get("cell_type") == "code":
                kept["outputs"], kept["execution_count"] = [], None
            cells.append(kept)
    if gated:
        raise EditionError(f"{where}: a solution-start has no solution-end after it.")
    stripped = copy.deepcopy({k: v for k, v in notebook.items() if k != "cells"})
    stripped["cells"] = cells
    return stripped


def solution_cells(notebook: dict) -> list[str]:
    """The source of every code cell inside a gated solution (what a student must not get)."""
    found, gated = [], False
    for cell in notebook.get("cells", []):
        text = _text(cell)
        if cell.get("cell_type") == "markdown":
            if _GATE_START.search(text):
                gated = True
            if _GATE_END.search(text):
                gated = False
        elif gated and text.strip():
            found.append(text)
    return found


def toc_notebooks() -> list[str]:
    """The notebooks of the table of contents, as paths relative to the project root."""
    import yaml

    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    files = []

    def walk(entries):
        for entry in entries:
            if "file" in entry:
                files.append(entry["file"])
            walk(entry.get("sections", []))
            walk(entry.get("chapters", []))

    walk(toc.get("parts", []))
    return [f + ".ipynb" for f in files if (ROOT / f"{f}.ipynb").is_file()]


# --- the editions' configurations ---------------------------------------------------------


def write_config(edition: str) -> Path:
    """_build/<edition>_config.yml: _config.yml for the book, the student edition or the key.

    Each shares the execution cache of the site (an unchanged notebook is not run again) and
    names its PDF.
    """
    import yaml

    if edition not in PRINTED:
        raise SystemExit(f"unknown edition {edition!r}: use one of {', '.join(PRINTED)}.")
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    sphinx = config["sphinx"]["config"]
    if edition == "student":
        config["title"] += " (student edition)"
        sphinx["hide_solutions"] = True
    elif edition == "solutions":
        config["title"] += " (answer key)"
        sphinx["answer_key"] = True
        # Unnumbered headings: each exercise and solution carries the full book's number.
        sphinx["latex_elements"]["preamble"] += "\\setcounter{secnumdepth}{-1}\n"
    config["latex"]["latex_documents"]["targetname"] = f"{PRINTED[edition]}.tex"
    config["execute"]["cache"] = str(BUILD / ".jupyter_cache")
    # Paths that Jupyter Book reads relative to the configuration file.
    config["sphinx"]["local_extensions"] = {
        name: str((ROOT / path).resolve())
        for name, path in config["sphinx"]["local_extensions"].items()
    }
    BUILD.mkdir(exist_ok=True)
    path = BUILD / f"{edition}_config.yml"
    path.write_text(yaml.safe_dump(config, sort_keys=False, allow_unicode=True))
    return path


def latex_folder(edition: str) -> Path:
    """Where `make pdf` builds an edition's LaTeX and PDF."""
    return BUILD / "print" / edition / "_build" / "latex"


def collect_pdfs() -> list[Path]:
    """Copy the three built PDFs into _build/pdf."""
    PDF.mkdir(parents=True, exist_ok=True)
    copied = []
    for edition, name in PRINTED.items():
        built = latex_folder(edition) / f"{name}.pdf"
        if not built.is_file():
            raise SystemExit(f"{built.relative_to(ROOT)} is not built: run make pdf.")
        copied.append(Path(shutil.copy2(built, PDF / built.name)))
    return copied


# --- the take-home kit ----------------------------------------------------------------------

KIT_README = """\
# Lagrangian Formalism: the notebooks to run at home

The notebooks of the course companion's student edition (the exercises without their
solutions), the library they import (`{wheel}`), and the exact versions of the packages
they were tested with (`requirements.txt`). You need Python 3.11.

In this folder, the first command creates a virtual environment and installs everything
into it; the second opens the notebooks in JupyterLab, in your browser:

```sh
python3.11 -m venv .venv && .venv/bin/python -m pip install --require-hashes -r requirements.txt
.venv/bin/jupyter lab notebooks/
```

(On Windows: `py -3.11 -m venv .venv`, then `.venv\\Scripts\\python -m pip install
--require-hashes -r requirements.txt` and `.venv\\Scripts\\jupyter lab notebooks`.)

Start with `notebooks/book/coordinates.ipynb`, the first section of the chapter, and run
its cells from the top (*Run → Run All Cells*). The pages in `notebooks/book/interactive/`
have sliders that move only here, in a running notebook.
"""

_NOT_SOURCE = shutil.ignore_patterns("__pycache__", "*.pyc")
#: The packages of the kit besides the library: its dependencies and JupyterLab.
KIT_PACKAGES = ["jupyterlab", "ipykernel"]


def _wheel(out: Path) -> Path:
    """The lagrange_lib wheel, built from a copy of its sources (the project stays clean)."""
    source = out / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, source / name)
    shutil.copytree(ROOT / "lagrange_lib", source / "lagrange_lib", ignore=_NOT_SOURCE)
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--wheel-dir", out, source],
        check=True,
    )
    (wheel,) = out.glob("lagrange_lib-*.whl")
    return wheel


def _requirements(wheel: Path, out: Path) -> str:
    """The kit's packages pinned to the project's lock, with their hashes; the wheel last."""
    inputs = out / "kit.in"
    inputs.write_text("\n".join([str(wheel), *KIT_PACKAGES]) + "\n")
    uv = Path(sys.executable).parent / "uv"
    options = "--quiet --python-version 3.11 --universal --generate-hashes --no-header"
    lock = ROOT / "requirements.lock"
    result = subprocess.run(
        [str(uv), "pip", "compile", str(inputs), "--constraint", str(lock), *options.split()],
        check=True,
        capture_output=True,
        text=True,
    )
    lines = [line for line in result.stdout.splitlines() if str(wheel) not in line]
    digest = hashlib.sha256(wheel.read_bytes()).hexdigest()
    lines.append(f"./{wheel.name} --hash=sha256:{digest}")
    return "# The kit's packages, pinned to the versions the notebooks were tested with.\n" + (
        "\n".join(lines) + "\n"
    )


def build_kit(target: Path = KIT) -> Path:
    """The zip of the student notebooks, the library's wheel, requirements.txt and a README."""
    top = f"{NAME}-notebooks"
    with tempfile.TemporaryDirectory() as tmp:
        wheel = _wheel(Path(tmp))
        requirements = _requirements(wheel, Path(tmp))
        target.parent.mkdir(parents=True, exist_ok=True)
        partial = Path(tmp) / target.name  # written whole, then moved into place
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as kit:
            kit.writestr(f"{top}/README.md", KIT_README.format(wheel=wheel.name))
            kit.writestr(f"{top}/requirements.txt", requirements)
            kit.write(wheel, f"{top}/{wheel.name}")
            for path in toc_notebooks():
                notebook = json.loads((ROOT / path).read_text())
                student = strip_solutions(notebook, where=path)
                text = json.dumps(student, indent=1, ensure_ascii=False) + "\n"
                kit.writestr(f"{top}/notebooks/{path}", text)
        shutil.move(partial, target)
    return target


# --- downloads on the built sites -----------------------------------------------------------


def place_downloads(everything: bool = False) -> list[Path]:
    """Copy the PDFs and the kit into each built site's downloads/ (what its landing page offers).

    Copies what is built into the sites that are built; with ``everything``, a missing site
    or file is an error.
    """
    built = {path.name: path for path in [*PDF.glob("*.pdf"), KIT] if path.is_file()}
    placed = []
    for edition, site in SITES.items():
        if not (site / "index.html").is_file():
            if everything:
                raise SystemExit(f"the {edition} site is not built: run 'make publish'.")
            continue
        (site / "downloads").mkdir(exist_ok=True)
        for name in DOWNLOADS[edition]:
            if name in built:
                placed.append(Path(shutil.copy2(built[name], site / "downloads" / name)))
            elif everything:
                raise SystemExit(f"{name} is not built: run 'make publish'.")
    return placed


# --- the Sphinx extension -----------------------------------------------------------------


def _set_tags(app, config):
    if config.hide_solutions:
        app.tags.add("student")
    if config.answer_key:
        app.tags.add("answer_key")


def _student_downloads(app, exception):
    """The student site's .ipynb downloads are the notebooks without their solutions."""
    if exception or not app.config.hide_solutions or app.builder.format != "html":
        return
    sources = Path(app.outdir) / "_sources"
    for path in toc_notebooks():
        target = sources / path
        if target.is_file():
            notebook = json.loads((ROOT / path).read_text())
            target.write_text(json.dumps(strip_solutions(notebook, where=path), indent=1) + "\n")


def _answer_key(app, doctree, docname):
    """The answer key: the book's one LaTeX tree cut down to its exercises and solutions.

    What is left is each exercise followed by its solution, under the headings of the parts,
    pages and sections that hold them (unnumbered: the exercises carry the book's numbers);
    everything else goes. A reference to what was cut becomes plain text: an equation's number
    as the full book prints it (read from its LaTeX .aux, so `make pdf` builds the full book
    first), a section's name without a link.
    """
    if not app.config.answer_key or app.builder.name != "latex":
        return
    _prune(doctree)
    _unlink_what_was_cut(doctree, docname, app.config.math_eqref_format)


def _prune(doctree):
    """Keep the exercises, the solutions and the headings above them; remove the rest."""
    from docutils import nodes
    from sphinx_exercise.nodes import exercise_enumerable_node, exercise_node, solution_node

    kept = (exercise_node, exercise_enumerable_node, solution_node)
    # The root page's title is the document's title to the LaTeX writer, which does not
    # count it as a heading level: it stays, or every heading would move up one level.
    root = next((n for n in doctree.children if isinstance(n, nodes.section)), None)

    def has_block(node):
        return next(node.findall(lambda n: isinstance(n, kept)), None) is not None

    def prune(node):
        for child in list(node.children):
            if isinstance(child, (*kept, nodes.target)):
                continue
            if isinstance(child, nodes.Element) and (child is root or has_block(child)):
                prune(child)
            elif not (isinstance(child, nodes.title) and isinstance(node, nodes.section)):
                node.remove(child)

    prune(doctree)


def _labels_left(doctree, docname) -> tuple[set[str], set[str]]:
    """The LaTeX labels of what the pruned tree still holds: (labels, equation labels)."""
    from docutils import nodes
    from sphinx import addnodes

    labels, equations = set(), set()
    for node in doctree.findall(nodes.Element):
        page = next((a["docname"] for a in _ancestors(node) if "docname" in a), docname)
        labels.update(f"{page}:{i}" for i in node.get("ids", []))
        if isinstance(node, nodes.math_block) and node.get("label"):
            equations.add(f"equation:{node['docname']}:{node['label']}")
        if isinstance(node, addnodes.start_of_file):
            labels.add(f"{node['docname']}::doc")
    return labels, equations


def _unlink_what_was_cut(doctree, docname, eqref_format: str) -> None:
    from docutils import nodes
    from sphinx.builders.latex.nodes import math_reference

    labels, equations = _labels_left(doctree, docname)
    book = _equation_numbers()
    for ref in list(doctree.findall(math_reference)):
        label = f"equation:{ref['docname']}:{ref['target']}"
        if label in equations:
            continue
        if label not in book:
            raise RuntimeError(f"{label} is not in the full book's LaTeX (build it first)")
        ref.replace_self(nodes.Text(eqref_format.format(number=book[label])))
    for ref in list(doctree.findall(nodes.reference)):
        uri = ref.get("refuri", "")
        target = uri[1:].replace("#", ":") if "#" in uri else uri[1:] + "::doc"
        if uri.startswith("%") and target not in labels:
            ref.replace_self(ref.children)


def _equation_numbers() -> dict[str, str]:
    """{LaTeX label: number} of every equation of the full book, from its .aux file."""
    aux = latex_folder("book") / f"{NAME}.aux"
    if not aux.is_file():
        raise RuntimeError(f"the answer key needs the full book's {aux.name}: run make pdf")
    found = re.findall(r"\\newlabel\{(equation:[^}]*)\}\{\{([^}]*)\}", aux.read_text())
    return dict(found)


def _ancestors(node):
    node = node.parent
    while node is not None:
        yield node
        node = node.parent


def _latex_class_without_bbm(app):
    r"""The jupyterBook LaTeX class, without the one package the book's TeX set lacks.

    sphinx-jupyterbook-latex's class loads ``bbm`` only to define ``\RR``, ``\NN`` and
    the like with ``\mathbbm``, which the book never uses; ``bbm`` is in Debian's
    texlive-fonts-extra (1.4 GB installed). The copy of the class in the LaTeX folder
    leaves those lines out and is otherwise the same.
    """
    from sphinx.builders.latex import LaTeXBuilder

    if not isinstance(app.builder, LaTeXBuilder):
        return
    target = Path(app.outdir) / "jupyterBook.cls"
    if not target.is_file():
        raise RuntimeError("sphinx-jupyterbook-latex did not copy jupyterBook.cls")
    lines = target.read_text().splitlines(keepends=True)
    kept = [line for line in lines if "{bbm}" not in line and "\\mathbbm" not in line]
    target.write_text("".join(kept))


def setup(app):
    """The Sphinx extension: tags, the student site's downloads, the answer key, the class."""
    app.setup_extension("sphinx_exercise")
    app.add_config_value("answer_key", False, "env")
    app.connect("config-inited", _set_tags)
    app.connect("builder-inited", _latex_class_without_bbm, priority=900)
    app.connect("build-finished", _student_downloads)
    app.connect("doctree-resolved", _answer_key)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


def main(argv: list[str]) -> None:
    """The command line (see the module's docstring)."""
    match argv:
        case ["config", edition]:
            print(write_config(edition).relative_to(ROOT))
        case ["pdfs"]:
            for path in collect_pdfs():
                print(f"{path.relative_to(ROOT)}: {path.stat().st_size / 1e6:.2f} MB")
        case ["kit"]:
            path = build_kit()
            print(f"{path.relative_to(ROOT)}: {path.stat().st_size / 1e6:.2f} MB")
        case ["downloads", *flags] if set(flags) <= {"--all"}:
            for path in place_downloads(everything=bool(flags)):
                print(path.relative_to(ROOT))
        case _:
            raise SystemExit(__doc__.split("::")[1].split("\n\n")[1])


if __name__ == "__main__":
    main(sys.argv[1:])
