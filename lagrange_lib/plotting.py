"""Figures and animations drawn from a System, so that a figure and its equations cannot disagree.

A system carries a sketch (:mod:`lagrange_lib.sketch`): rods, springs, ropes, pulleys and
supports whose points are particles, fixed points or points moving with the coordinates.
Every drawing evaluates those points with the system's own generated code
(:meth:`~lagrange_lib.system.System.drawing`), and each primitive draws itself on the
matplotlib pen of this module.
"""

from __future__ import annotations

import base64
import contextlib
import io
import re
import sys
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from matplotlib import animation as mpl_animation

from .coordinates import tex_name
from .errors import LagrangeError
from .numerics import bind_parameters

__all__ = [
    "STYLE",
    "book_style",
    "text_metadata",
    "ConfigurationDrawing",
    "draw_configuration",
    "plot_time_series",
    "plot_phase_portrait",
    "plot_energy",
    "animate",
    "animation_html",
    "AnimationDisplay",
    "AnimationTooLarge",
]

#: The book's shared figure style.
STYLE = {
    "rod": {"color": "#444444", "linewidth": 2.2, "solid_capstyle": "round", "zorder": 2},
    "rope": {"color": "#8c6d31", "linewidth": 1.2, "zorder": 1},
    "spring": {"color": "#2f6f3e", "linewidth": 1.4, "zorder": 2},
    "track": {"color": "#999999", "linewidth": 1.0, "linestyle": "--", "zorder": 0},
    "circle": {"color": "#999999", "linewidth": 1.2, "fill": False, "zorder": 0},
    "pulley": {"facecolor": "#dddddd", "edgecolor": "#555555", "linewidth": 1.2, "zorder": 3},
    "mass": {"color": "#1f77b4", "edgecolors": "#0b3c5d", "zorder": 4},
    "support": {"color": "#222222", "marker": "^", "markersize": 9, "zorder": 5},
    "trace": {"color": "#d62728", "linewidth": 0.9, "alpha": 0.6, "zorder": 1},
}

_RC: dict[str, Any] = {
    "figure.dpi": 100,
    "savefig.dpi": 100,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "font.size": 10,
    "axes.titlesize": 10,
    "legend.frameon": False,
    "figure.facecolor": "white",
    "axes.facecolor": "white",
}


#: The PNG text keys under which a figure records its smallest text and its resolution, so that
#: the size of its text on a page can be computed from the image alone (see text_metadata).
TEXT_KEY = "lagrange_lib:smallest-text-pt"
DPI_KEY = "lagrange_lib:dpi"


def text_metadata(fig, dpi: float | None = None) -> dict[str, str]:
    """PNG text chunks for a figure: its smallest visible text in points, and its dpi.

    The text of a figure saved at ``dpi`` is ``pt * dpi / 72`` pixels tall in the image; a
    page that shows the image at a width ``w`` of its natural width ``W`` shows it at
    ``pt * dpi / 72 * w / W`` CSS pixels. The figure knows its fonts; the page only knows its
    layout: these two chunks carry the first to the second.

    >>> fig, ax = plt.subplots(figsize=(2, 2), dpi=80)
    >>> _ = ax.set_title("a", fontsize=12); _ = ax.tick_params(labelsize=7)
    >>> text_metadata(fig)
    {'lagrange_lib:smallest-text-pt': '7', 'lagrange_lib:dpi': '80'}
    >>> plt.close(fig)
    """
    fig.draw_without_rendering()  # tick labels get their text when the figure is drawn
    sizes = [
        text.get_fontsize()
        for text in fig.findobj(mpl.text.Text)
        if text.get_visible() and text.get_text().strip() and text.figure is fig
    ]
    smallest = min(sizes) if sizes else 0
    return {TEXT_KEY: f"{smallest:g}", DPI_KEY: f"{fig.dpi if dpi is None else dpi:g}"}


