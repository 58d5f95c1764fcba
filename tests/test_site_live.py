"""The live views on the built website, in headless chromium, offline.

Every live view on the site is found in the built pages and driven through the page's own
interface, ``window.lagrangeLive``: with its default parameters and start, 10 s integrated
in the browser at rtol = atol = 1e-10 must agree with ``System.simulate`` (scipy's DOP853)
on the same system to 1e-6, the system being built here from the catalogue (or by hand, as
its page builds it), not read from the page. The double pendulum released at rest from
(π/2, π/2) must keep its energy drift below 1e-8 over 20 s. A reader's use is checked on the
pendulum's page, on the full site and on the student edition: a slider moved with the
keyboard changes the state and the canvas, play and pause work, the page logs no error and
asks no other host for anything.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from browser import browser, serve

from lagrange_lib import Particle, Rod, Support, System, Track, View, catalogue, coordinates, t

pytestmark = pytest.mark.slow

VIEW = re.compile(r'id="lagrange-live-([a-z0-9-]+)-settings"')


def kepler() -> System:
    """The two bodies of their page, attracting each other with U = −k/r."""
    r = coordinates("X Y r phi")[2]
    return catalogue.two_body(potential=-sp.Symbol("k", positive=True) / r)


def kapitza() -> System:
    """The pendulum on a pivot shaken vertically, y_P = a cos ωt (y down), as its page has it."""
    (phi,) = coordinates("phi")
    m, l, g, a, w = sp.symbols("m l g a omega", positive=True)
    pivot = sp.Matrix([0, a * sp.cos(w * t)])
    bob = pivot + sp.Matrix([l * sp.sin(phi), l * sp.cos(phi)])
    return System(
        [Particle(m, bob)],
        (phi,),
        potential=-m * g * bob[1],
        sketch=[Track((0, -a), (0, a)), Support(pivot), Rod(pivot, 0)],
        view=View(axes=(0, 1), y_down=True),
    )


#: Each live view of the site and the system it must integrate.
ORACLES = {
    "pendulum": catalogue.simple_pendulum,
    "double-pendulum": catalogue.double_pendulum,
    "double-pendulum-twins": catalogue.double_pendulum,
    "spring": catalogue.vertical_spring,
    "two-body": kepler,
    "atwood": catalogue.atwood_machine,
    "hoop": catalogue.bead_on_rotating_hoop,
    "turning-hoop": catalogue.bead_on_rotating_hoop,
    "kapitza": kapitza,
}
#: Starts other than the view's own, where its own is chaotic: over 10 s a chaotic motion
#: multiplies any difference by about e^12, so two correct integrations part by more than 1e-6.
STARTS = {
    "double-pendulum": [1.0, 0.5, 0.0, 0.0],
    "double-pendulum-twins": [1.0, 0.5, 0.0, 0.0],
}


def pages_with_views(html: Path) -> dict[str, list[str]]:
    """{page path: [view ids]} for every built page that holds a live view."""
    found = {}
    for page in sorted(html.rglob("*.html")):
        ids = VIEW.findall(page.read_text(encoding="utf-8"))
        if ids:
            found[str(page.relative_to(html))] = ids
    return found


def open_page(b, url):
    """A page loaded with its problems recorded: errors, and requests to any other host."""
    page = b.new_page(viewport={"width": 1280, "height": 900})
    problems: list[str] = []
    base = url.split("/", 3)[:3]
    page.on("pageerror", lambda e: problems.append(f"error: {e}"))
    page.on(
        "console", lambda m: problems.append(f"console: {m.text}") if m.type == "error" else None
    )
    page.on(
        "request",
        lambda r: (
            None
            if r.url.startswith("/".join(base)) or r.url.startswith("data:")
            else problems.append(f"request to another host: {r.url}")
        ),
    )
    page.goto(url)
    page.wait_for_function("window.lagrangeLive && window.lagrangeLive.ids().length > 0")
    return page, problems


def test_every_view_has_an_oracle_and_every_interactive_page_a_view(built_site):
    found = pages_with_views(built_site)
    ids = [i for views in found.values() for i in views]
    assert sorted(ids) == sorted(ORACLES), found
    interactive = {p.name for p in (built_site / "book" / "interactive").glob("*.html")}
    assert {Path(p).name for p in found if "/interactive/" in p} == interactive - {"index.html"}
    assert any("constraints" in p for p in found) and any("moving_support" in p for p in found)
    # One runtime per page, from _static; no inline copy; each view adds at most 30 kB.
    runtime = (built_site / "_static" / "lagrange-live.js").stat().st_size
    assert runtime <= 40_000
    for path in found:
        text = (built_site / path).read_text(encoding="utf-8")
        assert "data-lagrange-runtime" not in text
        assert text.count("_static/lagrange-live.js") == 1
        for block in re.findall(r'<div class="lagrange-live".*?\]\);</script>', text, re.S):
            assert len(block.encode()) <= 30_000


def _agreement(page, view_id: str):
    settings = json.loads(page.locator(f"#lagrange-live-{view_id}-settings").text_content())
    parameters = {p["name"]: p["value"] for p in settings["parameters"]}
    start = STARTS.get(view_id, settings["state"])
    got = page.evaluate(
        """([id, state]) => { const v = lagrangeLive.get(id); v.pause();
            v.set({state: state, rtol: 1e-10, atol: 1e-10});
            const out = v.advance(10); return {t: out.t, state: out.state, drift: v.drift()}; }""",
        [view_id, start],
    )
    system = ORACLES[view_id]()
    assert sorted(parameters) == sorted(map(str, system.parameters))
    assert settings["stateNames"] == list(system.state_names)
    run = system.simulate(parameters, start, (0, 10), rtol=1e-10, atol=1e-10)
    final = run.y[:, -1]
    error = np.max(np.abs(np.array(got["state"]) - final)) / max(1.0, np.max(np.abs(final)))
    return got, run, error


def test_every_view_agrees_with_simulate(built_site):
    found = pages_with_views(built_site)
    report = []
    with serve(built_site) as url, browser() as b:
        for path, ids in found.items():
            page, problems = open_page(b, f"{url}/{path}")
            for view_id in ids:
                got, run, error = _agreement(page, view_id)
                report.append(f"{view_id}: relative error {error:.1e}, drift {got['drift']:.1e}")
                assert got["t"] == 10
                assert error <= 1e-6, (view_id, error)
                assert got["drift"] < 1e-7 and run.energy_drift < 1e-7
            assert not problems, problems
            page.close()
    print("\n" + "\n".join(report))


def test_the_double_pendulum_keeps_its_energy_in_the_browser(built_site):
    with serve(built_site) as url, browser() as b:
        page, problems = open_page(b, f"{url}/book/interactive/double_pendulum.html")
        got = page.evaluate(
            """() => { const v = lagrangeLive.get('double-pendulum'); v.pause();
                v.set({parameters: {m1: 1, m2: 1, l1: 1, l2: 1, g: 9.81},
                       state: [Math.PI / 2, Math.PI / 2, 0, 0], rtol: 1e-10, atol: 1e-10});
                const h0 = v.energy(); v.advance(20);
                return {drift: v.drift(), h0: h0, h: v.energy()}; }"""
        )
        # h at the start by hand: both masses level with the pivot, at rest, so h = U = 0.
        assert abs(got["h0"]) < 1e-12
        assert abs(got["drift"]) <= 1e-8 and abs(got["h"] - got["h0"]) < 1e-7
        assert not problems, problems


def _canvas_signature(page, view_id):
    return page.evaluate(
        """(id) => { const c = document.querySelector('#lagrange-live-' + id + ' canvas');
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            let h = 0; for (let i = 0; i < d.length; i += 7) h = (h * 31 + d[i]) >>> 0;
            return h; }""",
        view_id,
    )


def _reader_uses_the_pendulum(site: Path):
    with serve(site) as url, browser() as b:
        page, problems = open_page(b, f"{url}/book/interactive/pendulum.html")
        view = page.locator("#lagrange-live-pendulum")
        view.scroll_into_view_if_needed()
        button = view.get_by_role("button", name=re.compile("^(Play|Pause)$"))
        if button.get_attribute("aria-pressed") == "true":
            button.click()  # it plays on opening; hold it
        assert button.get_attribute("aria-pressed") == "false"
        still = page.evaluate("lagrangeLive.get('pendulum').t")
        page.wait_for_timeout(300)
        assert page.evaluate("lagrangeLive.get('pendulum').t") == still  # paused: time stands
        before = _canvas_signature(page, "pendulum")
        slider = view.get_by_label("φ", exact=True)
        slider.focus()
        for _ in range(10):
            page.keyboard.press("ArrowRight")
        state = page.evaluate("lagrangeLive.get('pendulum').advance(0).state")
        moved = float(slider.input_value())
        assert moved > 1.0 + 8 * float(slider.get_attribute("step"))  # ten steps up, on its grid
        assert state == [moved, 0.0]  # the new start, from rest
        assert page.evaluate("lagrangeLive.get('pendulum').t") == 0.0  # a new start, at t = 0
        assert _canvas_signature(page, "pendulum") != before
        button.click()  # play
        page.wait_for_timeout(500)
        assert page.evaluate("lagrangeLive.get('pendulum').t") > 0.2
        button.click()  # pause
        held = page.evaluate("lagrangeLive.get('pendulum').t")
        page.wait_for_timeout(300)
        assert page.evaluate("lagrangeLive.get('pendulum').t") == held
        assert not problems, problems


def test_a_reader_moves_the_pendulum_on_the_website(built_site):
    _reader_uses_the_pendulum(built_site)


def test_the_views_follow_the_dark_mode(built_site):
    with serve(built_site) as url, browser() as b:
        page, problems = open_page(b, f"{url}/book/interactive/spring.html")
        corner = """() => { const c = document.querySelector('#lagrange-live-spring canvas');
            lagrangeLive.get('spring').draw();
            return Array.from(c.getContext('2d').getImageData(1, 1, 1, 1).data.slice(0, 3)); }"""
        page.evaluate("document.documentElement.dataset.theme = 'light'")
        light = page.evaluate(corner)
        page.evaluate("document.documentElement.dataset.theme = 'dark'")
        dark = page.evaluate(corner)
        assert sum(light) > 600 and sum(dark) < 150, (light, dark)  # white, then near black
        assert not problems, problems


def test_a_reader_moves_the_pendulum_in_the_student_edition(student_site):
    _reader_uses_the_pendulum(student_site)


def test_a_view_in_a_closed_solution_waits_until_it_is_opened(built_site):
    with serve(built_site) as url, browser() as b:
        page, problems = open_page(b, f"{url}/book/applications/exercises_moving_support.html")
        view = page.locator("#lagrange-live-kapitza")
        page.wait_for_timeout(600)
        assert not view.is_visible()
        assert page.evaluate("lagrangeLive.get('kapitza').t") == 0  # plays, but off screen
        solution = view.locator("xpath=ancestor::div[contains(@class,'solution')][1]")
        solution.locator(".toggle-button").click()
        view.locator("canvas").first.scroll_into_view_if_needed()
        page.wait_for_function("lagrangeLive.get('kapitza').t > 0.2", timeout=10_000)
        width = view.locator("canvas").first.bounding_box()["width"]
        assert width > 150  # sized when it appeared, not at its hidden size
        assert not problems, problems
