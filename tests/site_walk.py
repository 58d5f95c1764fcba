"""One visit per page and screen size, shared by the site's browser tests.

Opening a page in chromium (loading it, typesetting its mathematics, unfolding its solutions)
costs seconds; the site tests look at the same pages for different things. So each page of the
built site is opened once at the desktop size and once at the phone size, and everything the
tests check is recorded from that visit, in this order:

1. the page as a reader first meets it, light mode, nothing opened: the requests it made and
   the bytes they brought (``weights``), console errors, the typeset mathematics, what follows
   its title (``opening``), what every closed solution box lets show (``solutions``), and a
   screenshot of the key pages in light and in dark mode (switched with the theme's button);
2. every solution opened by its button, checking that it was folded and unfolds
   (``dropdowns``), then every other fold; the display equations measured (``equations``),
   the content images with the text size their PNG records (``images``, desktop);
3. axe-core's audit in light mode and, switched with the theme's button, in dark mode
   (``axe``, desktop);
4. every animation player measured and played (``players``).

The walk of a size runs once per test process, the first time a test asks for it
(``conftest.site_walk``). The tests that read a size's walk carry the ``xdist_group`` of that
size (:func:`walk_group`), so that they share one process under pytest-xdist and the walk is
made once per run; the checks themselves stay in the test files of their subject.
"""

from __future__ import annotations

import base64
import io
import time
from pathlib import Path
from urllib.parse import urlparse

import pytest

from conftest import ROOT
from test_book_structure import toc_files

SIZES = {"desktop": (1280, 800), "phone": (390, 844)}
AXE = ROOT / "tests" / "vendor" / "axe-core" / "axe.min.js"
WCAG_AA = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
SCREENSHOTS = ROOT / "_build" / "screenshots"
#: Pages saved as screenshots, at both sizes, in light and in dark mode, for a person to look at.
SHOTS = [
    "book/intro",
    "book/coordinates",
    "book/metric_tensor",
    "book/constraints",
    "book/applications/atwood",
    "book/applications/exercises_cart",
    "book/interactive/double_pendulum",
    "book/interactive/hoop",
    "book/errata",
    "book/api",
]


def all_pages() -> list[str]:
    """Every page of the table of contents, and the index and search pages (without .html)."""
    return [*toc_files(), "genindex", "search"]


def walk_group(size: str):
    """The pytest mark that runs a test in the process that holds the walk of this size."""
    return pytest.mark.xdist_group(f"site-walk-{size}")


def on(size: str):
    """A size as a test parameter, carrying its walk's group."""
    return pytest.param(size, id=size, marks=walk_group(size))


# What follows the page's title: prose, a code cell's visible code, or another block (an
# output, a figure). Cells that show nothing (code removed or folded, no output) are passed
# over; a folded code cell's toggle is not code. Also the first code the page shows at all,
# and whether it is the set-up cell's (the page's first code cell).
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