def _png_with_text_sizes(fig) -> str | None:
    """A notebook's PNG of a figure, made as the inline backend makes it, with text_metadata.

    Like the inline backend: nothing for an empty figure, the figure's own dpi and colours,
    ``bbox_inches="tight"``, base64 text; stored as an indexed PNG of 256 colours.
    """
    if not fig.axes and not fig.lines:
        return None
    from PIL import Image

    metadata = text_metadata(fig)
    buffer = io.BytesIO()
    fig.canvas.print_figure(
        buffer,
        format="png",
        dpi=fig.dpi,
        facecolor=fig.get_facecolor(),
        edgecolor=fig.get_edgecolor(),
        bbox_inches="tight",
        metadata=metadata,
    )
    # A figure of lines and text needs few colours: stored indexed (256), it weighs about a
    # third of the full-colour PNG, and the page loads that much less.
    buffer.seek(0)
    indexed = _palette_png(Image.open(buffer), metadata, colors=256)
    return indexed.removeprefix("data:image/png;base64,")


def _record_text_sizes() -> None:
    """In a notebook, draw every figure's PNG with its smallest text size and dpi recorded.

    The notebook's shell is the one the kernel already runs: it is looked up, not imported
    (IPython stays a dependency of the widgets floor), and outside IPython nothing happens.
    """
    shell_module = sys.modules.get("IPython")
    shell = shell_module.get_ipython() if shell_module is not None else None
    if shell is None:
        return
    # The inline backend installs its own PNG maker when it loads (at a notebook's first
    # figure): load it now, so that ours comes after it.
    load_backend = getattr(plt, "_get_backend_mod", None)
    if load_backend is not None:
        load_backend()
    formatter = shell.display_formatter.formatters["image/png"]
    formatter.for_type(mpl.figure.Figure, _png_with_text_sizes)


@contextlib.contextmanager
def book_style():
    """The shared, clean style of the book's figures (white background, readable in dark mode).

    Only the style keys are set and restored. (``matplotlib.rc_context`` would also restore
    the backend and interactive mode, and in a notebook that stops later figures from
    being shown.) In a notebook, figures from then on carry their smallest text size and dpi
    in their PNG (:func:`text_metadata`), so that the site's tests can check how large their
    text is on the page.
    """
    plt.get_backend()  # settle the backend before anything is changed
    _record_text_sizes()
    params: dict[str, Any] = mpl.rcParams  # type: ignore[assignment]
    saved = {key: params[key] for key in _RC}
    params.update(_RC)
    try:
        yield
    finally:
        params.update(saved)


# --- drawing a sketch -------------------------------------------------------------------


class _MatplotlibPen:
    """The pen the sketch primitives draw on: artists made on the first frame, moved after."""

    def __init__(self, ax, axes: tuple[int, int]):
        self.ax, self.axes = ax, axes
        self.artists: list = []
        self._next = 0

    def start(self):
        self._next = 0

    def _artist(self, make):
        if self._next == len(self.artists):
            self.artists.append(make())
        artist = self.artists[self._next]
        self._next += 1
        return artist

    def line(self, style, points):
        points = np.asarray(points)
        artist = self._artist(lambda: self.ax.plot([], [], **STYLE[style])[0])
        artist.set_data(points[:, 0], points[:, 1])

    def circle(self, style, centre, radius):
        def make():
            patch = mpl.patches.Circle((0, 0), radius, **STYLE[style])
            self.ax.add_patch(patch)
            return patch

        artist = self._artist(make)
        artist.center = (float(centre[0]), float(centre[1]))
        artist.set_radius(float(radius))

    def marker(self, style, point):
        artist = self._artist(lambda: self.ax.plot([], [], linestyle="none", **STYLE[style])[0])
        artist.set_data([point[0]], [point[1]])


