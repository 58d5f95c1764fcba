"""Time a clean build of the site against a second build with nothing changed.

Run by hand from the project root with the project's environment:

    .venv/bin/python benchmarks/build_times.py

The project (book, configuration, library) is copied to a temporary folder, so the
real _build is left alone. The first build executes every notebook; the second finds
each one in the execution cache and only re-renders. Both use the strict flags of
`make book`. Prints the two wall times side by side and their ratio.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
JUPYTER_BOOK = Path(sys.executable).parent / "jupyter-book"
FLAGS = ["--builder", "html", "--all", "-W", "-n", "--keep-going"]


def build(project: Path) -> float:
    start = time.perf_counter()
    result = subprocess.run(
        [str(JUPYTER_BOOK), "build", str(project), *FLAGS],
        cwd=project,
        capture_output=True,
        text=True,
    )
    elapsed = time.perf_counter() - start
    if result.returncode != 0:
        sys.exit("build failed:\n" + result.stdout[-4000:] + result.stderr[-2000:])
    return elapsed


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        project = Path(tmp) / "book-copy"
        project.mkdir()
        for name in ("_config.yml", "_toc.yml"):
            shutil.copy2(ROOT / name, project / name)
        shutil.copytree(ROOT / "book", project / "book")
        notebooks = len(list((project / "book").rglob("*.ipynb")))
        clean = build(project)
        cached = build(project)
    print(f"{'build':<28}{'seconds':>10}")
    print(f"{'clean (executes ' + str(notebooks) + ' notebooks)':<28}{clean:>10.1f}")
    print(f"{'second, nothing changed':<28}{cached:>10.1f}")
    print(f"{'ratio clean / second':<28}{clean / cached:>10.1f}")


if __name__ == "__main__":
    main()
