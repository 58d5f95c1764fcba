"""The website in a real browser: every page loads offline, typesets, and works.

Each page of the built site is visited in headless chromium (the desktop walk of
tests/site_walk.py): no console error, no failed request, no request to another host, MathJax
output present and free of errors, every solution dropdown folded until its button opens it.
Every internal link resolves (read from the HTML). The animation players are played in
test_site_accessibility; screenshots of the key pages are in _build/screenshots/.
"""

from __future__ import annotations

import re
from urllib.parse import urldefrag

import pytest
from site_walk import all_pages, walk_group

pytestmark = pytest.mark.slow


@walk_group("desktop")
def test_every_page_loads_offline_and_typesets(site_walk):
    pages = site_walk("desktop")
    problems, requests = [], 0
    for entry, record in pages.items():
        math = record["math"]
        if math["source"] and not math["typeset"]:
            problems.append(f"{entry}: no typeset math")
        if math["errors"]:
            problems.append(f"{entry}: MathJax reports {math['errors']} errors")
        requests += record["requests"]
        for kind in ("console", "failed", "external"):
            for item in record[kind]:
                problems.append(f"{entry}: {kind}: {item}")
    print(f"\nvisited {len(pages)} pages, {requests} requests checked")
    assert len(pages) == len(all_pages()) and requests > 10 * len(pages)
    assert not problems, "\n".join(problems)


def test_every_internal_link_resolves(built_site):
    html = built_site
    broken = []
    anchors_cache: dict = {}
    for path in (entry + ".html" for entry in all_pages()):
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


@walk_group("desktop")
def test_solution_dropdowns_open(site_walk):
    """Each solution is folded when the page opens, and its button unfolds it."""
    pages = site_walk("desktop")
    problems = [f"{entry}: {p}" for entry, record in pages.items() for p in record["dropdowns"]]
    boxes = sum(len(record["solutions"]) for record in pages.values())
    print(f"\n{boxes} solution dropdowns opened")
    assert boxes >= 40
    assert not problems, "\n".join(problems)