class ConfigurationDrawing:
    """The artists of one configuration drawing over states q (n, m); update(i) shows state i."""

    def __init__(self, system, parameters, q, times, ax, labels=None, trace=False):
        self.system, self.ax = system, ax
        self.axes = system.view.axes_for(system.dimension)
        self.y_down = system.view.y_down
        self.pen = _MatplotlibPen(ax, self.axes)
        self._states(parameters, q, times)
        N = len(system.particles)
        masses = np.array([float(sp.sympify(m).subs(self._values)) for m in system.masses])
        self.hidden = set(system.view.hide)
        self.sizes = 40 + 110 * (masses / masses.max()) ** (2 / 3)
        self.mass_artist = ax.scatter(np.zeros(N), np.zeros(N), s=self.sizes, **STYLE["mass"])
        self.labels = []
        for i in range(N):
            text = labels[i] if labels is not None else f"$m_{{{i + 1}}}$"
            if text and i not in self.hidden:
                self.labels.append(
                    ax.annotate(text, (0, 0), xytext=(7, -3), textcoords="offset points")
                )
            else:
                self.labels.append(None)
        self.trace_artists = []
        if trace:
            for _ in range(N):
                (line,) = ax.plot([], [], **STYLE["trace"])
                self.trace_artists.append(line)
        self._frame_limits()
        self.update(0)

    def _states(self, parameters, q, times):
        system = self.system
        values = bind_parameters(system.parameters, parameters)
        self._values = dict(zip(system.parameters, values, strict=True))
        self.layout, points, self.radii = system.drawing(parameters)
        q = np.atleast_2d(np.asarray(q, dtype=float))
        if q.shape[0] != system.dof:
            q = q.T
        self.q = q
        self.times = np.broadcast_to(np.asarray(times, dtype=float), (q.shape[1],))
        a, b = self.axes
        self.points = points(q, self.times)[..., [a, b]]  # (m, N + P, 2) in the view's plane
        self.positions = self.points[:, list(self.layout.particles), :]

    def set_states(self, parameters, q, times):
        """Show new states (and parameter values) with the same artists; returns them."""
        self._states(parameters, q, times)
        self._frame_limits()
        return self.update(0)

    def _frame_limits(self):
        clouds = [self.points.reshape(-1, 2)]
        for _, points, sizes in self.layout.items:
            if sizes:  # a circle: its centre is its first point, its radius its first size
                centre, radius = self.points[:, points[0], :], self.radii[sizes[0]]
                clouds += [centre + radius, centre - radius]
        cloud = np.vstack(clouds)
        x, y = cloud[:, 0], cloud[:, 1]
        cx, cy = (x.max() + x.min()) / 2, (y.max() + y.min()) / 2
        half = max(x.max() - x.min(), y.max() - y.min()) / 2 * 1.15 + 0.05
        self.ax.set_xlim(cx - half, cx + half)
        if self.y_down:
            self.ax.set_ylim(cy + half, cy - half)
        else:
            self.ax.set_ylim(cy - half, cy + half)
        self.ax.set_aspect("equal")
        names = "xyz"
        self.ax.set_xlabel(f"${names[self.axes[0]]}$")
        label = names[self.axes[1]]
        self.ax.set_ylabel(f"${label}$ (downward)" if self.y_down else f"${label}$")

    def update(self, i):
        """Show state i; returns the artists (for matplotlib's animation)."""
        self.pen.start()
        frame = self.points[i]
        for primitive, points, sizes in self.layout.items:
            primitive.draw(self.pen, [frame[k] for k in points], self.radii[list(sizes)])
        x, y = self.positions[i, :, 0], self.positions[i, :, 1]
        self.mass_artist.set_offsets(np.column_stack([x, y]))
        if self.hidden:
            alpha = [0.0 if k in self.hidden else 1.0 for k in range(len(x))]
            self.mass_artist.set_alpha(alpha)
        for label, xx, yy in zip(self.labels, x, y, strict=True):
            if label is not None:
                label.xy = (xx, yy)
        for k, line in enumerate(self.trace_artists):
            line.set_data(self.positions[: i + 1, k, 0], self.positions[: i + 1, k, 1])
        return [*self.pen.artists, self.mass_artist, *self.trace_artists]


def draw_configuration(
    system,
    parameters: Mapping,
    q: Sequence[float],
    *,
    ax=None,
    time: float = 0.0,
    labels: Sequence[str] | None = None,
):
    """Draw the system at the configuration q (and time) from its own transformation relations.

    Uses the system's sketch (rods, springs, ropes, pulleys, supports) when it has one,
    and otherwise a chain of rods from the origin through the particles. Returns the Axes.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(4, 4))
    states = np.asarray(q, dtype=float).reshape(system.dof, 1)
    ConfigurationDrawing(system, parameters, states, [time], ax, labels=labels)
    return ax


def _labels(trajectory, names=None):
    return (
        list(names)
        if names is not None
        else [f"${tex_name(n)}$" for n in trajectory.coordinate_names]
    )


def plot_time_series(trajectory, *, ax=None, which=None, velocities=False, labels=None):
    """q_α(t) (or q̇_α(t)) of a trajectory, one line per coordinate."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3))
    data = trajectory.qdot if velocities else trajectory.q
    names = _labels(trajectory, labels)
    for k in range(data.shape[0]) if which is None else which:
        label = names[k] if not velocities else rf"$\dot{{{names[k].strip('$')}}}$"
        ax.plot(trajectory.t, data[k], label=label)
    ax.set_xlabel("$t$")
    ax.legend(loc="best")
    return ax


