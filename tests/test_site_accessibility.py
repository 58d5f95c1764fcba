"""The website's accessibility: every figure says what it shows, and axe-core finds nothing grave.

Two checks of the built site:

- every content image (a figure, an animation's frame) carries alt text that is a sentence,
  not empty and not a file path or file name (read from the HTML of every page);
- axe-core (vendored in tests/vendor/axe-core, see its README) audits every page in headless
  chromium at 1280x800, in light and in dark mode, with the rules of WCAG 2.0 and 2.1 at
  levels A and AA, every folded solution opened. The test prints the table of violations
  (rule, impact, pages affected) and fails on any critical or serious one.
"""

from __future__ import annotations

import html as html_lib
import re
import time
from collections import defaultdict
from html.parser import HTMLParser
from pathlib import Path

import pytest
from browser import browser, serve
from test_site_browser import all_pages, wait_for_mathjax

from conftest import ROOT

pytestmark = pytest.mark.slow

AXE = ROOT / "tests" / "vendor" / "axe-core" / "axe.min.js"
WCAG_AA = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"]
GRAVE = ("critical", "serious")
MODES = ("light", "dark")


class _Images(HTMLParser):
    """The <img> tags inside the page's article (the content, not the theme's chrome)."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.depth = 0  # nesting depth inside <article class="bd-article">, 0 outside
        self.images: list[dict] = []

    def handle_starttag(self, tag, attrs):
        attributes = dict(attrs)
        if self.depth:
            if tag == "img":
                self.images.append(attributes)
            elif tag not in _VOID:
                self.depth += 1
        elif tag == "article" and "bd-article" in (attributes.get("class") or ""):
            self.depth = 1

    def handle_endtag(self, tag):
        if self.depth and tag not in _VOID:
            self.depth -= 1


_VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source"}


def path_like(alt: str, src: str) -> bool:
    """Alt text that is empty, a path or a file name rather than a sentence."""
    alt = alt.strip()
    name = Path(src.split("?")[0]).name
    return (
        not alt
        or "/" in alt
        or alt.lower().endswith((".png", ".svg", ".jpg", ".jpeg", ".gif"))
        or alt == name
        or alt == Path(name).stem
    )


def content_images(page: Path) -> list[dict]:
    """Every image of a page's content (figures and the frames of animation players)."""
    parser = _Images()
    parser.feed(page.read_text())
    return parser.images


def test_every_content_image_says_what_it_shows(built_site):
    bad, counted = [], 0
    for path in all_pages(built_site):
        for image in content_images(built_site / path):
            counted += 1
            alt, src = image.get("alt"), image.get("src") or ""
            shown = src if not src.startswith("data:") else src[:30] + "…"
            if alt is None:
                bad.append(f"{path}: no alt on {shown}")
            elif path_like(html_lib.unescape(alt), src):
                bad.append(f"{path}: alt {alt!r} on {shown}")
    print(f"\n{counted} content images, {len(bad)} without a sentence for alt text")
    assert counted >= 40, f"only {counted} content images found: is the article found?"
    assert not bad, "\n".join(bad)


def test_path_like_alt_is_recognised():
    src = "../../_images/3f2a9c.png"
    assert path_like("", src) and path_like("  ", src)
    assert path_like("../../_images/3f2a9c.png", src) and path_like("3f2a9c.png", src)
    assert path_like("3f2a9c", src) and path_like("figure.svg", src)
    assert not path_like("The pendulum's angle against time: a sine of period 2 s.", src)


def _audit(page) -> list[dict]:
    page.add_script_tag(path=str(AXE))
    return page.evaluate(
        """async (tags) => {
          const result = await axe.run(document, {
            runOnly: {type: "tag", values: tags}, resultTypes: ["violations"],
            // WCAG 2.5.3 (level A), which axe 4.10 still tags as experimental
            rules: {"label-content-name-mismatch": {enabled: true}},
          });
          return result.violations.map(v => ({
            id: v.id, impact: v.impact, help: v.help,
            nodes: v.nodes.map(n => n.target.join(" ") + " :: " + n.failureSummary),
          }));
        }""",
        WCAG_AA,
    )


def _open_folds(page) -> None:
    """Open every folded solution or dropdown, so that its content is audited too."""
    toggles = page.locator(".toggle-button")
    for i in range(toggles.count()):
        if toggles.nth(i).is_visible():
            toggles.nth(i).click()
    page.evaluate(
        "() => document.querySelectorAll('article details').forEach(d => { d.open = true; })"
    )
    page.wait_for_timeout(200)


def axe_table(found: dict) -> str:
    """The violations as a table: rule, impact, pages affected in each mode."""
    rows = ["rule | impact | pages (light) | pages (dark) | nodes", "--- | --- | --- | --- | ---"]
    order = {"critical": 0, "serious": 1, "moderate": 2, "minor": 3}
    for (rule, impact), by_mode in sorted(found.items(), key=lambda kv: order.get(kv[0][1], 9)):
        nodes = sum(n for pages in by_mode.values() for n in pages.values())
        rows.append(
            f"{rule} | {impact} | {len(by_mode.get('light', {}))} | "
            f"{len(by_mode.get('dark', {}))} | {nodes}"
        )
    if len(rows) == 2:
        rows.append("(none) | | 0 | 0 | 0")
    return "\n".join(rows)


