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


def test_student_edition_keeps_exercises_and_drops_solutions(built_site, student_site):
    pages_with_exercises, exercises, solutions = 0, 0, 0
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
        text = BeautifulSoup(student.read_text(), "html.parser").get_text(" ", strip=True)
        for div in full_solutions:
            for sentence in solution_sentences(div):
                assert sentence not in text, f"{entry}: solution text left: {sentence!r}"
    print(f"\n{pages_with_exercises} pages, {exercises} exercises, {solutions} solutions")
    assert pages_with_exercises >= 10 and exercises >= 20