def plot_phase_portrait(trajectory, k: int = 0, *, ax=None, label=None, **line):
    """The path (q_k, q̇_k) of a trajectory in its phase plane."""
    if ax is None:
        _, ax = plt.subplots(figsize=(4, 4))
    name = _labels(trajectory)[k].strip("$")
    ax.plot(trajectory.q[k], trajectory.qdot[k], label=label, **line)
    ax.set_xlabel(f"${name}$")
    ax.set_ylabel(rf"$\dot{{{name}}}$")
    return ax


def plot_energy(trajectory, *, ax=None, relative=True):
    """h(t) − h(0) − W(t) relative to the characteristic energy: the integration error."""
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 3))
    balance = trajectory.energy - trajectory.energy[0] - trajectory.work
    if relative:
        balance = balance / trajectory.characteristic_energy
    ax.plot(trajectory.t, balance, color="#9467bd")
    ax.set_xlabel("$t$")
    ax.set_ylabel(r"$(h - h_0 - W)/E$" if relative else r"$h - h_0 - W$")
    ax.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    return ax


# --- animations -----------------------------------------------------------------------


class AnimationTooLarge(LagrangeError):
    """An embedded animation would exceed its byte budget or matplotlib's embed limit."""


def animate(
    trajectory,
    system,
    *,
    frames: int = 80,
    fps: int = 20,
    trace: bool = True,
    figsize=(3.6, 3.6),
    dpi: int = 120,
    labels=None,
    title: str | None = None,
    description: str | None = None,
):
    """A matplotlib animation of a trajectory, drawn with the system's sketch.

    The motion is resampled at ``frames`` evenly spaced times (the budget that keeps
    an embedded animation small). Show it on a page with :func:`animation_html` (or
    :class:`AnimationDisplay`). ``description`` is the sentence that says what the animation
    shows, the frame's alt text for a reader who cannot see it; without one, a sentence is
    made from the title.
    """
    if not isinstance(frames, int) or frames < 2:
        raise LagrangeError(f"an animation needs at least 2 frames, got {frames!r}.")
    times = np.linspace(trajectory.t[0], trajectory.t[-1], frames)
    sampled = trajectory.resample(times)
    with book_style():
        fig, ax = plt.subplots(figsize=figsize, dpi=dpi)
        drawing = ConfigurationDrawing(
            system,
            trajectory.model.parameter_values,
            sampled.q,
            times,
            ax,
            labels=labels,
            trace=trace,
        )
        if title:
            ax.set_title(title)
        clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, va="top", fontsize=9)
        fig.tight_layout()  # small figures keep their axis labels

        def frame(i):
            clock.set_text(f"t = {times[i]:.2f}")
            return [*drawing.update(i), clock]

        anim = mpl_animation.FuncAnimation(
            fig, frame, frames=frames, interval=1000 / fps, blit=False
        )
    plt.close(fig)
    anim._lagrange_frames = frames  # type: ignore[attr-defined]
    anim._lagrange_title = title  # type: ignore[attr-defined]
    anim._lagrange_description = description  # type: ignore[attr-defined]
    anim._lagrange_span = (float(times[0]), float(times[-1]))  # type: ignore[attr-defined]
    return anim


