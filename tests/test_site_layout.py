"""The page layout in a real browser, at a desktop and at a phone width: equations and set-up.

Every page of the table of contents is opened at 1280×800 and at 390×844 (light mode), with
every folded solution opened, so that what a reader can unfold is measured too.

- A display equation (MathJax's ``mjx-container[display="true"]``, in the text or in a cell's
  sympy output) must fit its box. At the phone width one that cannot fit may scroll, but then it
  carries the visible scroll cue of book/_static/custom.css (a fading shadow at the clipped
  edge), not only a scrollbar; on the desktop none may be wider than its box at all.
- The first thing a reader sees after a page's title is prose, not a code cell.

A few pages are saved at both sizes in _build/screenshots/layout/ for a person to look at.
"""

from __future__ import annotations

import base64
import io
import re

import pytest
from browser import browser, serve

from lagrange_lib.plotting import DPI_KEY, TEXT_KEY

from conftest import ROOT
from test_book_structure import toc_files

pytestmark = pytest.mark.slow

SCREENSHOTS = ROOT / "_build" / "screenshots" / "layout"
SCREENSHOT_PAGES = [
    "book/coordinates",
    "book/metric_tensor",
    "book/constraints",
    "book/applications/atwood",
    "book/interactive/hoop",
]
SIZES = {"desktop": (1280, 800), "phone": (390, 844)}
#: Sub-pixel rounding of the layout engine.
SLACK = 1.0

# Every display equation: how wide its typeset content is, how wide the box that holds it is,
# whether it stays inside the page's column, and whether it carries the scroll cue.
MEASURE = """() => [...document.querySelectorAll('mjx-container[display="true"]')].map(c => {
  const block = c.closest('.math') || c.parentElement;
  const number = block.querySelector('.eqno');
  const style = getComputedStyle(c);
  const column = c.closest('article') || document.body;
  return {
    label: number ? number.textContent.replace('#', '').trim() : '',
    id: block.id || '',
    output: !!c.closest('.cell_output'),
    text: (c.querySelector('mjx-assistive-mml, math') || c).textContent.slice(0, 60),
    content: c.scrollWidth,
    box: c.clientWidth,
    right: c.getBoundingClientRect().right,
    blockRight: block.getBoundingClientRect().right,
    columnRight: column.getBoundingClientRect().right,
    cue: c.classList.contains('math-scrolls') && style.overflowX === 'auto'
      && style.backgroundImage !== 'none',
  };
})"""


# What a reader meets first below the page's title: prose, a code cell's visible code, or
# another block (an output, a figure). Cells that show nothing (their code removed or folded,
# no output) are passed over; a folded code cell's toggle is not code. And the first code that
# the page shows at all, and whether it is the set-up cell's (the page's first code cell).
OPENING = """() => {
  const title = document.querySelector('article h1');
  if (!title) return {kind: 'no title'};
  // A closed <details> keeps its content laid out (content-visibility), so ask the browser
  // whether an element is shown, and look for a closed fold around it too.
  const visible = e => e.offsetHeight > 0 && getComputedStyle(e).visibility !== 'hidden'
    && (!e.checkVisibility || e.checkVisibility())
    && !(e.closest('details:not([open])') && !e.closest('summary'));
  const code = [...document.querySelectorAll('article .cell_input')].find(visible);
  // Every code cell is a div.cell, its code shown, folded or removed: the first is the set-up.
  const setup = document.querySelector('article div.cell');
  const result = found => Object.assign(found, {
    code: code ? code.textContent : '',
    setupShown: !!(code && setup && setup.contains(code)),
  });
  for (let e = title.nextElementSibling; e; e = e.nextElementSibling) {
    if (!visible(e)) continue;
    const text = e.textContent.trim().slice(0, 60);
    if (e.matches('div.cell')) {
      const shown = [...e.querySelectorAll('.cell_input')].some(i => visible(i));
      if (shown) return result({kind: 'code', text});
      const output = [...e.querySelectorAll('.cell_output')].some(o => visible(o));
      if (output) return result({kind: 'output', text});
      continue;
    }
    const prose = 'p, ul, ol, dl, blockquote, .admonition, .epigraph';
    if (e.matches(prose)) return result({kind: 'prose', text});
    if (e.matches('section')) return result({kind: 'heading', text});
    return result({kind: e.tagName.toLowerCase(), text});
  }
  return result({kind: 'nothing'});
}"""


# Every content image of the page (cell outputs, figures, an animation's current frame): where
# its PNG is, its natural width and the width it is shown at.
IMAGES = """() => [...document.querySelectorAll('article img')].map(img => ({
  src: img.getAttribute('src'),
  url: img.src,
  natural: img.naturalWidth,
  shown: img.getBoundingClientRect().width,
  animation: img.id.startsWith('_anim_img'),
}))"""


