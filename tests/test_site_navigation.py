"""Finding one's way on every screen: the chapter list and the page contents open and close.

At phone size (390x844) ☰ opens the chapter list as a drawer whose links are visible and
lead to their page, ☷ opens the page's contents, and Escape or a tap outside closes either.
At desktop size (1280x800) ☰ hides the sidebar and shows it again. On both there is one search
box. These broke with pydata-sphinx-theme 0.17 (two ``.primary-toggle`` buttons, only the first,
hidden one wired: pydata/pydata-sphinx-theme#2451); pyproject.toml pins the theme's 1.2 series.
When that pin is lifted, this test says whether the new release works.
"""

from __future__ import annotations

import pytest
from browser import browser, serve

pytestmark = pytest.mark.slow

PHONE, DESKTOP = (390, 844), (1280, 800)
PAGES = ["book/coordinates.html", "book/applications/exercises_cart.html"]

DRAWER = "#pst-primary-sidebar-modal"
CONTENTS = "#pst-secondary-sidebar-modal"
VISIBLE_LINKS = """(selector) => Array.from(document.querySelectorAll(selector + ' a[href]'))
    .filter((a) => { const r = a.getBoundingClientRect();
        return r.width > 0 && r.height > 0 && r.right > 0 && r.left < innerWidth; }).length"""


@pytest.fixture(scope="module")
def site(built_site):
    with serve(built_site) as base, browser() as b:
        yield base, b


def open_page(b, base, path, size):
    page = b.new_page(viewport={"width": size[0], "height": size[1]})
    errors: list = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto(f"{base}/{path}", wait_until="networkidle")
    return page, errors


def is_open(page, selector) -> bool:
    return page.evaluate(f"document.querySelector('{selector}').open")


def visible_buttons(page, selector) -> int:
    return page.evaluate(
        """(s) => Array.from(document.querySelectorAll(s)).filter((e) => e.getClientRects().length
            && getComputedStyle(e).visibility !== 'hidden').length""",
        selector,
    )


@pytest.mark.parametrize("path", PAGES)
def test_phone_menu_opens_the_chapter_list_and_closes(site, path):
    base, b = site
    page, errors = open_page(b, base, path, PHONE)
    assert visible_buttons(page, "button.primary-toggle") == 1
    assert not is_open(page, DRAWER)
    page.locator("button.primary-toggle").click()
    page.wait_for_function(f"document.querySelector('{DRAWER}').open")
    links = page.evaluate(VISIBLE_LINKS, DRAWER)
    assert links >= 20, f"{path}: the drawer shows {links} chapter links"
    page.keyboard.press("Escape")
    page.wait_for_function(f"!document.querySelector('{DRAWER}').open")
    # Open again and tap outside the drawer: it closes.
    page.locator("button.primary-toggle").click()
    page.wait_for_function(f"document.querySelector('{DRAWER}').open")
    page.mouse.click(PHONE[0] - 8, PHONE[1] // 2)
    page.wait_for_function(f"!document.querySelector('{DRAWER}').open")
    # A chapter link in the drawer leads to its page.
    page.locator("button.primary-toggle").click()
    page.wait_for_function(f"document.querySelector('{DRAWER}').open")
    link = page.locator(f"{DRAWER} a.reference.internal[href*='lagrange_equations']").first
    with page.expect_navigation():
        link.click()
    assert page.url.endswith("lagrange_equations.html")
    assert not errors, errors
    page.close()


@pytest.mark.parametrize("path", PAGES)
def test_phone_contents_button_opens_the_page_contents(site, path):
    base, b = site
    page, errors = open_page(b, base, path, PHONE)
    assert visible_buttons(page, "button.secondary-toggle") == 1
    page.locator("button.secondary-toggle").click()
    page.wait_for_function(f"document.querySelector('{CONTENTS}').open")
    assert page.evaluate(VISIBLE_LINKS, CONTENTS) >= 2
    page.keyboard.press("Escape")
    page.wait_for_function(f"!document.querySelector('{CONTENTS}').open")
    assert not errors, errors
    page.close()


def sidebar_right(page) -> float:
    return page.evaluate(
        "document.querySelector('#pst-primary-sidebar').getBoundingClientRect().right"
    )


@pytest.mark.parametrize("path", PAGES)
def test_desktop_menu_hides_and_shows_the_sidebar(site, path):
    base, b = site
    page, errors = open_page(b, base, path, DESKTOP)
    assert visible_buttons(page, "button.primary-toggle") == 1
    assert sidebar_right(page) > 200
    page.locator("button.primary-toggle").click()
    page.wait_for_function(
        "document.querySelector('#pst-primary-sidebar').getBoundingClientRect().right <= 0"
    )
    assert not is_open(page, DRAWER), "on the desktop ☰ should fold the sidebar, not pop it up"
    page.locator("button.primary-toggle").click()
    page.wait_for_function(
        "document.querySelector('#pst-primary-sidebar').getBoundingClientRect().right > 200"
    )
    assert not errors, errors
    page.close()


@pytest.mark.parametrize("size", [PHONE, DESKTOP], ids=["phone", "desktop"])
def test_one_search_box(site, size):
    base, b = site
    page, _ = open_page(b, base, PAGES[0], size)
    assert visible_buttons(page, "form.bd-search, button.search-button__button") == 1
    page.close()


def test_the_colour_mode_a_reader_chooses_holds_on_the_next_page(site):
    """Dark mode chosen with the theme's button stays on when a link leads to another page."""
    from site_walk import switch_mode

    base, b = site
    page, errors = open_page(b, base, PAGES[0], DESKTOP)
    assert page.evaluate("document.documentElement.dataset.theme") == "light"
    switch_mode(page, "dark")
    with page.expect_navigation():
        page.locator("a.reference.internal[href*='lagrange_equations']").first.click()
    assert page.url.endswith("lagrange_equations.html")
    assert page.evaluate("document.documentElement.dataset.theme") == "dark"
    assert not errors, errors
    page.close()


@pytest.mark.parametrize("size", [PHONE, DESKTOP], ids=["phone", "desktop"])
def test_screenshot_of_the_menu_opened(site, size):
    """☰ pressed on a chapter page, saved as _build/screenshots/{phone,desktop}/menu-open.png.

    The key pages themselves are saved by the site walk (tests/site_walk.py).
    """
    from conftest import ROOT

    base, b = site
    folder = ROOT / "_build" / "screenshots" / ("phone" if size == PHONE else "desktop")
    folder.mkdir(parents=True, exist_ok=True)
    page, errors = open_page(b, base, "book/coordinates.html", size)
    page.locator("button.primary-toggle").click()
    page.wait_for_timeout(400)
    page.screenshot(path=str(folder / "menu-open.png"))
    page.close()
    assert (folder / "menu-open.png").stat().st_size > 10_000 and not errors, errors