#: The player's buttons, in order: (action, accessible name, SVG path on a 24x24 grid). The
#: icons are drawn inline, so they show without any symbol font and load nothing from
#: another host (matplotlib's own player takes Font Awesome 4 from a CDN).
_PLAYER_BUTTONS = (
    ("slower", "Decrease speed", "M5 11h14v2H5z"),
    ("first", "First frame", "M4 5h2v14H4zM13 5v14L6.5 12zM20.5 5v14L14 12z"),
    ("previous", "Previous frame", "M6 5h2v14H6zM18 5v14l-9-7z"),
    ("reverse", "Play backwards", "M17 5v14L6 12z"),
    ("pause", "Pause", "M6 5h4v14H6zM14 5h4v14h-4z"),
    ("play", "Play", "M7 5v14l11-7z"),
    ("next", "Next frame", "M16 5h2v14h-2zM6 5v14l9-7z"),
    ("last", "Last frame", "M18 5h2v14h-2zM11 5v14l6.5-7zM3.5 5v14l6.5-7z"),
    ("faster", "Increase speed", "M11 5h2v6h6v2h-6v6h-2v-6H5v-2h6z"),
)

#: The player's look: it fills the column up to a width where its text stays sharp, shrinks
#: with a narrow column, and its controls wrap onto a second line on a phone.
_PLAYER_CSS = """
.lagrange-player { width: 100%; max-width: 36rem; margin: 0 auto 1rem; }
.lagrange-player img { display: block; width: 100%; height: auto; background: #ffffff;
  border-radius: 4px; }
.lagrange-player .anim-controls { display: flex; flex-wrap: wrap; align-items: center;
  justify-content: center; gap: 0.3rem; margin-top: 0.4rem; }
.lagrange-player .anim-frame { display: flex; flex: 1 1 100%; align-items: center;
  gap: 0.5rem; font-size: 0.9rem; }
.lagrange-player .anim-frame input { flex: 1 1 auto; min-width: 0; }
.lagrange-player .anim-controls button { display: inline-flex; align-items: center;
  justify-content: center; width: 2.6rem; height: 2.6rem; padding: 0; margin: 0;
  border: 1px solid #6b6b6b; border-radius: 4px; background: #ffffff; color: #1f1f1f;
  cursor: pointer; }
.lagrange-player .anim-controls button:hover { background: #e8eef7; }
.lagrange-player .anim-controls button:focus-visible,
.lagrange-player .anim-controls select:focus-visible,
.lagrange-player .anim-frame input:focus-visible { outline: 2px solid #1a5fb4;
  outline-offset: 2px; }
.lagrange-player .anim-controls svg { width: 1.2rem; height: 1.2rem; fill: currentColor; }
.lagrange-player .anim-mode { font-size: 0.9rem; margin-left: 0.3rem; }
.lagrange-player .anim-mode select { font: inherit; color: #1f1f1f; background: #ffffff;
  border: 1px solid #6b6b6b; border-radius: 4px; padding: 0.2rem; }
"""

_PLAYER_JS = """
(function () {
  var root = document.getElementById("%(id)s");
  if (!root || root.dataset.ready) { return; }
  root.dataset.ready = "1";
  var frames = new Array(%(count)d);
%(frames)s
  var img = root.querySelector("img"), slider = root.querySelector("input[type=range]");
  var shown = root.querySelector("output"), mode = root.querySelector("select");
  var interval = %(interval)s, current = 0, direction = 0, timer = null;
  function show(i) {
    current = i;
    img.src = frames[i];
    slider.value = i;
    var text = "frame " + (i + 1) + " of " + frames.length;
    slider.setAttribute("aria-valuetext", text);
    shown.textContent = text;
  }
  function pause() {
    direction = 0;
    if (timer) { clearInterval(timer); timer = null; }
  }
  function step() {
    var next = current + direction;
    if (next >= 0 && next < frames.length) { show(next); return; }
    if (mode.value === "loop") { show(direction > 0 ? 0 : frames.length - 1); }
    else if (mode.value === "reflect") { direction = -direction; show(current + direction); }
    else { pause(); }
  }
  function run(d) {
    pause();
    direction = d;
    timer = setInterval(step, interval);
  }
  function speed(factor) {
    interval *= factor;
    if (direction) { run(direction); }
  }
  var actions = {
    slower: function () { speed(1 / 0.7); },
    first: function () { pause(); show(0); },
    previous: function () { pause(); show(Math.max(0, current - 1)); },
    reverse: function () { run(-1); },
    pause: pause,
    play: function () { run(1); },
    next: function () { pause(); show(Math.min(frames.length - 1, current + 1)); },
    last: function () { pause(); show(frames.length - 1); },
    faster: function () { speed(0.7); }
  };
  root.querySelectorAll("button[data-action]").forEach(function (button) {
    button.addEventListener("click", function () { actions[button.dataset.action](); });
  });
  slider.addEventListener("input", function () { pause(); show(parseInt(slider.value, 10)); });
  show(0);
})();
"""


