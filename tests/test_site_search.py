r"""The site's search in a real browser: the chapter's pages first, snippets of prose.

For words of the chapter, the search page (search.html?q=...) lists the pages of the book before
any result from the API page, and the text under each result is prose: no TeX source (``\(``,
``\vec``, ``\frac``), no code (``import``, ``np.``), no buttons or contents list. The ranking
and the snippets come from book/_ext/search_scorer.js.
"""

from __future__ import annotations

import re

import pytest
from browser import browser, serve

pytestmark = pytest.mark.slow

QUERIES = ["constraint", "generalized momentum", "metric", "virtual displacement", "cyclic"]
NOT_PROSE = re.compile(r"\\\(|\\\[|\\[A-Za-z]{2,}|\bimport |\bnp\.|\bsp\.|\bdef |\.ipynb\b")
RESULTS = """() => Array.from(document.querySelectorAll('#search-results ul.search > li')).map(
    (li) => ({href: li.querySelector('a').getAttribute('href'),
              snippet: (li.querySelector('p.context') || {textContent: ''}).textContent}))"""


@pytest.fixture(scope="module")
def site(built_site):
    with serve(built_site) as base, browser() as b:
        yield base, b


def search(b, base, query) -> list[dict]:
    page = b.new_page(viewport={"width": 1280, "height": 800})
    page.goto(f"{base}/search.html?q={query}", wait_until="networkidle")
    # The summary line ("Search finished, found N pages ...") appears when the search is done.
    page.wait_for_function(
        "() => /found/.test((document.querySelector('#search-results p.search-summary')"
        " || {textContent: ''}).textContent)",
        timeout=30_000,
    )
    page.wait_for_timeout(500)  # the snippets are filled in as each page's HTML arrives
    results = page.evaluate(RESULTS)
    page.close()
    return results


@pytest.mark.parametrize("query", QUERIES)
def test_chapter_pages_come_first_with_prose_snippets(site, query):
    base, b = site
    results = search(b, base, query)
    assert len(results) >= 3, f"{query!r}: {len(results)} results"
    pages = [r["href"].split("#")[0] for r in results]
    api = [k for k, page in enumerate(pages) if page.endswith("book/api.html")]
    book = [k for k, page in enumerate(pages) if not page.endswith("book/api.html")]
    assert book and not book[0], f"{query!r}: the first result is {pages[0]}"
    assert not api or min(api) > max(book), f"{query!r}: API results among the pages: {pages}"
    bad = [
        f"{r['href']}: {r['snippet'][:120]!r}"
        for r in results
        if not r["href"].split("#")[0].endswith("book/api.html") and NOT_PROSE.search(r["snippet"])
    ]
    assert not bad, f"{query!r}: snippets that are not prose:\n" + "\n".join(bad)
    print(f"\n{query!r}: {len(results)} results, first {pages[:3]}")
