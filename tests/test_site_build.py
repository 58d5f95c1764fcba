"""The site builds strictly, and every page of the table of contents is rendered."""

from __future__ import annotations

import re

import pytest

from test_book_structure import toc_files

pytestmark = pytest.mark.slow


def test_strict_build_renders_every_toc_page(built_site):
    for entry in toc_files():
        page = built_site / (entry + ".html")
        assert page.is_file(), f"{entry} was not rendered"


def test_pages_carry_executed_outputs(built_site):
    html = (built_site / "book" / "coordinates.html").read_text()
    # The figures were drawn during the build, and the printed checks are there.
    assert len(re.findall(r'<img[^>]+src="[^"]+\.png"', html)) >= 2
    assert "largest error over 2000 configurations" in html


def test_sympy_output_is_latex_not_an_image(built_site):
    html = (built_site / "book" / "coordinates.html").read_text()
    outputs = re.findall(
        r'<div class="cell_output docutils container">(.*?)</div>\n</div>', html, re.S
    )
    assert outputs, "no cell outputs rendered"
    assert any("math notranslate" in o and r"\left[" in o for o in outputs), (
        "a sympy Matrix should render as MathJax LaTeX"
    )


def test_solutions_and_exercises_are_rendered(built_site):
    html = (built_site / "book" / "coordinates.html").read_text()
    assert 'class="admonition exercise' in html or "exercise" in html
    assert "dropdown" in html


def exercise_numbers(soup) -> list[tuple[str, str]]:
    """(label, number) of every exercise box of a page, in page order."""
    found = []
    for box in soup.select("div.exercise"):
        caption = box.select_one(".admonition-title .caption-number")
        assert caption is not None, f"exercise {box.get('id')} has no number"
        found.append((box.get("id"), caption.get_text().strip().removeprefix("Exercise ")))
    return found


def test_exercise_numbers_agree_in_boxes_headings_and_references(built_site):
    """One numbering to assign from, the same in boxes, headings and references.

    c.k on the chapter's numbered pages (c its chapter's number, k counted on through the pages
    nested under that chapter, in the order of the table of contents), 1, 2, ... on every other
    page; a heading "Exercise k: ..." names the next box's number, and every reference to an
    exercise (its solution's title, links from other pages) shows that number.
    """
    from bs4 import BeautifulSoup

    numbers, pages, headings = {}, {}, 0
    counted: dict[str, int] = {}  # exercises numbered so far in each numbered chapter
    for entry in toc_files():
        soup = BeautifulSoup((built_site / f"{entry}.html").read_text(), "html.parser")
        boxes = exercise_numbers(soup)
        if not boxes:
            continue
        pages[entry] = soup
        prefixes = {number.rpartition(".")[0] for _, number in boxes}
        assert len(prefixes) == 1, f"{entry}: exercises of several chapters: {boxes}"
        (prefix,) = prefixes
        start = counted.get(prefix, 0) if prefix else 0
        expected = [
            f"{prefix}.{k}" if prefix else str(k) for k in range(start + 1, start + len(boxes) + 1)
        ]
        assert [n for _, n in boxes] == expected, f"{entry}: exercises numbered {boxes}"
        if prefix:
            counted[prefix] = start + len(boxes)
            number = soup.select_one("h1 .section-number")
            assert number is not None and number.get_text().strip().startswith(f"{prefix}."), (
                f"{entry}: exercises {prefix}.k on a page numbered {number}"
            )
        numbers.update(dict(boxes))
        for heading in soup.select("h2, h3"):
            match = re.match(r"Exercise (\d[\d.]*):", heading.get_text().strip())
            if match:
                headings += 1
                box = heading.find_next("div", class_="exercise")
                assert numbers[box.get("id")] == match.group(1), (
                    f"{entry}: heading {heading.get_text().strip()!r} above exercise "
                    f"{numbers[box.get('id')]}"
                )
    references = 0
    for entry, soup in pages.items():
        for link in soup.select("a.reference.internal"):
            label = link.get("href", "").rpartition("#")[2]
            match = re.search(r"Exercise (\d[\d.]*)", link.get_text())
            if label in numbers and match:
                references += 1
                assert match.group(1) == numbers[label], (
                    f"{entry}: a reference to {label} says {link.get_text().strip()!r}"
                )
    print(
        f"\n{len(numbers)} exercises on {len(pages)} pages, {headings} numbered headings, "
        f"{references} references checked"
    )
    assert len(numbers) >= 50 and headings >= 10 and references >= 50
