"""Live views: a system that moves in the reader's browser, on the website and in JupyterLab.

:func:`live` turns a :class:`~lagrange_lib.system.System` into one self-contained HTML block:
sliders for its parameters and its start, play / pause / reset, the sketch animated on a
canvas, the coordinates' time series, and a readout of the energy function h and of its
drift. The motion is integrated in the browser by the runtime ``static/lagrange-live.js``
(Dormand–Prince 5(4) with dense output) from JavaScript that
:mod:`lagrange_lib.javascript` generates from the same M q̈ = F that ``System.simulate``
integrates, so the page's equations and the moving picture cannot disagree.

The block holds the runtime inline, so that it runs wherever a notebook's HTML output runs
(JupyterLab, a downloaded notebook); the website's build keeps one copy of the runtime in
its ``_static`` folder instead (the book's ``live_views`` extension). Every page with live
views offers ``window.lagrangeLive`` (see the README) for tests and scripted demonstrations.

>>> from lagrange_lib.catalogue import simple_pendulum
>>> view = live(simple_pendulum(), {"l": (0.25, 2, 1), "g": 9.81, "m": 1}, {"phi": 1.0},
...             id="pendulum")
>>> view.id, [s["name"] for s in view.settings["parameters"]]
('pendulum', ['g', 'l', 'm'])
"""

from __future__ import annotations

import hashlib
import html as html_lib
import json
import math
import re
import weakref
from collections.abc import Mapping
from functools import cache
from importlib import resources

import sympy as sp

from .errors import LagrangeError, StateError
from .javascript import JavaScriptModel, generate_javascript
from .numerics import bind_parameters
from .system import DEFAULT_STABILISATION, System
from .widgets import is_angle, slider_spec

__all__ = ["LiveView", "live", "runtime_source", "RUNTIME"]

#: The runtime's file, inside the package (the website serves it from ``_static``).
RUNTIME = "lagrange-live.js"
_ID = re.compile(r"^[a-z][a-z0-9-]{0,63}$")


@cache
def runtime_source() -> str:
    """The shared runtime of the live views (JavaScript, one copy per page)."""
    return (resources.files("lagrange_lib") / "static" / RUNTIME).read_text(encoding="utf-8")


def unicode_name(name: str, *, dot: bool = False) -> str:
    """A symbol's name as a reader sees it: 'phi1' → 'φ₁'; with ``dot``, 'φ̇₁'."""
    text = sp.pretty(sp.Symbol(name), use_unicode=True)
    return text[0] + "\u0307" + text[1:] if dot else text


class LiveView:
    """A live view's parts: its generated module, its settings and its HTML.

    ``id``: the view's name on its page (``window.lagrangeLive.get(id)``); ``model``: the
    :class:`~lagrange_lib.javascript.JavaScriptModel`; ``settings``: what the runtime reads
    (sliders, start, sketch, tolerances); ``html``: the block without the runtime (what a
    page with the runtime already loaded needs); ``_repr_html_`` adds the runtime.
    """

    def __init__(self, view_id: str, model: JavaScriptModel, settings: dict):
        self.id = view_id
        self.model = model
        self.settings = settings

    @property
    def html(self) -> str:
        """The view's block (its container, its settings as JSON, its generated module)."""
        settings = json.dumps(self.settings, separators=(",", ":")).replace("</", "<\\/")
        return (
            f'<div class="lagrange-live" id="lagrange-live-{self.id}" role="group" '
            f'aria-label="{html_lib.escape(self.settings["title"], quote=True)}">'
            "<p>This view runs its equations in the browser, with JavaScript.</p></div>\n"
            f'<script type="application/json" id="lagrange-live-{self.id}-settings">'
            f"{settings}</script>\n"
            "<script>(window.lagrangeLiveQueue = window.lagrangeLiveQueue || []).push("
            f'["{self.id}", {self.model.source}]);</script>\n'
        )

    def _repr_html_(self) -> str:
        return f"<script data-lagrange-runtime>\n{runtime_source()}</script>\n{self.html}"

    def _repr_mimebundle_(self, include=None, exclude=None):
        plain = (
            f"Live view '{self.id}': {self.settings['title']} It moves on the website and in "
            "JupyterLab."
        )
        return {"text/html": self._repr_html_(), "text/plain": plain}

    def __repr__(self) -> str:
        return f"LiveView({self.id!r}, coordinates {', '.join(self.model.names)})"


