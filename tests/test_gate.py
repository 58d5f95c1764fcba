"""The gate is real: a notebook that raises fails the strict build and fails nbval.

The book's own configuration builds a small copy of the book: a root page and one notebook
that imports the library. With a cell that raises, the strict build and nbval both fail on
it; the same copy without that cell passes both, so the failure is the notebook's alone.
"""

from __future__ import annotations

import shutil
import subprocess

import nbformat
import pytest
import yaml

from conftest import BIN, ROOT, jupyter_book

pytestmark = pytest.mark.slow

BROKEN = "broken_gate_check"


def small_book(root, raises: bool):
    """A copy of the book's configuration with a root page and one notebook."""
    for name in ("_config.yml",):
        shutil.copy2(ROOT / name, root / name)
    book = root / "book"
    for folder in ("_ext", "_static"):
        shutil.copytree(ROOT / "book" / folder, book / folder)
    shutil.copy2(ROOT / "book" / "references.bib", book / "references.bib")
    (book / "intro.md").write_text("# A small book\n\nIts one chapter computes.\n")
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    code = "import lagrange_lib\nassert lagrange_lib.t.is_real"
    if raises:
        code += "\nraise RuntimeError('the gate must catch this')"
    nb.cells = [
        nbformat.v4.new_markdown_cell("# A page that computes\n\nIts one cell runs the library."),
        nbformat.v4.new_code_cell(code),
    ]
    nbformat.write(nb, book / f"{BROKEN}.ipynb")
    toc = {"format": "jb-book", "root": "book/intro", "chapters": [{"file": f"book/{BROKEN}"}]}
    (root / "_toc.yml").write_text(yaml.safe_dump(toc, sort_keys=False))
    return root


def nbval(project) -> subprocess.CompletedProcess:
    (project / "pytest.ini").write_text("[pytest]\n")
    return subprocess.run(
        [
            str(BIN / "python"),
            "-m",
            "pytest",
            "-p",
            "no:cacheprovider",
            "-q",
            "--nbval-lax",
            "--nbval-current-env",
            f"book/{BROKEN}.ipynb",
        ],
        cwd=project,
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.fixture(scope="module")
def broken(tmp_path_factory):
    return small_book(tmp_path_factory.mktemp("gate"), raises=True)


@pytest.fixture(scope="module")
def passing(tmp_path_factory):
    return small_book(tmp_path_factory.mktemp("control"), raises=False)


def test_strict_build_fails_on_a_raising_notebook(broken, passing):
    result = jupyter_book(broken)
    out = result.stdout + result.stderr
    assert result.returncode != 0, "the strict build passed although a notebook raised"
    assert BROKEN in out and "Executing notebook failed" in out
    control = jupyter_book(passing)
    assert control.returncode == 0, control.stdout[-3000:] + control.stderr[-2000:]


def test_nbval_fails_on_a_raising_notebook(broken, passing):
    result = nbval(broken)
    assert result.returncode == 1, result.stdout[-3000:]
    assert "the gate must catch this" in result.stdout
    assert "1 failed" in result.stdout
    control = nbval(passing)
    assert control.returncode == 0 and "1 passed" in control.stdout, control.stdout[-3000:]
