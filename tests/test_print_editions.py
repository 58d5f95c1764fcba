"""The print and take-home editions: three PDFs, the kit of notebooks, and their downloads.

`make pdf` and `make kit` run once, after the site builds (so that the PDFs reuse the
execution cache); the PDFs are read back with pdftotext and a few pages of each are rendered
with pdftoppm into _build/screenshots/pdf/ for a person to look at. The kit is unpacked into
an empty folder, installed by its own README's commands, and nbval runs every notebook in it.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import time
import unicodedata
from pathlib import Path

import pytest
from bs4 import BeautifulSoup

from conftest import ROOT, editions_module, make
from test_book_structure import toc_files

pytestmark = pytest.mark.slow

PDF = ROOT / "_build" / "pdf"
SHOTS = ROOT / "_build" / "screenshots" / "pdf"
NAME = "lagrangian-formalism"
EDITIONS = {"full": f"{NAME}.pdf", "student": f"{NAME}-student.pdf", "key": f"{NAME}-solutions.pdf"}
PRINT = ROOT / "_build" / "print"
LATEX_LOGS = {
    "full": PRINT / "book" / "_build" / "latex" / f"{NAME}.log",
    "student": PRINT / "student" / "_build" / "latex" / f"{NAME}-student.log",
    "key": PRINT / "solutions" / "_build" / "latex" / f"{NAME}-solutions.log",
}
KIT = ROOT / "_build" / "kit" / f"{NAME}-notebooks.zip"


editions = editions_module()


def timed_make(target: str, lock: str) -> float:
    start = time.perf_counter()
    result = make(target, lock)
    assert result.returncode == 0, (
        f"make {target}:\n{result.stdout[-5000:]}\n{result.stderr[-3000:]}"
    )
    return time.perf_counter() - start


@pytest.fixture(scope="module")
def pdfs(built_site, student_site) -> dict[str, Path]:
    """`make pdf` after both sites, so that it reuses the cache and places the downloads."""
    seconds = timed_make("pdf", "pdf")
    print(f"\nmake pdf (three PDFs, execution cache warm): {seconds:.0f} s")
    return {edition: PDF / name for edition, name in EDITIONS.items()}


# --- reading PDFs and pages -----------------------------------------------------------


def pdftotext(pdf: Path, first: int | None = None, last: int | None = None) -> str:
    pages = [*(["-f", str(first)] if first else []), *(["-l", str(last)] if last else [])]
    out = subprocess.run(
        ["pdftotext", "-enc", "UTF-8", *pages, str(pdf), "-"],
        capture_output=True,
        text=True,
        check=True,
    )
    return out.stdout


def page_count(pdf: Path) -> int:
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True)
    return int(re.search(r"^Pages:\s+(\d+)", info.stdout, re.M).group(1))


def words(text: str) -> list[str]:
    """Lower-case words of a text; ligatures undone and words hyphenated at a line end joined."""
    text = unicodedata.normalize("NFKC", text).replace("\u00ad", "")
    text = re.sub(r"(\w)-\n(\w)", r"\1\2", text)
    return re.findall(r"[a-z]+", text.lower())


def runs(sequence: list[str], n: int = 8) -> set[tuple[str, ...]]:
    """Every n consecutive words that read as prose (most of them words, not symbols)."""
    found = {tuple(sequence[i : i + n]) for i in range(len(sequence) - n + 1)}
    return {run for run in found if sum(len(w) >= 3 for w in run) >= n // 2 + 1}


def soup(page: Path) -> BeautifulSoup:
    return BeautifulSoup(page.read_text(), "html.parser")


def prose_segments(element) -> list[list[str]]:
    """The words of each paragraph of an element, cut at every formula (typeset differently)."""
    segments = []
    for p in element.find_all("p"):
        if p.find_parent(["pre", "div"], class_=["highlight", "cell_output", "output"]):
            continue
        text = p.get_text(" ", strip=True)
        for piece in re.split(r"\\\(.*?\\\)|\$.*?\$", text):
            found = words(piece)
            if found:
                segments.append(found)
    return segments


def prose_runs(element, n: int = 8) -> set[tuple[str, ...]]:
    found = set()
    for segment in prose_segments(element):
        found |= runs(segment, n)
    return found


def title_text(tag) -> str:
    return tag.get_text(" ", strip=True).replace("#", "").strip()


def html_pages(site: Path) -> list[tuple[str, BeautifulSoup]]:
    return [(entry, soup(site / f"{entry}.html")) for entry in toc_files()]


def blocks(page, kind: str):
    return [div for div in page.find_all("div") if kind in (div.get("class") or [])]


def block_title(div) -> str:
    return title_text(div.find(class_="admonition-title"))


def contains_title(text_words: list[str], title: str) -> bool:
    """Every formula-free piece of a title is a run of words in the text."""
    joined = " " + " ".join(text_words) + " "
    pieces = [words(p) for p in re.split(r"\\\(.*?\\\)|\$.*?\$", title)]
    return all(" " + " ".join(p) + " " in joined for p in pieces if p)


# --- the PDFs -------------------------------------------------------------------------------


def test_pdfs_typeset_without_latex_errors_or_missing_glyphs(pdfs):
    for edition, pdf in pdfs.items():
        assert pdf.is_file() and pdf.read_bytes()[:5] == b"%PDF-", f"{edition}: no PDF"
        log = LATEX_LOGS[edition].read_text(errors="replace")
        errors = [line for line in log.splitlines() if line.startswith("! ")]
        assert not errors, f"{edition}: LaTeX errors {errors[:5]}"
        # XeLaTeX drops a character its font lacks (φ, ∂, ≤ ...) with only this line.
        missing = sorted(set(re.findall(r"Missing character: There is no (.) ", log)))
        assert not missing, f"{edition}: characters without a glyph: {missing}"
        # TeX breaks its log at 79 characters: a long warning is read with its lines joined.
        joined = re.sub(r"(?m)^(.{79})\n", r"\1", log)
        undefined = re.findall(r"Reference `([^']+)' on page \d+ undefined", joined)
        assert not undefined, f"{edition}: undefined references {sorted(set(undefined))[:8]}"
    counts = {edition: page_count(pdf) for edition, pdf in pdfs.items()}
    print("\npages:", counts)
    assert counts["full"] > counts["student"] > counts["key"] > 5


def test_the_book_has_every_title_exercise_solution_and_equation(built_site, pdfs):
    text = pdftotext(pdfs["full"])
    text_words = words(text)
    missing, exercises, solutions, equations = [], 0, 0, 0
    for entry, page in html_pages(built_site):
        for heading in page.select("section h1, section h2"):
            if not contains_title(text_words, title_text(heading)):
                missing.append(f"{entry}: heading {title_text(heading)!r}")
        for div in blocks(page, "exercise"):
            exercises += 1
            if not contains_title(text_words, block_title(div)):
                missing.append(f"{entry}: {block_title(div)!r}")
        for div in blocks(page, "solution"):
            solutions += 1
            if not contains_title(text_words, block_title(div)):
                missing.append(f"{entry}: {block_title(div)!r}")
        equations += len(page.select("span.eqno"))
    assert not missing, f"{len(missing)} titles not in the PDF: {missing[:10]}"
    # LaTeX numbers equations per chapter: (3.12) at the right margin of its line.
    numbered = set(re.findall(r"^\((\d+\.\d+)\)$", text, re.M))
    print(f"\nfull PDF: {exercises} exercises, {solutions} solutions, {len(numbered)} equations")
    assert exercises >= 20 and solutions >= 20
    assert len(numbered) >= equations > 50, (len(numbered), equations)


def book_prose(site: Path) -> dict[str, set]:
    """Eight-word runs of the full site's prose: in solutions, in exercises, and elsewhere.

    A run that the book also prints outside every solution (a sentence a solution shares
    with the text) is no sign of a leak, so the checks below leave those out.
    """
    found = {"solution": set(), "exercise": set(), "other": set()}
    for _, page in html_pages(site):
        article = page.find("main") or page
        for kind in ("solution", "exercise"):
            for div in blocks(article, kind):
                found[kind] |= prose_runs(div)
                div.decompose()
        found["other"] |= prose_runs(article)
    return found


def test_student_pdf_has_every_exercise_and_no_solution(built_site, pdfs):
    text = pdftotext(pdfs["student"])
    text_words = words(text)
    prose = book_prose(built_site)
    exercises = 0
    for entry, page in html_pages(built_site):
        for div in blocks(page, "exercise"):
            exercises += 1
            assert contains_title(text_words, block_title(div)), f"{entry}: {block_title(div)}"
    own = prose["solution"] - prose["other"] - prose["exercise"]
    left = own & runs(text_words)
    assert not left, f"{len(left)} runs of solution text in the student PDF: {min(left)}"
    assert "Solution to" not in text
    assert exercises >= 20 and len(own) > 1000


def without_headings(text: str, site: Path) -> str:
    """The text without its headings, contents lines and running heads (lines that are a title)."""
    titles = {tuple(words(t)) for t in yaml_captions()}
    for _, page in html_pages(site):
        titles |= {tuple(words(title_text(h))) for h in page.select("h1, h2, h3, h4, title")}
        titles |= {tuple(words(title_text(t))) for t in page.select("p.caption, .caption-text")}
    kept = []
    for line in text.splitlines():
        bare = re.sub(r"(\s*\.)+\s*\d*\s*$", "", line)  # a contents line's dot leaders
        found = tuple(words(bare))
        if (
            found
            and found not in titles
            and not any(
                found == title[: len(found)] or found == title[-len(found) :] for title in titles
            )
        ):
            kept.append(line)
    return "\n".join(kept)


def yaml_captions() -> list[str]:
    import yaml

    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    return [part["caption"] for part in toc.get("parts", [])] + [config["title"], "Contents"]


def test_answer_key_has_each_exercise_with_its_solution_and_nothing_else(built_site, pdfs):
    text = pdftotext(pdfs["key"])
    text_words = words(text)
    key_runs = runs(words(without_headings(text, built_site)))
    solutions = 0
    for entry, page in html_pages(built_site):
        for div in [*blocks(page, "exercise"), *blocks(page, "solution")]:
            assert contains_title(text_words, block_title(div)), f"{entry}: {block_title(div)}"
        for div in blocks(page, "solution"):
            solutions += 1
            own = prose_runs(div)
            if own:
                assert own & key_runs, f"{entry}: {block_title(div)} has none of its text"
    # The prose outside the exercises and solutions stays out.
    prose = book_prose(built_site)
    other = prose["other"] - prose["solution"] - prose["exercise"]
    left = other & key_runs
    assert not left, f"{len(left)} runs of the book's other text in the key: {min(left)}"
    assert solutions >= 20 and len(other) > 1000


#: The pages a person looks at: the title page and the first page that shows each of these.
LOOK_AT = {
    "full": ["Exercise 1.6.1", "Solution to Exercise", "AnimationDisplay(", "explorer.snapshot()"],
    "student": ["Exercise 1.6.1", "AnimationDisplay(", "explorer.snapshot()"],
    "key": ["Solution to Exercise", "AnimationDisplay("],
}


def first_page_with(pdf: Path, needle: str) -> int:
    for number in range(1, page_count(pdf) + 1):
        if needle in pdftotext(pdf, number, number):
            return number
    raise AssertionError(f"{pdf.name}: no page shows {needle!r}")


def test_a_few_pages_of_each_pdf_are_rendered_for_a_person(pdfs):
    if SHOTS.exists():
        shutil.rmtree(SHOTS)
    SHOTS.mkdir(parents=True)
    for edition, pdf in pdfs.items():
        chosen = {1} | {first_page_with(pdf, needle) for needle in LOOK_AT[edition]}
        for number in sorted(chosen):
            prefix = SHOTS / f"{edition}-p{number:03d}"
            page = ["-png", "-r", "70", "-f", str(number), "-l", str(number), "-singlefile"]
            subprocess.run(["pdftoppm", *page, str(pdf), str(prefix)], check=True)
            png = prefix.with_suffix(".png")
            assert png.is_file() and png.stat().st_size > 5000, f"{png.name} is blank"
    print(f"\nrendered: {sorted(p.name for p in SHOTS.glob('*.png'))}")


def download_links(site: Path) -> dict[str, Path]:
    page = site / "book" / "intro.html"
    found = {}
    for a in soup(page).find_all("a", href=True):
        if "downloads/" in a["href"]:
            found[Path(a["href"]).name] = (page.parent / a["href"]).resolve()
    return found


def test_landing_pages_offer_their_downloads(built_site, student_site, pdfs, kit):
    full, student = download_links(built_site), download_links(student_site)
    assert sorted(full) == sorted(editions.DOWNLOADS["full"])
    assert sorted(student) == sorted(editions.DOWNLOADS["student"]), (
        "the student site offers solutions"
    )
    for links in (full, student):
        for name, target in links.items():
            assert target.is_file(), f"{name}: the link does not resolve"
            assert target.read_bytes()[:4] in (b"%PDF", b"PK\x03\x04"), name
            source = PDF / name if name.endswith(".pdf") else KIT
            assert target.read_bytes() == source.read_bytes(), f"{name}: an old copy"