def _number(name: str, value, what: str, *, positive: bool = True) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise LagrangeError(f"live: {what} {name} = {value!r} is not a number.") from None
    if not math.isfinite(v) or (positive and not v > 0):
        raise LagrangeError(f"live: {what} {name} = {v} must be a finite positive number.")
    return v


def live(
    system: System,
    parameters: Mapping,
    initial: Mapping,
    *,
    id: str | None = None,
    title: str | None = None,
    description: str | None = None,
    window: float = 10.0,
    rtol: float = 1e-9,
    atol: float = 1e-9,
    twin: Mapping | None = None,
    duration: float | None = None,
    trail: bool = True,
    autoplay: bool = True,
) -> LiveView:
    """A view of ``system`` that integrates and draws its motion live in the browser.

    Parameters
    ----------
    system : System
        What moves; its sketch and view say how it is drawn.
    parameters : dict
        {name or symbol: value or (min, max[, value[, step]])}, one for every parameter,
        as for :func:`~lagrange_lib.widgets.explore`; each gets a slider.
    initial : dict
        The start, keyed as for :meth:`~lagrange_lib.system.System.initial_state`; every
        value given gets a slider, velocities left out start at 0 without one.
    id : str, optional
        The view's name on its page (lower-case letters, digits and hyphens); by default
        one made from the system and the settings.
    title, description : str, optional
        The view's accessible name, and the sentence that describes its drawing.
    window : float
        The seconds of history the time series shows.
    rtol, atol : float
        The integrator's tolerances (``set({rtol, atol})`` changes them in the page).
    twin : dict, optional
        {state name: offset}: a second motion started that far from the first, drawn
        beside it (two nearby starts of a chaotic system).
    duration : float, optional
        Stop the motion at this time (a machine that runs away, such as an Atwood machine);
        *Play* then starts it again from the start. By default it runs on.
    trail, autoplay : bool
        Draw the particles' recent path; start playing when the page opens (not for a
        reader who asked for reduced motion).

    Raises
    ------
    lagrange_lib.errors.LagrangeError
        For a slider range, tolerance, window, twin or id that cannot be used, a parameter
        missing or unknown, and (as its ``ParameterError``) a system JavaScript cannot
        express.
    """
    if not isinstance(system, System):
        raise LagrangeError(f"live shows a System, got {type(system).__name__}.")
    if not isinstance(parameters, Mapping) or not isinstance(initial, Mapping):
        raise LagrangeError("live: parameters and initial must be dicts (name → value or range).")
    sliders, values = _parameter_sliders(system, parameters)
    start_sliders, state = _start_sliders(system, initial)
    rtol, atol = (_number(k, v, "tolerance") for k, v in (("rtol", rtol), ("atol", atol)))
    if not (rtol < 1 and atol < 1):
        raise LagrangeError("live: the tolerances rtol and atol must be below 1.")
    model = _javascript(system)
    if system.constraints:  # the start is checked against the constraints as simulate does
        given = dict(zip(map(str, system.parameters), values, strict=True))
        system._check_start_on_constraints(given, state, 0.0)
    own = {str(p) for p in system.parameters}
    labels = [unicode_name(n) for n in model.names]
    coordinates = ", ".join(labels)
    settings = {
        "title": title or f"Live view of the motion in the coordinates {coordinates}.",
        "description": description
        or f"The system moving as the browser integrates its equations in {coordinates}.",
        "model": model.describe(),
        "labels": labels,
        "stateNames": list(system.state_names),
        "parameters": sliders,
        "initial": start_sliders,
        "state": [float(v) for v in state],
        # The stabilisation rate of constraints kept by multipliers: not a slider.
        "fixed": {p: DEFAULT_STABILISATION for p in model.parameters if p not in own},
        "window": _number("window", window, "the time window"),
        "rtol": rtol,
        "atol": atol,
        "twin": None if twin is None else _twin_offsets(system, twin),
        "duration": None if duration is None else _number("duration", duration, "the duration"),
        "trail": bool(trail),
        "autoplay": bool(autoplay),
        "sketch": _sketch_data(system),
    }
    if id is None:
        digest = hashlib.sha1((model.source + json.dumps(settings)).encode()).hexdigest()
        id = "view-" + digest[:10]
    if not isinstance(id, str) or not _ID.match(id):
        raise LagrangeError(
            f"live: the id {id!r} must start with a lower-case letter and hold only lower-case "
            "letters, digits and hyphens (at most 64)."
        )
    return LiveView(id, model, settings)


