"""The student edition has every exercise and no solution; the full edition has both."""

from __future__ import annotations

import pytest
from bs4 import BeautifulSoup

from test_book_structure import toc_files

pytestmark = pytest.mark.slow


def blocks(page, kind):
    soup = BeautifulSoup(page.read_text(), "html.parser")
    return [div for div in soup.find_all("div") if kind in (div.get("class") or [])]


def solution_sentences(div):
    """Distinctive pieces of a solution's text (long enough not to occur by chance)."""
    text = " ".join(p.get_text(" ", strip=True) for p in div.find_all("p"))
    words = text.split()
    return [" ".join(words[i : i + 8]) for i in range(0, max(len(words) - 8, 0), 25)]


def solution_code(div):
    """The code lines and the outputs of a solution's cells (those long enough to be its own)."""
    pieces = []
    for cell in div.select(".cell_input"):
        pieces += [line.strip() for line in cell.get_text().splitlines() if len(line.strip()) > 30]
    for output in div.select(".cell_output"):
        strings = output.find_all(string=True)
        text = " ".join(
            " ".join(x for x in strings if x.parent.name not in ("script", "style")).split()
        )
        if len(text) > 12:
            pieces.append(text[:80])
    return pieces


def test_student_edition_keeps_exercises_and_drops_solutions(built_site, student_site):
    pages_with_exercises, exercises, solutions, code = 0, 0, 0, 0
    for entry in toc_files():
        full, student = built_site / f"{entry}.html", student_site / f"{entry}.html"
        full_exercises, full_solutions = blocks(full, "exercise"), blocks(full, "solution")
        if not full_exercises:
            continue
        pages_with_exercises += 1
        exercises += len(full_exercises)
        solutions += len(full_solutions)
        assert full_solutions, f"{entry}: the full edition shows no solution"
        assert len(blocks(student, "exercise")) == len(full_exercises), entry
        assert not blocks(student, "solution"), f"{entry}: a solution is in the student edition"
        soup = BeautifulSoup(student.read_text(), "html.parser")
        text = soup.get_text(" ", strip=True)
        lines = {line.strip() for line in soup.get_text().splitlines()}
        flat = " ".join(text.split())
        for div in full_solutions:
            for sentence in solution_sentences(div):
                assert sentence not in text, f"{entry}: solution text left: {sentence!r}"
            for piece in solution_code(div):
                code += 1
                assert piece not in lines and piece not in flat, (
                    f"{entry}: a solution's code or output is left: {piece!r}"
                )
    print(
        f"\n{pages_with_exercises} pages, {exercises} exercises, {solutions} solutions, "
        f"{code} lines of solution code and output checked"
    )
    assert code >= 200
    assert pages_with_exercises >= 10 and exercises >= 20
