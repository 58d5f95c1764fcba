"""Shared fixtures: where the project is, and a strict build of the site made once per run."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
BOOK = ROOT / "book"
# The strict flags of `make book`: warnings are errors, nitpicky references, every page re-read.
STRICT = ["--builder", "html", "--all", "-W", "-n", "--keep-going"]


def jupyter_book(project: Path, *extra: str, timeout: float = 1500) -> subprocess.CompletedProcess:
    """Run `jupyter-book build` on a project folder and return the finished process."""
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    return subprocess.run(
        [str(BIN / "jupyter-book"), "build", str(project), *STRICT, *extra],
        cwd=project,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


@pytest.fixture(scope="session")
def built_site() -> Path:
    """The project's site built strictly into _build/html (as `make book` does)."""
    result = jupyter_book(ROOT)
    if result.returncode != 0:
        pytest.fail(
            "strict site build failed:\n" + result.stdout[-6000:] + "\n" + result.stderr[-4000:]
        )
    html = ROOT / "_build" / "html"
    assert (html / "index.html").is_file()
    return html


@pytest.fixture
def generate_calls(monkeypatch) -> list:
    """Counts code generations of System models: one entry per call of numerics.generate."""
    import lagrange_lib.numerics as numerics

    calls = []
    original = numerics.generate

    def counting(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr("lagrange_lib.system.generate", counting)
    return calls
