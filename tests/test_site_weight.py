"""What each page of the site weighs: every byte the browser loads for it, uncompressed.

Each page is opened in headless chromium and the bodies of all its responses are summed (the
HTML, style sheets, scripts, fonts, images; the test server sends them uncompressed), after
MathJax has typeset the page and the network is idle (the desktop walk of tests/site_walk.py).
Goals: a page of the book at most 1.5 MB in all; an interactive page (those of
book/interactive/, and any page that plays a recorded animation, whose frames are in its HTML)
at most 2.5 MB. The table of every page's weight is
printed and written to _build/screenshots/page-weights.md.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from browser import browser, serve
from site_walk import TRANSITIONS_ENDED, wait_for_mathjax, walk_group

from conftest import ROOT
from test_book_structure import toc_files

pytestmark = pytest.mark.slow

MB = 1e6
INTERACTIVE_GOAL = 2.5 * MB
DEFAULT_GOAL = 1.5 * MB


def goal(entry: str, html: str) -> float:
    """The page's goal: an interactive page's if it is one or plays an animation."""
    interactive = entry.startswith("book/interactive/") or "lagrange-player" in html
    return INTERACTIVE_GOAL if interactive else DEFAULT_GOAL


@walk_group("desktop")
def test_every_page_is_within_its_weight(built_site, site_walk):
    walk = site_walk("desktop")
    rows, heavy = [], []
    for entry in toc_files():
        kinds = walk[entry]["weights"]
        total = sum(kinds.values())
        rows.append((entry, total, kinds))
        limit = goal(entry, (built_site / f"{entry}.html").read_text())
        if total > limit:
            heavy.append(f"{entry}: {total / MB:.2f} MB > {limit / MB:.1f} MB {kinds}")
    columns = ["html", "script", "style", "font", "image", "other"]
    table = ["| page | total MB | " + " | ".join(columns) + " (kB) |"]
    table.append("|---|---:|" + "---:|" * len(columns))
    for entry, total, kinds in sorted(rows, key=lambda r: -r[1]):
        cells = " | ".join(f"{kinds.get(c, 0) / 1e3:.0f}" for c in columns)
        table.append(f"| {entry} | {total / MB:.2f} | {cells} |")
    report = "\n".join(table)
    print("\n" + report)
    (ROOT / "_build" / "screenshots").mkdir(parents=True, exist_ok=True)
    (ROOT / "_build" / "screenshots" / "page-weights.md").write_text(report + "\n")
    assert len(rows) == len(toc_files()) and all(total > 100_000 for _, total, _ in rows)
    assert not heavy, "\n".join(heavy)


def test_every_icon_on_the_site_is_drawn_by_the_trimmed_font(built_site):
    """The pages load no fontawesome.js, and the trimmed web font draws every icon they name.

    Each icon keeps its rule in the trimmed style sheet, with a code point that the trimmed solid
    face holds (book/_ext/page_weight.py).
    """
    import re

    import pydata_sphinx_theme
    from fontTools.ttLib import TTFont

    theme = Path(pydata_sphinx_theme.__file__).parent / "theme" / "pydata_sphinx_theme"
    original = (theme / "static" / "styles" / "pydata-sphinx-theme.css").read_text()
    trimmed = (built_site / "_static" / "styles" / "pydata-sphinx-theme.css").read_text()
    font = built_site / "_static" / "vendor" / "fontawesome" / "webfonts"
    cmap = TTFont(font / "fa-solid-900.subset.woff").getBestCmap()
    # The theme writes a code point as an escape (\f0c9); the trimmed sheet, re-serialized,
    # may hold the character itself.
    rule = r'\.{}:before[^{{]*\{{content:"(\\[0-9a-f]+|[^"\\])"\}}'
    icons = set()
    for entry in toc_files():
        html = (built_site / f"{entry}.html").read_text()
        assert "fontawesome.js" not in html, f"{entry} loads fontawesome.js"
        icons |= set(re.findall(r"\bfa-[a-z0-9-]+", html))
    drawn = 0
    for icon in sorted(icons):
        if not re.search(rule.format(icon), original):
            continue  # a modifier such as fa-lg or fa-solid, not an icon
        kept = re.search(rule.format(icon), trimmed)
        assert kept, f"the trimmed style sheet lost the icon {icon}"
        point = kept.group(1)
        code = int(point[1:], 16) if point.startswith("\\") else ord(point)
        assert code in cmap, f"the trimmed font lacks the glyph of {icon}"
        drawn += 1
    size = (font / "fa-solid-900.subset.woff").stat().st_size
    print(f"\n{drawn} icons drawn by a {len(cmap)}-glyph font of {size} bytes")
    assert drawn >= 10 and len(trimmed) < len(original) - 50_000


STYLE_PROBE = """() => {
  const props = ["display", "position", "float", "visibility", "color", "background-color",
    "font-size", "font-weight", "font-family", "margin-top", "margin-left", "padding-top",
    "padding-left", "border-top-width", "width", "height", "flex-direction", "opacity"];
  return Array.from(document.querySelectorAll("body *")).map((el) => {
    const style = getComputedStyle(el);
    return props.map((p) => style.getPropertyValue(p)).join("|");
  });
}"""


@pytest.mark.parametrize("size", [(1280, 800), (390, 844)], ids=["desktop", "phone"])
def test_the_trimmed_style_sheet_styles_every_element_as_the_theme_does(built_site, size):
    """The trimmed style sheet gives every element the style that the theme's own gives it.

    The oracle is the theme's style sheet: each page is loaded twice, with the trimmed sheet and
    with the theme's (only its icon rules trimmed), and every element's computed style (layout,
    colour, type) must be the same, in light and dark mode.
    """
    import importlib.util

    import pydata_sphinx_theme

    spec = importlib.util.spec_from_file_location(
        "page_weight", ROOT / "book" / "_ext" / "page_weight.py"
    )
    page_weight = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(page_weight)
    theme = Path(pydata_sphinx_theme.__file__).parent / "theme" / "pydata_sphinx_theme"
    original = (theme / "static" / "styles" / "pydata-sphinx-theme.css").read_text()
    untrimmed, _ = page_weight.trim_style(original, page_weight.icons_used(built_site))
    pages = ["book/coordinates", "book/applications/exercises_cart", "book/interactive/hoop"]
    compared = 0
    with serve(built_site) as base, browser() as b:
        for entry in pages:
            for mode in ("light", "dark"):
                styles = []
                for sheet in (None, untrimmed):
                    page = b.new_page(viewport={"width": size[0], "height": size[1]})
                    page.add_init_script(f"localStorage.setItem('mode', '{mode}');")
                    if sheet is not None:

                        def theirs_instead(route, request, css=sheet):
                            route.fulfill(status=200, content_type="text/css", body=css)

                        page.route("**/pydata-sphinx-theme.css*", theirs_instead)
                    page.goto(f"{base}/{entry}.html", wait_until="networkidle")
                    wait_for_mathjax(page)
                    page.wait_for_function(TRANSITIONS_ENDED)
                    styles.append(page.evaluate(STYLE_PROBE))
                    page.close()
                trimmed, theirs = styles
                assert len(trimmed) == len(theirs), entry
                differ = [k for k, (x, y) in enumerate(zip(trimmed, theirs, strict=True)) if x != y]
                assert not differ, f"{entry} ({mode}): {len(differ)} elements styled otherwise"
                compared += len(trimmed)
    print(f"\n{compared} elements styled alike at {size[0]}x{size[1]}")
    assert compared > 3000