def _palette_png(image, metadata: dict[str, str], colors: int = 32) -> str:
    """A frame encoded as an indexed PNG data URI that carries its text record.

    A line drawing needs few colours: a quarter of the bytes of a full-colour frame. The
    record is :func:`text_metadata`'s, so that a page can tell how large the frame's text is.
    """
    from PIL import Image
    from PIL.PngImagePlugin import PngInfo

    record = PngInfo()
    for key, value in metadata.items():
        record.add_text(key, value)
    indexed = image.convert("RGB").quantize(
        colors=colors, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    buffer = io.BytesIO()
    indexed.save(buffer, format="png", optimize=True, pnginfo=record)
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def _frames(anim) -> list[str]:
    """Every frame of an animation made by :func:`animate`, as indexed PNG data URIs.

    Each frame is drawn once by the figure's Agg canvas at the figure's dpi (what
    ``FuncAnimation.save`` does, without its second, layout-only pass and its full-colour PNG
    that would only be re-encoded here).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    fig = anim._fig
    canvas = fig.canvas if isinstance(fig.canvas, FigureCanvasAgg) else FigureCanvasAgg(fig)
    metadata = text_metadata(fig)
    frames = []
    for i in range(anim._lagrange_frames):
        anim._func(i)  # FuncAnimation's own frame function moves the sketch to frame i
        canvas.draw()
        width, height = canvas.get_width_height()
        image = Image.frombuffer("RGBA", (width, height), canvas.buffer_rgba(), "raw", "RGBA", 0, 1)
        frames.append(_palette_png(image, metadata))
    return frames


def _description(anim) -> str:
    """The sentence that says what an animation shows (its alt text)."""
    given = getattr(anim, "_lagrange_description", None)
    if given:
        return given
    title = getattr(anim, "_lagrange_title", None)
    span = getattr(anim, "_lagrange_span", None)
    when = f" from t = {span[0]:.3g} to t = {span[1]:.3g}" if span else ""
    what = re.sub(r"^(the|a|an)\s+", "", _plain_title(title)) if title else "system"
    what = f"the {what}"
    return f"Animation of {what}: its sketch moving{when}, drawn from the system's own equations."


def _plain_title(title: str) -> str:
    """A title without its TeX markup, for a sentence read aloud."""
    return re.sub(r"[$\\{}]", "", title).replace("_", "").strip()


def animation_html(anim, max_bytes: int = 2_000_000) -> str:
    """The animation as a self-contained HTML player, within a byte budget.

    The frames are drawn by matplotlib and stored as indexed PNG; the player is the book's own
    (matplotlib's ``to_jshtml`` takes its icons from a CDN): it fills the text column and
    shrinks with it, its buttons are inline SVG icons with accessible names, its slider is
    labelled, and its frame carries the sentence of :func:`animate`'s ``description`` (or one
    made from the title) as alt text.
    Raises :class:`AnimationTooLarge` when the player would exceed ``max_bytes`` or
    matplotlib's ``animation.embed_limit``, rather than dropping frames.
    """
    import html as html_lib
    import uuid

    limit = float(mpl.rcParams["animation.embed_limit"]) * 1024 * 1024
    if getattr(anim, "_lagrange_frames", None) is None:
        raise LagrangeError("animation_html shows an animation made by animate().")
    frames = _frames(anim)
    ident = "lagrange-anim-" + uuid.uuid4().hex
    alt = html_lib.escape(_description(anim), quote=True)
    width, height = (round(v) for v in anim._fig.get_size_inches() * anim._fig.dpi)
    buttons = "\n".join(
        f'<button type="button" data-action="{action}" title="{name}" aria-label="{name}">'
        f'<svg viewBox="0 0 24 24" aria-hidden="true" focusable="false"><path d="{path}"/>'
        "</svg></button>"
        for action, name, path in _PLAYER_BUTTONS
    )
    script = _PLAYER_JS % {
        "id": ident,
        "count": len(frames),
        "frames": "\n".join(f'  frames[{i}] = "{uri}";' for i, uri in enumerate(frames)),
        "interval": repr(float(anim._interval)),
    }
    html = (
        f"<style>{_PLAYER_CSS}</style>\n"
        f'<div class="animation lagrange-player" id="{ident}" role="group" '
        f'aria-label="Animation player">\n'
        f'<img id="_anim_img{ident[14:]}" src="{frames[0]}" alt="{alt}" '
        f'width="{width}" height="{height}">\n'
        '<div class="anim-controls">\n'
        f'<div class="anim-frame"><label for="{ident}-slider">Frame</label>'
        f'<input type="range" id="{ident}-slider" min="0" max="{len(frames) - 1}" step="1" '
        f'value="0" aria-valuetext="frame 1 of {len(frames)}">'
        f'<output for="{ident}-slider" aria-live="off">frame 1 of {len(frames)}</output></div>\n'
        f"{buttons}\n"
        f'<label class="anim-mode">At the end <select>'
        '<option value="loop" selected>loop</option><option value="once">stop</option>'
        '<option value="reflect">reverse</option></select></label>\n'
        "</div>\n"
        f"<script>{script}</script>\n"
        "</div>\n"
    )
    if len(html) > min(max_bytes, limit):
        raise AnimationTooLarge(
            f"the animation is {len(html) / 1e6:.2f} MB, over the budget of "
            f"{min(max_bytes, limit) / 1e6:.2f} MB; use fewer frames, a smaller figure or dpi."
        )
    return html


class AnimationDisplay:
    """An animation for every output: the player on the website, one still frame in print.

    Its mime bundle holds the HTML player of :func:`animation_html` (``text/html``, which
    the website and JupyterLab show) and a PNG of one frame (``image/png``, which the PDF
    takes, since LaTeX cannot play HTML), with a line under it saying where the motion
    plays. ``frame`` picks the still (by default the last, where the trace shows the whole
    path); ``dpi`` is the still's resolution, for print.

    >>> from lagrange_lib import catalogue
    >>> pendulum = catalogue.simple_pendulum()
    >>> run = pendulum.simulate({"m": 1, "l": 1, "g": 9.81}, [0.5, 0], (0, 1))
    >>> shown = AnimationDisplay(animate(run, pendulum, frames=4))
    >>> sorted(shown._repr_mimebundle_())
    ['image/png', 'text/html', 'text/plain']
    """

    note = "A still frame of an animation that moves on the website and in the notebook."

    def __init__(self, anim, *, frame: int = -1, dpi: int = 150, max_bytes: int = 2_000_000):
        if not isinstance(anim, mpl_animation.FuncAnimation):
            raise LagrangeError(
                f"AnimationDisplay shows an animation made by animate(), got {type(anim).__name__}."
            )
        frames = getattr(anim, "_lagrange_frames", None)
        if frames is None:
            raise LagrangeError("AnimationDisplay shows an animation made by animate().")
        if not isinstance(frame, int) or not -frames <= frame < frames:
            raise LagrangeError(
                f"frame {frame!r} is not one of the animation's {frames} frames "
                f"(use 0 to {frames - 1}, or a negative index from the end)."
            )
        self.frames = frames
        self.frame = frame % frames
        self.html = animation_html(anim, max_bytes=max_bytes)
        self.png = self._still(anim, dpi)

    def _still(self, anim, dpi: int) -> bytes:
        import io

        fig = anim._fig
        anim._func(self.frame)  # FuncAnimation's own frame function draws that frame
        with book_style():
            line = fig.text(0.5, 0.005, self.note, ha="center", va="bottom", fontsize=7)
            buffer = io.BytesIO()
            fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight", pad_inches=0.06)
            line.remove()
        return buffer.getvalue()

    def _repr_mimebundle_(self, include=None, exclude=None):
        plain = f"<animation: {self.frames} frames; still frame {self.frame}>"
        return {"text/html": self.html, "image/png": self.png, "text/plain": plain}
