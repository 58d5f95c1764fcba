"""The live views: JavaScript generated from a System, and the runtime that integrates it.

The fast tests check the generator and ``live`` on their own: what cannot be expressed in
JavaScript is refused with the library's error, and so is every setting that cannot be used.
The browser tests load a page made of live views into headless chromium and hold the
runtime to independent results: the generated right-hand side, h, (T, U) and the drawn points
against the Python code that ``System.compile`` generates, the integration against
``System.simulate`` (its own integrator, DOP853 in scipy), the energy balance of a forced
system against its closed-form dissipation, and a motion that blows up against the message
it must show. The site's own views are tested in test_site_live.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import sympy as sp
from browser import browser, serve

from lagrange_lib import Particle, System, catalogue, coordinates
from lagrange_lib.errors import LagrangeError, ParameterError, StateError
from lagrange_lib.javascript import generate_javascript
from lagrange_lib.live import live, runtime_source, unicode_name
from lagrange_lib.system import DEFAULT_STABILISATION


def pendulum_view(**options):
    return live(catalogue.simple_pendulum(), {"l": (0.25, 2.0, 1.0), "g": 9.81, "m": 1.0},
                {"phi": (0.05, 3.0, 1.0)}, **options)  # fmt: skip


# --- the generator and live(), without a browser -------------------------------------------


def test_an_undefined_function_is_refused_with_the_fix():
    with pytest.raises(ParameterError, match=r"undefined function.*U\(_?r\).*give them explicitly"):
        live(catalogue.central_force(), {"m": 1}, {"r": 1, "phi": 0})


def test_a_function_javascript_lacks_is_named():
    (x,) = coordinates("x")
    m = sp.Symbol("m", positive=True)
    bessel = System([Particle(m, sp.Matrix([x, 0]))], (x,), potential=sp.erf(x))
    with pytest.raises(ParameterError, match="JavaScript has no counterpart of erf"):
        live(bessel, {"m": 1}, {"x": 0.5})


def test_a_symbol_that_is_neither_coordinate_nor_parameter_is_named():
    pendulum = catalogue.simple_pendulum()
    spec = pendulum.model_spec
    stray = sp.Symbol("k")
    with pytest.raises(ParameterError, match=r"symbol\(s\) k are not coordinates or parameters"):
        generate_javascript(spec, [sp.Matrix([stray, 0])])


def test_points_must_lie_in_the_plane():
    spec = catalogue.simple_pendulum().model_spec
    with pytest.raises(ParameterError, match="2-component"):
        generate_javascript(spec, [sp.Matrix([0, 0, 0])])


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"id": "Pendulum 1"}, "the id 'Pendulum 1' must start with a lower-case letter"),
        ({"window": -1}, "the time window window = -1.0 must be a finite positive number"),
        ({"rtol": 2.0}, "tolerances rtol and atol must be below 1"),
        ({"atol": 0}, "tolerance atol = 0.0 must be a finite positive number"),
        ({"duration": float("nan")}, "duration duration = nan must be a finite positive"),
    ],
)
def test_unusable_settings_are_refused(options, message):
    with pytest.raises(LagrangeError, match=message):
        pendulum_view(**options)


def test_parameters_and_start_are_checked_as_for_compile():
    pendulum = catalogue.simple_pendulum()
    with pytest.raises(ParameterError, match="parameter m has no numeric value"):
        live(pendulum, {"l": 1, "g": 9.81}, {"phi": 1})
    with pytest.raises(ParameterError, match="unknown parameter"):
        live(pendulum, {"l": 1, "g": 9.81, "m": 1, "k": 2}, {"phi": 1})
    with pytest.raises(StateError, match="no initial value for the coordinate"):
        live(pendulum, {"l": 1, "g": 9.81, "m": 1}, {"phi_dot": 1})
    with pytest.raises(LagrangeError, match=r"slider phi: the value 4\.0 lies outside"):
        live(pendulum, {"l": 1, "g": 9.81, "m": 1}, {"phi": (0, 3, 4)})
    with pytest.raises(StateError, match="twin offset for psi"):
        pendulum_view(twin={"psi": 0.1})


def test_the_settings_describe_every_slider_and_the_sketch():
    view = pendulum_view(id="pendulum")
    s = view.settings
    assert [p["name"] for p in s["parameters"]] == ["g", "l", "m"]
    assert s["initial"] == [{"name": "phi", "index": 0, "label": "φ", "min": 0.05, "max": 3.0,
                             "step": (3.0 - 0.05) / 200, "value": 1.0}]  # fmt: skip
    assert s["state"] == [1.0, 0.0]
    assert [item["kind"] for item in s["sketch"]["items"]] == ["support", "rod"]
    assert s["sketch"]["yDown"] is True
    assert s["model"]["n"] == 1 and s["model"]["parameters"] == ["g", "l", "m"]
    # The block: its settings as JSON, its module, and (for a notebook) the runtime inline.
    html = view._repr_html_()
    assert html.startswith("<script data-lagrange-runtime>")
    assert runtime_source() in html and view.html in html
    assert view.model.source in view.html and "lagrange-live-pendulum-settings" in view.html
    bundle = view._repr_mimebundle_()
    assert "moves on the website" in bundle["text/plain"]


def test_labels_are_the_symbols_a_reader_sees():
    assert unicode_name("phi1") == "φ₁"
    assert unicode_name("theta", dot=True) == "θ\u0307"
    assert unicode_name("l0") == "l₀"


def test_the_settings_cannot_close_the_script_they_sit_in():
    view = pendulum_view(title="A pendulum </script><script>alert(1)</script>.")
    settings = view.html.split('-settings">', 1)[1].split("</script>", 1)[0]
    assert json.loads(settings)["title"].startswith("A pendulum </script>")


# --- the runtime in a browser ---------------------------------------------------------------

SYSTEMS = {
    # name: (system, parameters, start); together they take every path of the generator:
    # solved (n ≤ 3) and linear (n > 3), with and without work, rheonomic, 2-d and 3-d.
    "pendulum": (catalogue.simple_pendulum, {"m": 1.0, "l": 1.3, "g": 9.81}, [1.2, 0.3]),
    "damped": (catalogue.damped_pendulum, {"m": 1.0, "l": 1.0, "g": 9.81, "b": 0.4}, [1.0, 0.0]),
    "driven": (catalogue.driven_support_pendulum,
               {"m": 1.0, "l": 1.0, "g": 9.81, "a": 0.2, "omega": 3.0}, [0.4, 0.0]),
    "hoop": (catalogue.bead_on_rotating_hoop, {"m": 1.0, "R": 1.0, "g": 9.81, "omega": 4.0},
             [0.3, 0.0]),
    "two-body": (lambda: kepler(), {"m1": 1.0, "m2": 0.5, "k": 0.5},
                 [0.0, 0.0, 1.0, 0.0, 0.1, 0.0, 0.0, 1.0]),
    "chain": (lambda: catalogue.n_link_pendulum(4), None, [0.5, -0.3, 0.2, 0.1, 0, 0, 0, 0]),
    "kept-rod": (lambda: kept_rod(), {"m": 1.0, "l": 1.0, "g": 9.81}, [1.0, 0.8, 0.0, 0.5]),
}  # fmt: skip


def kepler() -> System:
    """The two-body problem with the attraction U = −k/r of its page."""
    r = coordinates("X Y r phi")[2]
    return catalogue.two_body(potential=-sp.Symbol("k", positive=True) / r)


def kept_rod() -> System:
    """The pendulum in (r, φ) with its rod r − l = 0 kept by a multiplier (stabilised)."""
    r, phi = coordinates("r phi")
    m, l, g = sp.symbols("m l g", positive=True)
    bob = sp.Matrix([r * sp.sin(phi), r * sp.cos(phi)])
    return System([Particle(m, bob)], (r, phi), -m * g * bob[1], constraints=[r - l])


def _system(name):
    build, params, start = SYSTEMS[name]
    system = build()
    if params is None:
        params = {str(p): (9.81 if str(p) == "g" else 1.0 + 0.1 * i)
                  for i, p in enumerate(system.parameters)}  # fmt: skip
    return system, params, np.array(start, dtype=float)


def _view(name, **options):
    system, params, start = _system(name)
    names = system.state_names
    initial = {n: float(v) for n, v in zip(names, start, strict=True)}
    return live(system, params, initial, id=name, autoplay=False, **options)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    """A page holding one live view per system of SYSTEMS, plus one that blows up."""
    folder = tmp_path_factory.mktemp("live")
    # U = −k/√r: the particle falls into r = 0, where U and the force have no real value.
    falling = catalogue.central_force(-sp.Symbol("k", positive=True) / sp.sqrt(coordinates("r")[0]))
    blocks = [_view(name)._repr_html_() for name in SYSTEMS]
    blocks.append(
        live(falling, {"m": 1.0, "k": 1.0}, {"r": 1.0, "phi": 0.0}, id="falling",
             autoplay=False).html
    )  # fmt: skip
    # Two free bodies started on top of each other: M = diag(M, M, μ, μ r²) is singular at
    # r = 0, and with four coordinates the runtime meets it in its linear solve.
    free = catalogue.two_body(potential=0)
    blocks.append(
        live(free, {"m1": 1.0, "m2": 1.0}, {"X": 0, "Y": 0, "r": (0.0, 1.0, 0.0), "phi": 0},
             id="singular", autoplay=False).html
    )  # fmt: skip
    # The generated factories, also as globals, so that the test can call them directly.
    direct = "".join(
        f"<script>window['factory-{name}'] = {_view(name).model.source};</script>\n"
        for name in SYSTEMS
    )
    (folder / "index.html").write_text(
        "<!doctype html><html lang='en'><head><meta charset='utf-8'><title>Live views</title>"
        "<link rel='icon' href='data:,'>"
        "</head><body><main>" + "\n".join(blocks) + direct + "</main></body></html>"
    )
    with serve(folder) as url, browser() as b:
        tab = b.new_page(viewport={"width": 1100, "height": 900})
        errors: list[str] = []
        tab.on("pageerror", lambda e: errors.append(str(e)))
        tab.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        tab.goto(url + "/index.html")
        tab.wait_for_function("window.lagrangeLive && window.lagrangeLive.ids().length > 6")
        yield tab, errors


slow = pytest.mark.slow


@slow
@pytest.mark.parametrize("name", list(SYSTEMS))
def test_the_generated_functions_agree_with_the_python_ones(page, name):
    tab, errors = page
    system, params, _ = _system(name)
    model = system.compile(params)
    rng = np.random.default_rng(3)
    n = system.dof
    states = rng.uniform(-1.5, 1.5, size=(6, 2 * n))
    if name == "two-body":
        states[:, 2] = rng.uniform(0.5, 2.0, size=6)  # r > 0
    times = rng.uniform(0, 3, size=6)
    # The generated factory takes the model's parameters: a system with constraints kept by
    # multipliers has the stabilisation rate last, which compile() sets to its default.
    values = [params.get(p, DEFAULT_STABILISATION) for p in _view(name).model.parameters]
    got = tab.evaluate(
        """([name, values, states, times, work]) => {
            const lib = {solve: function (M, F, n, out, offset) {
              // Cramer-free Gaussian elimination, written here apart from the runtime's
              const A = Array.from({length: n}, (_, i) => Array.from(M.slice(i * n, i * n + n)));
              const b = Array.from(F);
              for (let k = 0; k < n; k++) for (let i = k + 1; i < n; i++) {
                const f = A[i][k] / A[k][k];
                for (let j = k; j < n; j++) A[i][j] -= f * A[k][j];
                b[i] -= f * b[k];
              }
              for (let i = n - 1; i >= 0; i--) {
                let s = b[i];
                for (let j = i + 1; j < n; j++) s -= A[i][j] * out[offset + j];
                out[offset + i] = s / A[i][i];
              }
            }};
            const fns = window['factory-' + name].apply(null, [lib].concat(values));
            return states.map((y, k) => {
              const out = new Float64Array(y.length + (work ? 1 : 0)), tu = new Float64Array(2);
              const pts = new Float64Array(64);
              fns.rhs(times[k], y, out); fns.scale(times[k], y, tu); fns.points(times[k], y, pts);
              return {rhs: Array.from(out), h: fns.energy(times[k], y), tu: Array.from(tu),
                      points: Array.from(pts)};
            });
        }""",
        [name, values, states.tolist(), times.tolist(), model.code.has_work],
    )
    layout, points_of, _ = system.drawing(params)
    a, b = system.view.axes_for(system.dimension)
    for k, (y, time) in enumerate(zip(states, times, strict=True)):
        expected = model.rhs(time, y)
        assert np.allclose(got[k]["rhs"][: 2 * n], expected, rtol=1e-12, atol=1e-12)
        if model.code.has_work:
            assert np.isclose(got[k]["rhs"][-1], model.power(y, time), rtol=1e-12, atol=1e-12)
        assert np.isclose(got[k]["h"], model.energy(y, time), rtol=1e-12, atol=1e-12)
        assert np.allclose(got[k]["tu"], model.energy_scale(y, time), rtol=1e-12, atol=1e-12)
        drawn = points_of(y[:n, None], np.array([time]))[0][:, [a, b]].ravel()
        assert np.allclose(got[k]["points"][: drawn.size], drawn, rtol=1e-12, atol=1e-12)
    assert not errors


@slow
@pytest.mark.parametrize("name", list(SYSTEMS))
def test_the_browser_integrates_as_simulate_does(page, name):
    tab, errors = page
    system, params, start = _system(name)
    end = 6.0
    got = tab.evaluate(
        """([name, state, end]) => { const v = lagrangeLive.get(name);
            v.set({state: state, rtol: 1e-10, atol: 1e-10}); const out = v.advance(end);
            return {state: out.state, t: out.t, h: v.energy(), drift: v.drift()}; }""",
        [name, start.tolist(), end],
    )
    run = system.simulate(params, start, (0, end), rtol=1e-10, atol=1e-10)
    final = run.y[:, -1]
    assert got["t"] == end
    assert np.max(np.abs(np.array(got["state"]) - final)) <= 1e-6 * max(1.0, np.max(np.abs(final)))
    assert np.isclose(got["h"], run.energy[-1], rtol=1e-6, atol=1e-8)
    # The drift is measured as Trajectory.energy_drift is (the balance with the work of the
    # forces): at these tolerances both are far below the work itself.
    assert got["drift"] < 1e-7 and run.energy_drift < 1e-7
    assert not errors


@slow
def test_the_damped_pendulum_loses_what_its_drag_dissipates(page):
    tab, _ = page
    system, params, start = _system("damped")
    got = tab.evaluate(
        """(state) => { const v = lagrangeLive.get('damped');
            v.set({state: state}); const h0 = v.energy(); v.advance(8);
            return {h0: h0, h: v.energy(), drift: v.drift()}; }""",
        start.tolist(),
    )
    # Dissipation by hand, dh/dt = −b l² φ̇², integrated along scipy's own motion.
    run = system.simulate(params, start, (0, 8), t_eval=np.linspace(0, 8, 8001))
    rate = -params["b"] * params["l"] ** 2 * run.qdot[0] ** 2
    lost = np.sum((rate[1:] + rate[:-1]) / 2 * np.diff(run.t))
    assert got["h"] - got["h0"] == pytest.approx(lost, rel=1e-5)
    assert got["h"] < got["h0"] - 1.0  # the drag takes a good part of the energy
    assert got["drift"] < 1e-8  # because the balance counts the work of the drag


@slow
def test_a_motion_that_blows_up_stops_with_a_message(page):
    tab, errors = page
    falling = tab.locator("#lagrange-live-falling")
    message = falling.locator(".ll-message")
    assert message.inner_text() == ""
    outcome = tab.evaluate(
        """() => { const v = lagrangeLive.get('falling');
            try { v.advance(5); return 'no error'; } catch (e) { return e.message; } }"""
    )
    assert outcome != "no error", outcome  # it falls into r = 0 in less than 5 s
    assert message.is_visible()
    assert "The motion stopped" in message.inner_text() and "Reset" in message.inner_text()
    # The play button does not restart a failed motion; the canvas still shows the system.
    falling.get_by_role("button", name="Play").click()
    assert falling.get_by_role("button", name="Play").get_attribute("aria-pressed") == "false"
    drawn = tab.evaluate(
        """() => { const c = document.querySelector('#lagrange-live-falling canvas');
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            let colours = new Set(); for (let i = 0; i < d.length; i += 4 * 97)
              colours.add(d[i] + ',' + d[i + 1] + ',' + d[i + 2]); return colours.size; }"""
    )
    assert drawn > 1
    assert not errors


@slow
def test_a_singular_mass_matrix_is_said_on_the_view(page):
    tab, errors = page
    message = tab.locator("#lagrange-live-singular .ll-message")
    assert message.is_visible()
    assert "the mass matrix is singular" in message.inner_text()
    # Moving the bodies apart with the r slider gives a motion again.
    slider = tab.locator("#singular-s-r")
    slider.focus()
    for _ in range(20):
        slider.press("ArrowRight")
    assert message.inner_text() == ""
    out = tab.evaluate("lagrangeLive.get('singular').advance(1)")
    assert out["t"] == 1 and all(np.isfinite(out["state"]))
    assert not errors


@slow
def test_the_interface_refuses_what_a_slider_could_not_do(page):
    tab, _ = page
    messages = tab.evaluate(
        """() => { const v = lagrangeLive.get('pendulum'), out = [];
            for (const bad of [{parameters: {l: 100}}, {parameters: {k: 1}}, {state: [1]},
                               {rtol: 0}, {speed: 2}]) {
              try { v.set(bad); out.push('accepted'); } catch (e) { out.push(e.message); }
            }
            try { v.advance(-1); out.push('accepted'); } catch (e) { out.push(e.message); }
            try { lagrangeLive.get('nothing'); out.push('accepted'); }
            catch (e) { out.push(e.message); }
            return out; }"""
    )
    assert "parameter l = 100 is outside its slider's range" in messages[0]
    assert "unknown parameter k" in messages[1]
    assert "a state is 2 finite numbers [phi, phi_dot]" in messages[2]
    assert "rtol must be a number in (0, 1)" in messages[3]
    assert "set() takes parameters, state, rtol, atol; got speed" in messages[4]
    assert "advance(seconds) takes a finite number" in messages[5]
    assert "no live view nothing" in messages[6]
    # A slider driven by the keyboard stops at the end of its range.
    slider = tab.locator("#pendulum-p-l")
    slider.focus()
    for _ in range(250):
        slider.press("ArrowRight")
    top = 4 * SYSTEMS["pendulum"][1]["l"]  # the range made for a slider given as a number
    assert float(slider.input_value()) == pytest.approx(top)
    assert tab.evaluate("lagrangeLive.get('pendulum').parameters.l") == pytest.approx(top)