def open_page(b, base: str, entry: str, size: tuple[int, int]):
    """A page at one viewport, light mode, typeset, as a reader first sees it."""
    page = b.new_page(viewport={"width": size[0], "height": size[1]}, color_scheme="light")
    page.add_init_script(
        "localStorage.setItem('theme', 'light'); localStorage.setItem('mode', 'light');"
    )
    page.goto(f"{base}/{entry}.html", wait_until="load")
    page.wait_for_load_state("networkidle")
    if page.locator(".math").count():
        page.wait_for_function(
            "() => window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30_000
        )
        page.evaluate("async () => { await MathJax.startup.promise; }")
    return page


def unfold(page):
    """Open every folded solution and every folded block, so that what they hold is measured."""
    toggles = page.locator(".toggle-button")
    for i in range(toggles.count()):
        if toggles.nth(i).is_visible() and toggles.nth(i).get_attribute("aria-expanded") != "true":
            toggles.nth(i).click()
    page.evaluate("() => document.querySelectorAll('details').forEach(d => { d.open = true; })")
    page.wait_for_timeout(300)  # the scroll cue is set when a box changes size


def read_png(page, image: dict) -> dict:
    """The image's PNG text chunks and resolution, read from the file the page shows."""
    from PIL import Image

    if image["url"].startswith("data:"):
        data = base64.b64decode(image["url"].split(",", 1)[1])
    else:
        data = page.request.get(image["url"]).body()
    png = Image.open(io.BytesIO(data))
    image.update(size=png.size, info={k: v for k, v in png.info.items() if isinstance(v, str)})
    image["dpi"] = png.info.get("dpi", (None,))[0]
    return image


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


def measure(page) -> list[dict]:
    return page.evaluate(MEASURE)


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


@pytest.fixture(scope="module")
def site(built_site):
    with serve(built_site) as base, browser() as b:
        yield base, b


@pytest.fixture(scope="module")
def layout(site):
    """Every page at both sizes: the wide equations, and a screenshot of the chosen pages."""
    base, b = site
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    found: dict[str, dict[str, list[dict]]] = {name: {} for name in SIZES}
    openings: dict[str, dict[str, dict]] = {name: {} for name in SIZES}
    images: dict[str, list[dict]] = {}
    counted = {name: 0 for name in SIZES}
    for name, size in SIZES.items():
        for entry in toc_files():
            page = open_page(b, base, entry, size)
            openings[name][entry] = page.evaluate(OPENING)
            if entry in SCREENSHOT_PAGES:
                shot = SCREENSHOTS / f"{entry.split('/')[-1]}-{size[0]}.png"
                page.screenshot(path=str(shot), full_page=True)
            unfold(page)
            equations = measure(page)
            if name == "desktop":
                images[entry] = [read_png(page, image) for image in page.evaluate(IMAGES)]
            counted[name] += len(equations)
            found[name][entry] = too_wide(equations)
            page.close()
    for name in SIZES:
        wide = [describe(entry, e) for entry, es in found[name].items() for e in es]
        print(f"\n{name}: {counted[name]} display equations, {len(wide)} wider than their box")
        print("\n".join(wide))
    return found, counted, openings, images


def test_desktop_equations_fit_their_column(layout):
    found, counted, _, _ = layout
    assert counted["desktop"] > 100, "too few display equations measured: is MathJax running?"
    wide = [describe(entry, e) for entry, es in found["desktop"].items() for e in es]
    assert not wide, "display equations wider than their box at 1280 px:\n" + "\n".join(wide)


def test_phone_equations_fit_or_show_that_they_scroll(layout):
    found, counted, _, _ = layout
    assert counted["phone"] == counted["desktop"]
    problems = [
        describe(entry, e)
        for entry, es in found["phone"].items()
        for e in es
        if not e["cue"] or e["right"] > e["columnRight"] + SLACK
    ]
    assert not problems, "display equations cut at 390 px with no scroll cue:\n" + "\n".join(
        problems
    )


def test_screenshots_saved(layout):
    for entry in SCREENSHOT_PAGES:
        for width, _ in SIZES.values():
            shot = SCREENSHOTS / f"{entry.split('/')[-1]}-{width}.png"
            assert shot.stat().st_size > 10_000, shot


IMPORT = re.compile(r"^\s*(import|from)\s+\w", re.MULTILINE)


def test_every_page_opens_with_prose_not_code(layout):
    """Text comes first after the title, and the set-up cell's imports are folded away."""
    _, _, openings, _ = layout
    wrong = [
        f"{name}: {entry}: first after the title: {first['kind']}: {first.get('text', '')!r}"
        for name in SIZES
        for entry, first in openings[name].items()
        if first["kind"] not in ("prose", "heading")
    ]
    wrong += [
        f"{name}: {entry}: the set-up cell's code is shown: {first['code'][:80]!r}"
        for name in SIZES
        for entry, first in openings[name].items()
        if first.get("setupShown") and IMPORT.search(first["code"])
    ]
    assert not wrong, "pages that open with something other than text:\n" + "\n".join(wrong)


#: The smallest readable text of a figure on the page, in CSS px.
SMALLEST_TEXT = 9.0


def test_figure_text_is_readable_at_desktop_width(layout):
    """At 1280 px, every content image's smallest text is at least 9 CSS px (see text_size)."""
    *_, images = layout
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