@pytest.fixture(scope="module")
def site(built_site):
    with serve(built_site) as base, browser() as b:
        yield base, b, built_site


def test_axe_finds_no_critical_or_serious_violation_light_and_dark(site):
    base, b, html = site
    # (rule, impact) -> mode -> page -> number of nodes
    found: dict = defaultdict(lambda: defaultdict(dict))
    details: list[str] = []
    audited, start = 0, time.perf_counter()
    for mode in MODES:
        context = b.new_context(viewport={"width": 1280, "height": 800}, color_scheme=mode)
        # The theme keeps the reader's choice in localStorage ("mode", and "theme" for the
        # page's data-theme); set it before any script of the page runs.
        context.add_init_script(
            f"localStorage.setItem('mode', '{mode}'); localStorage.setItem('theme', '{mode}');"
        )
        for path in all_pages(html):
            page = context.new_page()
            page.goto(f"{base}/{path}", wait_until="load")
            if page.locator(".math").count():
                wait_for_mathjax(page)
            theme = page.evaluate("() => document.documentElement.dataset.theme")
            assert theme == mode, f"{path}: the page is in {theme!r} mode, not {mode!r}"
            _open_folds(page)
            for violation in _audit(page):
                key = (violation["id"], violation["impact"])
                found[key][mode][path] = len(violation["nodes"])
                if violation["impact"] in GRAVE:
                    for node in violation["nodes"][:2]:
                        details.append(f"{mode} {path}: {violation['id']}: {node}")
            audited += 1
            page.close()
        context.close()
    table = axe_table(found)
    report = (
        f"axe-core {_axe_version()} on {audited} page views (1280x800, light and dark), "
        f"WCAG 2.1 A/AA, in {time.perf_counter() - start:.0f} s:\n{table}\n"
    )
    print("\n" + report)
    (ROOT / "_build" / "axe-report.txt").write_text(report + "\n" + "\n".join(details) + "\n")
    grave = [key for key in found if key[1] in GRAVE]
    assert not grave, table + "\n\n" + "\n".join(details[:60])


def _axe_version() -> str:
    match = re.search(r"axe v([\d.]+)", AXE.read_text()[:200])
    return match.group(1) if match else "?"


PLAYER_CHECK = """(img) => {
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


def player_problems(got: dict, where: str, phone: bool) -> list[str]:
    """What is wrong with one animation player, as measured by PLAYER_CHECK."""
    problems = []
    # Fills the column (up to the player's cap of 36rem = 576 px) and shrinks with it.
    wanted = min(got["column"], 576)
    if got["width"] < wanted - 2 or got["width"] > got["column"] + 1:
        problems.append(
            f"{where}: frame {got['width']:.0f} px wide in a column of {got['column']:.0f} px"
        )
    if path_like(got["alt"], ""):
        problems.append(f"{where}: frame alt {got['alt']!r}")
    buttons = [c for c in got["controls"] if c["tag"] == "button"]
    if len(buttons) < 9:
        problems.append(f"{where}: {len(buttons)} buttons, not 9")
    for c in got["controls"]:
        if c["right"] > got["columnRight"] + 1 or c["left"] < got["columnLeft"] - 1:
            problems.append(f"{where}: a {c['tag']} ({c['name']}) runs off the column")
        if c["tag"] == "button" and (not c["name"] or c["svg"] != 1 or c["text"]):
            problems.append(
                f"{where}: button {c['name'] or c['text']!r} is not an SVG icon with a name"
            )
        if c["tag"] in ("input", "select") and not (c["labelled"] or c["name"]):
            problems.append(f"{where}: a {c['tag']} without a label")
    if phone and len({round(c["top"]) for c in buttons}) < 2:
        problems.append(f"{where}: the controls do not wrap on a phone")
    return problems


@pytest.mark.parametrize("size", [(1280, 800), (390, 844)], ids=["desktop", "phone"])
def test_animation_players_fill_the_column_and_name_their_controls(site, size):
    base, b, html = site
    problems, players = [], 0
    context = b.new_context(viewport={"width": size[0], "height": size[1]})
    for path in all_pages(html):
        if "_anim_img" not in (html / path).read_text():
            continue
        page = context.new_page()
        page.goto(f"{base}/{path}", wait_until="load")
        _open_folds(page)
        images = page.locator("img[id^='_anim_img']")
        for i in range(images.count()):
            players += 1
            img = images.nth(i)
            img.scroll_into_view_if_needed()
            where = f"{path} #{i} at {size[0]}px"
            problems += player_problems(img.evaluate(PLAYER_CHECK), where, size[0] < 500)
            before = img.get_attribute("src")
            player = img.locator("xpath=ancestor::div[contains(@class,'animation')][1]")
            player.locator("button[title='Play']").first.click()
            page.wait_for_timeout(600)
            if img.get_attribute("src") == before:
                problems.append(f"{where}: does not play")
        page.close()
    context.close()
    print(f"\n{players} animation players checked at {size[0]}x{size[1]}")
    assert players >= 10, f"only {players} animation players found"
    assert not problems, "\n".join(problems)
