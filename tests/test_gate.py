"""The gate is real: a notebook that raises fails the strict build and fails nbval."""

from __future__ import annotations

import shutil
import subprocess

import nbformat
import pytest
import yaml

from conftest import BIN, ROOT, jupyter_book

pytestmark = pytest.mark.slow

BROKEN = "broken_gate_check"


@pytest.fixture(scope="module")
def broken_copy(tmp_path_factory, built_site):
    """A copy of the book with one extra notebook, listed in the toc, whose cell raises.

    The execution cache of the real build is copied too, so only the new notebook runs.
    """
    project = tmp_path_factory.mktemp("gate")
    for name in ("_config.yml", "_toc.yml", "book"):
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(
                src, project / name, ignore=shutil.ignore_patterns(".ipynb_checkpoints")
            )
        else:
            shutil.copy2(src, project / name)
    cache = ROOT / "_build" / ".jupyter_cache"
    if cache.is_dir():
        shutil.copytree(cache, project / "_build" / ".jupyter_cache")

    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    nb.cells = [
        nbformat.v4.new_markdown_cell("# A page that fails\n\nIts one computation raises."),
        nbformat.v4.new_code_cell(
            "import lagrange_lib\nraise RuntimeError('the gate must catch this')"
        ),
    ]
    nbformat.write(nb, project / "book" / f"{BROKEN}.ipynb")
    toc = yaml.safe_load((project / "_toc.yml").read_text())
    toc["parts"][0]["chapters"].append({"file": f"book/{BROKEN}"})
    (project / "_toc.yml").write_text(yaml.safe_dump(toc, sort_keys=False))
    return project


def test_strict_build_fails_on_a_raising_notebook(broken_copy):
    result = jupyter_book(broken_copy)
    out = result.stdout + result.stderr
    assert result.returncode != 0, "the strict build passed although a notebook raised"
    assert BROKEN in out and "Executing notebook failed" in out


def test_nbval_fails_on_a_raising_notebook(broken_copy):
    (broken_copy / "pytest.ini").write_text("[pytest]\n")
    result = subprocess.run(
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
        cwd=broken_copy,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 1, result.stdout[-3000:]
    assert "the gate must catch this" in result.stdout
    assert "1 failed" in result.stdout
