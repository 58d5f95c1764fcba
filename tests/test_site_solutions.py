"""No solution shows on the site until its box is opened: at desktop and at phone size.

A solution's prose is inside its dropdown; so must be the code that computes it and that code's
output. On every page with solutions, with every box closed, nothing of a solution is visible:
no code cell stands right after a solution box (where an ungated solution leaves its cells), and
no line of the code or output that the box holds, once opened, is visible while it is closed.
"""

from __future__ import annotations

import pytest
from browser import browser, serve

from test_book_structure import toc_files

pytestmark = pytest.mark.slow

SIZES = {"desktop": (1280, 800), "phone": (390, 844)}

# For each solution box: is the element after it a code cell with something visible, and the
# visible text of every code cell and output inside it (shown only when it is open).
PROBE = """() => Array.from(document.querySelectorAll('div.solution')).map((box) => {
  const next = box.nextElementSibling;
  const visible = (el) => !!el && el.getClientRects().length > 0 &&
      getComputedStyle(el).visibility !== 'hidden';
  return {
    label: (box.querySelector('.admonition-title') || box).textContent.trim().slice(0, 60),
    codeAfter: !!next && next.matches('div.cell') && visible(next),
    inner: Array.from(box.querySelectorAll('.cell_input, .cell_output')).map(
        (el) => ({visible: visible(el), text: el.textContent.trim()})),
  };
})"""


@pytest.fixture(scope="module")
def site(built_site):
    with serve(built_site) as base, browser() as b:
        yield base, b, built_site


def pages_with_solutions(html) -> list[str]:
    return [
        e + ".html" for e in toc_files() if 'class="solution' in (html / f"{e}.html").read_text()
    ]


@pytest.mark.parametrize("size", SIZES)
def test_no_solution_code_or_output_outside_its_closed_box(site, size):
    base, b, html = site
    width, height = SIZES[size]
    leaks, boxes, with_code = [], 0, 0
    for path in pages_with_solutions(html):
        page = b.new_page(viewport={"width": width, "height": height})
        page.goto(f"{base}/{path}", wait_until="load")
        for box in page.evaluate(PROBE):
            boxes += 1
            if box["codeAfter"]:
                leaks.append(f"{path}: a code cell stands below the closed {box['label']!r}")
            shown = [cell["text"][:60] for cell in box["inner"] if cell["visible"]]
            if shown:
                leaks.append(f"{path}: {box['label']!r} shows {shown} while closed")
            with_code += bool(box["inner"])
        page.close()
    print(f"\n{size}: {boxes} solution boxes, {with_code} with code, {len(leaks)} leaks")
    assert boxes >= 40 and with_code >= 20
    assert not leaks, "\n".join(leaks)
