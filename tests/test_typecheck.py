"""The library's public API is typed (a py.typed marker) and mypy is clean on it."""

from __future__ import annotations

import subprocess

from conftest import BIN, ROOT


def test_the_library_ships_its_types():
    assert (ROOT / "lagrange_lib" / "py.typed").is_file()


def test_mypy_is_clean_on_the_library():
    result = subprocess.run(
        [str(BIN / "mypy"), "--no-incremental"],  # files and options: [tool.mypy]
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-2000:]
