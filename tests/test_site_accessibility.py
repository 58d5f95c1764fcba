"""The website's accessibility: every figure says what it shows, and axe-core finds nothing grave.

Two checks of the built site:

- every content image (a figure, an animation's frame) carries alt text that is a sentence,
  not empty and not a file path or file name (read from the HTML of every page);
- axe-core (vendored in tests/vendor/axe-core, see its README) audits every page in headless
  chromium at 1280x800, in light and in dark mode (switched with the theme's button), with the
  rules of WCAG 2.0 and 2.1 at levels A and AA, every folded solution opened (the desktop walk
  of tests/site_walk.py). The test prints the table of violations (rule, impact, pages
  affected) and fails on any critical or serious one;
- every animation player, at desktop and phone width, fills the column, names its controls
  and plays.
"""

from __future__ import annotations

import html as html_lib
import re
from collections import defaultdict
from html.parser import HTMLParser
from pathlib import Path

import pytest
from site_walk import AXE, all_pages, on, walk_group

from conftest import ROOT

pytestmark = pytest.mark.slow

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
    """Alt text that is empty, a path or a file name rather than a sentence.

    A sentence may hold a slash (2/3, rad/s) between its words; a path holds no space.
    """
    alt = alt.strip()
    name = Path(src.split("?")[0]).name
    return (
        not alt
        or ("/" in alt and " " not in alt)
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
    for path in (entry + ".html" for entry in all_pages()):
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


@walk_group("desktop")
def test_axe_finds_no_critical_or_serious_violation_light_and_dark(site_walk):
    pages = site_walk("desktop")
    # (rule, impact) -> mode -> page -> number of nodes
    found: dict = defaultdict(lambda: defaultdict(dict))
    details: list[str] = []
    audited = 0
    for entry, record in pages.items():
        assert record["theme"] == "light", f"{entry} opens in {record['theme']!r} mode"
        for mode in MODES:
            for violation in record["axe"][mode]:
                key = (violation["id"], violation["impact"])
                found[key][mode][entry] = len(violation["nodes"])
                if violation["impact"] in GRAVE:
                    for node in violation["nodes"][:2]:
                        details.append(f"{mode} {entry}: {violation['id']}: {node}")
            audited += 1
    table = axe_table(found)
    report = (
        f"axe-core {_axe_version()} on {audited} page views (1280x800, light and dark), "
        f"WCAG 2.1 A/AA:\n{table}\n"
    )
    print("\n" + report)
    (ROOT / "_build" / "axe-report.txt").write_text(report + "\n" + "\n".join(details) + "\n")
    assert audited == 2 * len(all_pages())
    grave = [key for key in found if key[1] in GRAVE]
    assert not grave, table + "\n\n" + "\n".join(details[:60])


def _axe_version() -> str:
    match = re.search(r"axe v([\d.]+)", AXE.read_text()[:200])
    return match.group(1) if match else "?"


def player_problems(got: dict, where: str, phone: bool) -> list[str]:
    """What is wrong with one animation player, as measured by site_walk.PLAYER."""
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


@pytest.mark.parametrize("size", [on("desktop"), on("phone")])
def test_animation_players_fill_the_column_and_name_their_controls(site_walk, size):
    problems, players = [], 0
    for entry, record in site_walk(size).items():
        for i, got in enumerate(record["players"]):
            players += 1
            where = f"{entry} #{i} at {size}"
            problems += player_problems(got, where, size == "phone")
            if not got["plays"]:
                problems.append(f"{where}: does not play")
    print(f"\n{players} animation players checked at {size}")
    assert players >= 10, f"only {players} animation players found"
    assert not problems, "\n".join(problems)