def _slider(name: str, label: str, spec, value: float, **extra) -> dict:
    """A slider's settings from slider_spec's (value, min, max, step)."""
    return {"name": name, **extra, "label": label, "min": spec[1], "max": spec[2],
            "step": spec[3], "value": value}  # fmt: skip


def _parameter_sliders(system: System, parameters: Mapping) -> tuple[list, list]:
    """The parameters' sliders (sorted by name) and their values, checked as for compile."""
    specs = {str(k): slider_spec(str(k), v) for k, v in parameters.items()}
    values = bind_parameters(system.parameters, {k: s[0] for k, s in specs.items()})
    sliders = [_slider(k, unicode_name(k), s, s[0]) for k, s in sorted(specs.items())]
    return sliders, values


def _start_sliders(system: System, initial: Mapping):
    """The sliders of the start (in the order of the state) and the start itself."""
    angles = {str(c.func): is_angle(system, c) for c in system.coordinates}
    starts = {}
    for key, v in initial.items():
        name = system.state_name(key)
        starts[name] = slider_spec(name, v, angle=angles.get(name, False))
    state = system.initial_state({k: s[0] for k, s in starts.items()})
    sliders = []
    for i, name in enumerate(system.state_names):
        if name in starts:
            label = unicode_name(name.removesuffix("_dot"), dot=name.endswith("_dot"))
            sliders.append(_slider(name, label, starts[name], float(state[i]), index=i))
    return sliders, state


def _twin_offsets(system: System, twin) -> list[float]:
    """The second motion's offsets from the start, one per state component."""
    if not isinstance(twin, Mapping):
        raise StateError(f"live: twin must be a dict of offsets by state name, got {twin!r}.")
    names = system.state_names
    offsets = [0.0] * len(names)
    for key, v in twin.items():
        name = system.state_name(key)
        if name not in names:
            raise StateError(f"live: twin offset for {name}; the state is {', '.join(names)}.")
        offsets[names.index(name)] = _number(name, v, "twin offset", positive=False)
    return offsets


def _sketch_data(system: System) -> dict:
    """The sketch as the runtime draws it: primitives by index into the drawn points."""
    layout, _, _ = system.drawn_points()
    return {
        "items": [prim.to_data(pts, sz) for prim, pts, sz in layout.items],
        "particles": list(layout.particles),
        "hidden": list(system.view.hide),
        "yDown": bool(system.view.y_down),
    }


def _javascript(system: System) -> JavaScriptModel:
    """The system's generated module, drawn in the plane of its view (made once per system)."""
    if system not in _GENERATED:
        _, points, sizes = system.drawn_points()
        a, b = system.view.axes_for(system.dimension)
        plane = [sp.Matrix([r[a], r[b]]) for r in points]
        _GENERATED[system] = generate_javascript(system.model_spec, plane, sizes, system.masses)
    return _GENERATED[system]


_GENERATED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
