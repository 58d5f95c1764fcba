"""Time `make pdf` cold and with the execution cache, and `make kit`; count pages and bytes.

Run by hand from the project root with the project's environment (after `make venv`):

    .venv/bin/python benchmarks/print_times.py

The project's tracked files are copied to a temporary folder that shares the project's
.venv, so the real _build is left alone. The first `make pdf` finds no execution cache and
runs every notebook; a second finds the stamp of its sources and does nothing; a third, with
the stamp removed, finds every notebook cached and only reads and typesets the three
editions. Prints the wall times side by side, the page count of each PDF and the kit's size.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def make(project: Path, target: str) -> float:
    start = time.perf_counter()
    result = subprocess.run(["make", target], cwd=project, capture_output=True, text=True)
    elapsed = time.perf_counter() - start
    if result.returncode != 0:
        sys.exit(f"make {target} failed:\n" + result.stdout[-4000:] + result.stderr[-2000:])
    return elapsed


def pages(pdf: Path) -> int:
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True)
    return int(re.search(r"^Pages:\s+(\d+)", info.stdout, re.M).group(1))


def main() -> None:
    tracked = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    with tempfile.TemporaryDirectory() as tmp:
        project = Path(tmp) / "book-copy"
        for name in tracked:
            (project / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, project / name)
        (project / ".venv").symlink_to(ROOT / ".venv")
        cold = make(project, "pdf")
        unchanged = make(project, "pdf")  # the stamp matches: nothing to build
        (project / "_build" / "pdf" / ".source-hash").unlink()
        warm = make(project, "pdf")
        kit = make(project, "kit")
        pdfs = sorted((project / "_build" / "pdf").glob("*.pdf"))
        counts = {pdf.name: (pages(pdf), pdf.stat().st_size) for pdf in pdfs}
        zipped = next((project / "_build" / "kit").glob("*.zip"))
        kit_size = zipped.stat().st_size
    print(f"{'step':<44}{'seconds':>10}")
    print(f"{'make pdf, cold (executes every notebook)':<44}{cold:>10.1f}")
    print(f"{'make pdf, execution cache warm':<44}{warm:>10.1f}")
    print(f"{'make pdf, nothing changed (stamp matches)':<44}{unchanged:>10.1f}")
    print(f"{'make kit':<44}{kit:>10.1f}")
    print()
    print(f"{'file':<44}{'pages':>10}{'MB':>10}")
    for name, (count, size) in counts.items():
        print(f"{name:<44}{count:>10}{size / 1e6:>10.2f}")
    print(f"{zipped.name:<44}{'':>10}{kit_size / 1e6:>10.2f}")


if __name__ == "__main__":
    main()
