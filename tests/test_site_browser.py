"""The website in a real browser: every page loads offline, typesets, and works.

Each page of the built site is visited in headless chromium: no console error, no failed
request, no request to another host, MathJax output present and free of errors, every
solution dropdown opens, every animation plays, every internal link resolves. A few key
pages are saved as screenshots in _build/screenshots/ for a person to look at.
"""

from __future__ import annotations

import re
import time
from pathlib import Path
from urllib.parse import urldefrag, urlparse

import pytest
from browser import browser, serve

from conftest import ROOT
from test_book_structure import toc_files

pytestmark = pytest.mark.slow

SCREENSHOTS = ROOT / "_build" / "screenshots"
KEY_PAGES = ["book/intro", "book/coordinates", "book/errata", "book/api"]
STATS: dict = {}


@pytest.fixture(scope="module")
def site(built_site):
    with serve(built_site) as base, browser() as b:
        yield base, b, built_site


def visit(b, base: str, path: str):
    """Open a page and record what happened: console errors, failed and external requests."""
    page = b.new_page(viewport={"width": 1280, "height": 900})
    events = {"console": [], "failed": [], "external": [], "requests": 0}

    def on_request(request):
        events["requests"] += 1
        host = urlparse(request.url).hostname
        if request.url.startswith(("data:", "blob:", "about:")):
            return
        if host not in ("127.0.0.1", "localhost"):
            events["external"].append(request.url)

    page.on("request", on_request)
    page.on("requestfailed", lambda r: events["failed"].append(f"{r.url} ({r.failure})"))
    page.on(
        "response",
        lambda r: (
            events["failed"].append(f"{r.url} (HTTP {r.status})") if r.status >= 400 else None
        ),
    )
    page.on("console", lambda m: events["console"].append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: events["console"].append(str(e)))
    page.goto(f"{base}/{path}", wait_until="load")
    page.wait_for_load_state("networkidle")
    return page, events


def wait_for_mathjax(page):
    """Wait until MathJax has loaded and finished typesetting the page."""
    page.wait_for_function(
        "() => window.MathJax && MathJax.startup && MathJax.startup.promise", timeout=30_000
    )
    page.evaluate("async () => { await MathJax.startup.promise; }")


def all_pages(html: Path) -> list[str]:
    return [e + ".html" for e in toc_files()] + ["genindex.html", "search.html"]


def test_every_page_loads_offline_and_typesets(site):
    base, b, html = site
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    problems, visited, requests = [], 0, 0
    start = time.perf_counter()
    for path in all_pages(html):
        page, events = visit(b, base, path)
        visited += 1
        has_math = page.locator(".math").count() > 0
        if has_math:
            wait_for_mathjax(page)
            if page.locator("mjx-merror, .MathJax_Error").count():
                problems.append(f"{path}: MathJax reports errors")
            if page.locator("mjx-container").count() == 0:
                problems.append(f"{path}: no typeset math")
        requests += events["requests"]
        for kind in ("console", "failed", "external"):
            for item in events[kind]:
                problems.append(f"{path}: {kind}: {item}")
        entry = path.removesuffix(".html")
        if entry in KEY_PAGES:
            page.screenshot(
                path=str(SCREENSHOTS / (entry.replace("/", "_") + ".png")), full_page=True
            )
        page.close()
    STATS.update(pages=visited, requests=requests, seconds=time.perf_counter() - start)
    print(f"\nvisited {visited} pages, {requests} requests checked in {STATS['seconds']:.1f} s")
    assert not problems, "\n".join(problems)
    for entry in KEY_PAGES:
        assert (SCREENSHOTS / (entry.replace("/", "_") + ".png")).stat().st_size > 10_000


def test_every_internal_link_resolves(site):
    base, b, html = site
    broken = []
    anchors_cache: dict = {}
    for path in all_pages(html):
        source = (html / path).read_text()
        for href in re.findall(r'<a[^>]+href="([^"]+)"', source):
            if href.startswith(("http://", "https://", "mailto:", "javascript:")):
                continue
            if href.startswith("../downloads/"):
                # The PDFs and the kit arrive with make pdf and make kit, after the site:
                # test_print_editions checks these links once they are built.
                continue
            target, fragment = urldefrag(href)
            file = (html / path).parent / target if target else html / path
            file = file.resolve()
            if not file.exists():
                broken.append(f"{path}: {href}")
                continue
            if fragment and file.suffix == ".html":
                ids = anchors_cache.setdefault(
                    file, set(re.findall(r'id="([^"]+)"', file.read_text()))
                )
                if fragment not in ids:
                    broken.append(f"{path}: {href} (no anchor)")
    assert not broken, "\n".join(broken[:50])


def test_solution_dropdowns_open(site):
    base, b, html = site
    opened = 0
    for path in all_pages(html):
        if "solution" not in (html / path).read_text():
            continue
        page, _ = visit(b, base, path)
        toggles = page.locator(".solution.dropdown button.toggle-button, .solution .toggle-button")
        for i in range(toggles.count()):
            button = toggles.nth(i)
            admonition = button.locator("xpath=ancestor::div[contains(@class,'solution')][1]")
            body = admonition.locator("> :not(.admonition-title)").first
            assert not body.is_visible(), f"{path}: solution {i} is not folded"
            button.click()
            body.wait_for(state="visible", timeout=5_000)
            opened += 1
        page.close()
    STATS["dropdowns"] = opened
    assert opened >= 1


def test_animations_play(site):
    base, b, html = site
    played = 0
    for path in all_pages(html):
        if (
            "anim-state" not in (html / path).read_text()
            and "_anim_img" not in (html / path).read_text()
        ):
            continue
        page, _ = visit(b, base, path)
        # Animations inside a folded solution are shown by opening it.
        toggles = page.locator(".toggle-button")
        for i in range(toggles.count()):
            if toggles.nth(i).is_visible():
                toggles.nth(i).click()
        images = page.locator("img[id^='_anim_img']")
        for i in range(images.count()):
            img = images.nth(i)
            img.scroll_into_view_if_needed()
            before = img.get_attribute("src")
            container = img.locator("xpath=ancestor::div[contains(@class,'animation')][1]")
            container.locator("button[title='Play']").first.click()
            page.wait_for_timeout(800)
            after = img.get_attribute("src")
            assert after != before, f"{path}: animation {i} did not move"
            played += 1
        page.close()
    STATS["animations"] = played
    # The count is reported; pages with animations arrive with the applications.
    print(f"\n{played} animations played")
