"""The page layout in a real browser, at a desktop and at a phone width: equations and set-up.

Every page of the table of contents is opened at 1280×800 and at 390×844 (light mode), with
every folded solution opened, so that what a reader can unfold is measured too (the walks of
tests/site_walk.py).

- A display equation (MathJax's ``mjx-container[display="true"]``, in the text or in a cell's
  sympy output) must fit its box. At the phone width one that cannot fit may scroll, but then it
  carries the visible scroll cue of book/_static/custom.css (a fading shadow at the clipped
  edge), not only a scrollbar; on the desktop none may be wider than its box at all.
- The first thing a reader sees after a page's title is prose, not a code cell.
- A figure's smallest text is at least 9 CSS px at the desktop width.

The key pages are saved at both sizes, in light and dark mode, in _build/screenshots/ for a
person to look at.
"""

from __future__ import annotations

import re

import pytest
from site_walk import SCREENSHOTS, SHOTS, on, walk_group

from lagrange_lib.plotting import DPI_KEY, TEXT_KEY

from test_book_structure import toc_files

pytestmark = pytest.mark.slow

#: Sub-pixel rounding of the layout engine.
SLACK = 1.0


def text_size(image: dict) -> float | None:
    """The smallest text of a figure on the page, in CSS px; None when the PNG has no record.

    The figure writes, into its PNG's text chunks (lagrange_lib.plotting.text_metadata), the
    smallest font size in points among its visible texts and the dpi it was saved at: in the
    image that text is pt * dpi / 72 pixels tall, and the page scales the image by its
    displayed width over its natural width. The font size comes from the figure at the moment
    it is saved (so a figure's own fontsize= or rcParams count, whatever set them), the scale
    from the browser's layout; the dpi is checked against the PNG's pHYs chunk, which
    matplotlib writes from the same dpi. Nothing here is a table of figures.
    """
    info = image["info"]
    if TEXT_KEY not in info or DPI_KEY not in info:
        return None
    dpi = float(info[DPI_KEY])
    assert image["dpi"] is None or abs(image["dpi"] - dpi) < 0.5, image
    return float(info[TEXT_KEY]) * dpi / 72 * image["shown"] / image["size"][0]


def too_wide(equations: list[dict]) -> list[dict]:
    """The equations whose content is wider than their box, or that stick out of the column."""
    return [
        e
        for e in equations
        if e["content"] > e["box"] + SLACK
        or e["right"] > e["blockRight"] + SLACK
        or e["right"] > e["columnRight"] + SLACK
    ]


def describe(entry: str, e: dict) -> str:
    where = "sympy output" if e["output"] else f"equation {e['label'] or e['id'] or '(unlabelled)'}"
    cue = ", with scroll cue" if e["cue"] else ""
    return f"{entry}: {where}: {e['content']} px in a {e['box']} px box{cue}: {e['text']!r}"


def chapter_pages(walk: dict) -> dict:
    """The walk's records of the pages of the table of contents."""
    return {entry: walk[entry] for entry in toc_files()}


def wide_equations(walk: dict) -> tuple[int, dict[str, list[dict]]]:
    """How many display equations the pages have, and those too wide, by page."""
    pages = chapter_pages(walk)
    counted = sum(len(record["equations"]) for record in pages.values())
    found = {entry: too_wide(record["equations"]) for entry, record in pages.items()}
    wide = [describe(entry, e) for entry, es in found.items() for e in es]
    print(f"\n{counted} display equations, {len(wide)} wider than their box")
    print("\n".join(wide))
    return counted, found


@walk_group("desktop")
def test_desktop_equations_fit_their_column(site_walk):
    counted, found = wide_equations(site_walk("desktop"))
    assert counted > 100, "too few display equations measured: is MathJax running?"
    wide = [describe(entry, e) for entry, es in found.items() for e in es]
    assert not wide, "display equations wider than their box at 1280 px:\n" + "\n".join(wide)


@walk_group("phone")
def test_phone_equations_fit_or_show_that_they_scroll(site_walk):
    counted, found = wide_equations(site_walk("phone"))
    assert counted > 100, "too few display equations measured: is MathJax running?"
    problems = [
        describe(entry, e)
        for entry, es in found.items()
        for e in es
        if not e["cue"] or e["right"] > e["columnRight"] + SLACK
    ]
    assert not problems, "display equations cut at 390 px with no scroll cue:\n" + "\n".join(
        problems
    )


@pytest.mark.parametrize("size", [on("desktop"), on("phone")])
def test_screenshots_of_the_key_pages(site_walk, size):
    """The key pages in light and dark mode, in _build/screenshots/{desktop,phone}/."""
    site_walk(size)
    for entry in SHOTS:
        for mode in ("light", "dark"):
            shot = SCREENSHOTS / size / f"{entry.replace('/', '_')}-{mode}.png"
            assert shot.stat().st_size > 10_000, shot


IMPORT = re.compile(r"^\s*(import|from)\s+\w", re.MULTILINE)


@pytest.mark.parametrize("size", [on("desktop"), on("phone")])
def test_every_page_opens_with_prose_not_code(site_walk, size):
    """Text comes first after the title, and the set-up cell's imports are folded away."""
    pages = chapter_pages(site_walk(size))
    openings = {entry: record["opening"] for entry, record in pages.items()}
    wrong = [
        f"{entry}: first after the title: {first['kind']}: {first.get('text', '')!r}"
        for entry, first in openings.items()
        if first["kind"] not in ("prose", "heading")
    ]
    wrong += [
        f"{entry}: the set-up cell's code is shown: {first['code'][:80]!r}"
        for entry, first in openings.items()
        if first.get("setupShown") and IMPORT.search(first["code"])
    ]
    assert not wrong, "pages that open with something other than text:\n" + "\n".join(wrong)


#: The smallest readable text of a figure on the page, in CSS px.
SMALLEST_TEXT = 9.0


@walk_group("desktop")
def test_figure_text_is_readable_at_desktop_width(site_walk):
    """At 1280 px, every content image's smallest text is at least 9 CSS px (see text_size)."""
    pages = chapter_pages(site_walk("desktop"))
    images = {entry: record["images"] for entry, record in pages.items()}
    counted = sum(len(found) for found in images.values())
    assert counted > 40, f"only {counted} content images found"
    small, unknown, sizes = [], [], []
    for entry, found in images.items():
        for image in found:
            if image["shown"] == 0:
                unknown.append(f"{entry}: {image['src'][:60]} is not shown")
                continue
            size = text_size(image)
            what = "animation frame" if image["animation"] else image["src"].split("/")[-1]
            if size is not None:
                sizes.append((size, f"{entry}: {what[:16]}"))
            if size is None:
                unknown.append(f"{entry}: {what}: its PNG does not record its text size")
            elif size < SMALLEST_TEXT:
                small.append(
                    f"{entry}: {what}: smallest text {size:.1f} px "
                    f"({image['info'][TEXT_KEY]} pt at {image['info'][DPI_KEY]} dpi, "
                    f"{image['size'][0]} px shown at {image['shown']:.0f} px)"
                )
    print(f"\n{counted} content images; {len(small)} with text under {SMALLEST_TEXT} px")
    print("the smallest:", "; ".join(f"{where} {size:.1f} px" for size, where in sorted(sizes)[:8]))
    print("\n".join(small + unknown))
    assert not small + unknown, "figures whose text is too small to read:\n" + "\n".join(
        small + unknown
    )
