"""ruff is configured in pyproject.toml, and the code and the notebooks are clean."""

from __future__ import annotations

import subprocess

from conftest import BIN, ROOT


def test_ruff_is_clean():
    result = subprocess.run(
        [str(BIN / "ruff"), "check", "--no-cache", "."], cwd=ROOT, capture_output=True, text=True
    )
    assert result.returncode == 0, result.stdout[-4000:]