# For each solution box, closed: is the element after it a code cell with something visible,
# and the visible text of every code cell and output inside it (shown only when it is open).
SOLUTIONS = """() => Array.from(document.querySelectorAll('div.solution')).map((box) => {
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

# Every display equation: how wide its typeset content is, how wide the box that holds it is,
# whether it stays inside the page's column, and whether it carries the scroll cue.
EQUATIONS = """() => [...document.querySelectorAll('mjx-container[display="true"]')].map(c => {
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

# Every content image of the page (cell outputs, figures, an animation's current frame): where
# its PNG is, its natural width and the width it is shown at.
IMAGES = """() => [...document.querySelectorAll('article img')].map(img => ({
  src: img.getAttribute('src'),
  url: img.src,
  natural: img.naturalWidth,
  shown: img.getBoundingClientRect().width,
  animation: img.id.startsWith('_anim_img'),
}))"""

# One animation player: its frame's size against the column, and each control's place and name.
PLAYER = """(img) => {
  const player = img.closest(".animation");
  const column = player.parentElement.getBoundingClientRect();
  const box = img.getBoundingClientRect();
  const controls = [...player.querySelectorAll("button, input, select")].map(el => {
    const r = el.getBoundingClientRect();
    const label = el.getAttribute("aria-label") || el.getAttribute("title") || "";
    const labelled = el.labels && el.labels.length > 0;
    return {
      tag: el.tagName.toLowerCase(), left: r.left, right: r.right, top: r.top,
      name: label.trim(), labelled: labelled, text: el.textContent.trim(),
      svg: el.querySelectorAll("svg").length,
    };
  });
  return {
    width: box.width, height: box.height, natural: img.naturalWidth, alt: img.alt,
    column: column.width, columnLeft: column.left, columnRight: column.right,
    controls: controls, viewport: window.innerWidth,
  };
}"""

AUDIT = """async (tags) => {
  const result = await axe.run(document, {
    runOnly: {type: "tag", values: tags}, resultTypes: ["violations"],
    // WCAG 2.5.3 (level A), which axe 4.10 still tags as experimental
    rules: {"label-content-name-mismatch": {enabled: true}},
  });
  return result.violations.map(v => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map(n => n.target.join(" ") + " :: " + n.failureSummary),
  }));
}"""

RESOURCE_KINDS = {
    "document": "html",
    "script": "script",
    "stylesheet": "style",
    "font": "font",
    "image": "image",
}


def wait_for_mathjax(page) -> None:
    """Wait until MathJax, if the page loads it, has finished typesetting the page."""
    page.wait_for_function(
        "() => !window.MathJax || (MathJax.startup && MathJax.startup.promise)", timeout=30_000
    )
    page.evaluate("async () => { if (window.MathJax) await MathJax.startup.promise; }")


# The theme's colours change with a CSS transition: measure them once it has ended.
TRANSITIONS_ENDED = """() => document.getAnimations().every(
    (a) => !(a instanceof CSSTransition) || a.playState !== 'running')"""


def switch_mode(page, mode: str) -> None:
    """Choose light or dark mode as a reader does, with the theme's button (it cycles)."""
    for _ in range(3):
        if page.evaluate("document.documentElement.dataset.theme") == mode:
            break
        page.evaluate("document.querySelector('.theme-switch-button').click()")
    assert page.evaluate("document.documentElement.dataset.theme") == mode, mode
    page.wait_for_function(TRANSITIONS_ENDED, timeout=10_000)


def _screenshot(page, size: str, entry: str, mode: str) -> None:
    folder = SCREENSHOTS / size
    folder.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(folder / f"{entry.replace('/', '_')}-{mode}.png"), full_page=True)


def _open_solutions(page) -> list[str]:
    """Open every solution with its button: each must be folded before and shown after."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    problems = []
    toggles = page.locator(".solution .toggle-button")
    for i in range(toggles.count()):
        button = toggles.nth(i)
        box = button.locator("xpath=ancestor::div[contains(@class,'solution')][1]")
        body = box.locator("> :not(.admonition-title)").first
        if body.is_visible():
            problems.append(f"solution {i} is not folded")
            continue
        button.click()
        try:
            body.wait_for(state="visible", timeout=5_000)
        except PlaywrightTimeout:  # reported with the others, not raised
            problems.append(f"solution {i} does not open")
    return problems


def _unfold(page) -> None:
    """Open every other folded block (folded cells, dropdowns), so that what it holds counts."""
    toggles = page.locator(".toggle-button")
    for i in range(toggles.count()):
        toggle = toggles.nth(i)
        if toggle.is_visible() and toggle.get_attribute("aria-expanded") != "true":
            toggle.click()
    page.evaluate("() => document.querySelectorAll('details').forEach(d => { d.open = true; })")
    page.wait_for_timeout(300)  # the scroll cue is set when a box changes size


def _png(page, image: dict) -> dict:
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


def _players(page) -> list[dict]:
    """Each animation player measured, then played: does its frame change?"""
    found = []
    images = page.locator("img[id^='_anim_img']")
    for i in range(images.count()):
        img = images.nth(i)
        img.scroll_into_view_if_needed()
        measured = img.evaluate(PLAYER)
        before = img.get_attribute("src")
        player = img.locator("xpath=ancestor::div[contains(@class,'animation')][1]")
        player.locator("button[title='Play']").first.click()
        page.wait_for_timeout(600)
        measured["plays"] = img.get_attribute("src") != before
        player.locator("button[title='Pause']").first.click()
        found.append(measured)
    return found


class _Listener:
    """What a page requests, what fails and what it logs as an error; its responses.

    While ``listening`` is false (axe-core at work: it fetches the style sheets again, resolving
    an ``@import`` against the page rather than the sheet) nothing is recorded.
    """

    def __init__(self, page):
        self.record: dict = {"console": [], "failed": [], "external": [], "requests": 0}
        self.responses: list = []
        self.listening = True
        page.on("request", self.request)
        page.on("response", self.response)
        page.on("requestfailed", self.failure)
        page.on("console", self.console)
        page.on("pageerror", lambda error: self.record["console"].append(str(error)))

    def request(self, request):
        if not self.listening:
            return
        self.record["requests"] += 1
        if request.url.startswith(("data:", "blob:", "about:")):
            return
        if urlparse(request.url).hostname not in ("127.0.0.1", "localhost"):
            self.record["external"].append(request.url)

    def response(self, response):
        if self.listening:
            self.responses.append(response)
            if response.status >= 400:
                self.record["failed"].append(f"{response.url} (HTTP {response.status})")

    def failure(self, request):
        if self.listening:
            self.record["failed"].append(f"{request.url} ({request.failure})")

    def console(self, message):
        if self.listening and message.type == "error":
            self.record["console"].append(message.text)


def _weights(responses: list) -> dict:
    """The bytes the page loaded, by kind (html, script, style, font, image, other)."""
    weights: dict = {}
    for response in responses:
        if response.status >= 300 or response.url.startswith("data:"):
            continue
        kind = RESOURCE_KINDS.get(response.request.resource_type, "other")
        weights[kind] = weights.get(kind, 0) + len(response.body())
    return weights


def visit(context, base: str, entry: str, size: str) -> dict:
    """Everything the site tests check on one page at one size (see the module's text)."""
    desktop = size == "desktop"
    page = context.new_page()
    listener = _Listener(page)
    record = listener.record
    page.goto(f"{base}/{entry}.html", wait_until="load")
    wait_for_mathjax(page)
    page.wait_for_load_state("networkidle")
    record["weights"] = _weights(listener.responses)
    record["theme"] = page.evaluate("document.documentElement.dataset.theme")
    record["math"] = page.evaluate(
        """() => ({source: document.querySelectorAll('.math').length,
                   typeset: document.querySelectorAll('mjx-container').length,
                   errors: document.querySelectorAll('mjx-merror, .MathJax_Error').length})"""
    )
    record["opening"] = page.evaluate(OPENING)
    record["solutions"] = page.evaluate(SOLUTIONS)
    if entry in SHOTS:
        _screenshot(page, size, entry, "light")
        switch_mode(page, "dark")
        _screenshot(page, size, entry, "dark")
        switch_mode(page, "light")

    record["dropdowns"] = _open_solutions(page)
    _unfold(page)
    record["equations"] = page.evaluate(EQUATIONS)
    record["images"] = [_png(page, image) for image in page.evaluate(IMAGES)] if desktop else []
    listener.listening = False
    record["axe"] = _audit(page) if desktop else {}
    listener.listening = True
    record["players"] = _players(page)
    page.close()
    return record


def _audit(page) -> dict:
    """axe-core's violations in light and in dark mode; the page is left in light mode."""
    page.add_script_tag(path=str(AXE))
    found = {}
    for mode in ("light", "dark"):
        switch_mode(page, mode)
        found[mode] = page.evaluate(AUDIT, WCAG_AA)
    switch_mode(page, "light")
    return found


def walk(html: Path, size: str) -> dict:
    """Visit every page of the built site at one size: {entry: record}, and the time it took."""
    from browser import browser, serve

    width, height = SIZES[size]
    start = time.perf_counter()
    with serve(html) as base, browser() as b:
        context = b.new_context(viewport={"width": width, "height": height}, color_scheme="light")
        # The theme keeps the reader's choice in localStorage; start every page in light mode.
        context.add_init_script(
            "localStorage.setItem('mode', 'light'); localStorage.setItem('theme', 'light');"
        )
        pages = {entry: visit(context, base, entry, size) for entry in all_pages()}
        context.close()
    print(f"\n{size} walk: {len(pages)} pages in {time.perf_counter() - start:.0f} s")
    return pages
