"""The take-home kit: every student notebook, no solution, and it runs from its own README.

`make kit` runs after the site builds; the kit is unpacked into an empty folder, installed by
its README's command into a fresh environment (the packages from the registry, lagrange_lib
from the wheel in the kit), and nbval runs every notebook in it. The student site's .ipynb
downloads are the same notebooks without solutions.
"""

from __future__ import annotations

import json
import re
import subprocess
import time
import zipfile
from pathlib import Path

import pytest

from conftest import BIN, ROOT, editions_module
from test_book_structure import toc_files
from test_print_editions import NAME, blocks, html_pages, soup

pytestmark = pytest.mark.slow
editions = editions_module()


def solution_code(site: Path) -> set[str]:
    """The code of every solution on the full site (what sphinx-exercise calls a solution)."""
    found = set()
    for _, page in html_pages(site):
        for div in blocks(page, "solution"):
            for pre in div.select("div.cell_input pre"):
                code = pre.get_text().strip()
                if code:
                    found.add(code)
    return found


def test_kit_holds_every_student_notebook_and_no_solution(built_site, kit):
    code = solution_code(built_site)
    assert len(code) >= 10, "the full site shows too few solution cells to compare against"
    with zipfile.ZipFile(kit) as archive:
        names = archive.namelist()
        top = f"{NAME}-notebooks/"
        assert {f"{top}README.md", f"{top}requirements.txt"} <= set(names)
        assert any(
            re.fullmatch(re.escape(top) + r"lagrange_lib-[\d.]+-py3-none-any\.whl", n)
            for n in names
        )
        notebooks = sorted(n for n in names if n.endswith(".ipynb"))
        expected = [f"{top}notebooks/{path}" for path in editions.toc_notebooks()]
        assert notebooks == sorted(expected)
        for name in notebooks:
            cells = json.loads(archive.read(name))["cells"]
            sources = ["".join(c["source"]) for c in cells]
            assert not any("{solution" in s for s in sources), f"{name}: a solution directive"
            leaked = [s for s in sources if s.strip() and s.strip() in code]
            assert not leaked, f"{name}: solution code {leaked[0][:80]!r}"
            assert all(not c.get("outputs") for c in cells if c["cell_type"] == "code"), name


def test_kit_runs_from_its_own_readme_in_a_fresh_environment(kit, tmp_path):
    """Unpacked in an empty folder and installed by its README; nbval runs every notebook."""
    start = time.perf_counter()
    with zipfile.ZipFile(kit) as archive:
        archive.extractall(tmp_path)
    folder = tmp_path / f"{NAME}-notebooks"
    readme = (folder / "README.md").read_text()
    commands = re.search(r"```sh\n(.*?)```", readme, re.S).group(1).strip().splitlines()
    assert len(commands) == 2 and "venv" in commands[0] and "jupyter lab" in commands[1]
    install = subprocess.run(
        ["bash", "-c", commands[0]], cwd=folder, capture_output=True, text=True, timeout=1200
    )
    assert install.returncode == 0, install.stdout[-3000:] + install.stderr[-3000:]
    python = folder / ".venv" / "bin" / "python"
    where = subprocess.run(
        [str(python), "-c", "import lagrange_lib; print(lagrange_lib.__file__)"],
        cwd=tmp_path, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert str(folder / ".venv") in where.stdout, "lagrange_lib must come from the kit's wheel"
    assert (folder / ".venv" / "bin" / "jupyter-lab").is_file()
    installed = time.perf_counter() - start
    # The test runner, at the project's pinned versions, beside the kit's own packages.
    pins = {
        name: re.search(rf"^{name}==(\S+)", (ROOT / "requirements.lock").read_text(), re.M)[1]
        for name in ("pytest", "nbval")
    }
    subprocess.run(
        [
            str(BIN / "uv"),
            "pip",
            "install",
            "--quiet",
            "--python",
            str(python),
            *(f"{n}=={v}" for n, v in pins.items()),
        ],
        check=True,
    )
    # nbval over every notebook, in two halves side by side (the machine has two cores).
    notebooks = sorted(str(p.relative_to(folder)) for p in folder.glob("notebooks/**/*.ipynb"))
    halves, processes = [notebooks[0::2], notebooks[1::2]], []
    for k, half in enumerate(halves):
        command = [str(python), "-m", "pytest", "--nbval-lax", "-p", "no:cacheprovider", "-q"]
        command += [f"--junitxml={tmp_path / f'nbval-{k}.xml'}", *half]
        processes.append(subprocess.Popen(command, cwd=folder, stdout=subprocess.PIPE, text=True))
    outputs = [run.communicate(timeout=1800)[0] for run in processes]
    for run, output in zip(processes, outputs, strict=True):
        assert run.returncode == 0, output[-6000:]
    ran = set()
    for k in range(2):
        ran |= set(re.findall(r'classname="([^"]+)"', (tmp_path / f"nbval-{k}.xml").read_text()))
    expected = {f"notebooks/{path}".replace("/", ".") for path in editions.toc_notebooks()}
    assert expected <= ran, sorted(expected - ran)
    assert len(notebooks) == len(expected)
    print(
        f"\nkit: unpacked and installed in {installed:.0f} s; nbval ran its {len(expected)} "
        f"notebooks in {time.perf_counter() - start - installed:.0f} s"
    )


def test_student_site_notebook_downloads_have_no_solutions(built_site, student_site):
    code = solution_code(built_site)
    checked = 0
    for entry in toc_files():
        source = ROOT / f"{entry}.ipynb"
        if not source.is_file():
            continue
        page = soup(student_site / f"{entry}.html")
        link = page.find("a", href=re.compile(r"_sources/.*\.ipynb$"))
        assert link, f"{entry}: no .ipynb download on the student site"
        download = (student_site / entry).parent / link["href"]
        cells = json.loads(download.read_text())["cells"]
        sources = ["".join(c["source"]) for c in cells]
        assert not any("{solution" in s for s in sources), f"{entry}: a solution directive"
        assert not [s for s in sources if s.strip() and s.strip() in code], entry
        full = json.loads((built_site / "_sources" / f"{entry}.ipynb").read_text())
        if any("{solution" in "".join(c["source"]) for c in full["cells"]):
            checked += 1
    assert checked >= 10
