"""ruff, configured in pyproject.toml: the code and notebooks lint clean, the code is formatted."""

from __future__ import annotations

import subprocess

from conftest import BIN, ROOT


def ruff(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(BIN / "ruff"), *args, "--no-cache", "."], cwd=ROOT, capture_output=True, text=True
    )


def test_ruff_is_clean():
    result = ruff("check")
    assert result.returncode == 0, result.stdout[-4000:]


def test_the_python_files_are_formatted():
    result = ruff("format", "--check")
    assert result.returncode == 0, (
        "run `make format` (ruff format):\n" + result.stdout[-3000:] + result.stderr[-1000:]
    )
