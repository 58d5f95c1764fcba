"""Figures and animations drawn from a System, so that a figure and its equations cannot disagree.

A catalogue system carries a *sketch*: a list of drawing primitives whose points are
particle indices, fixed points, or sympy vectors in the coordinates and t (a moving
pivot). Every drawing evaluates those points from the system's own relations.

    ("rod", a, b)        a rigid massless rod          ("spring", a, b)   a coil spring
    ("rope", a, b)       a taut rope                   ("pulley", c, r)   a pulley wheel
    ("support", a)       a fixed support (hatched)     ("track", a, b)    a rail or guide
    ("circle", c, r)     a hoop or guide circle
"""

from __future__ import annotations

import contextlib
import re
from collections.abc import Mapping, Sequence

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from matplotlib import animation as mpl_animation

from .coordinates import t
from .errors import LagrangeError

__all__ = [
    "STYLE",
    "book_style",
    "ConfigurationDrawing",
    "tex_name",
    "draw_configuration",
    "plot_time_series",
    "plot_phase_portrait",
    "plot_energy",
    "animate",
    "animation_html",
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

_RC = {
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


@contextlib.contextmanager
def book_style():
    """The shared, clean style of the book's figures (white background, readable in dark mode).

    Only the style keys are set and restored. (``matplotlib.rc_context`` would also restore
    the backend and interactive mode, and in a notebook that stops later figures from
    being shown.)
    """
    plt.get_backend()  # settle the backend before anything is changed
    saved = {key: mpl.rcParams[key] for key in _RC}
    mpl.rcParams.update(_RC)
    try:
        yield
    finally:
        mpl.rcParams.update(saved)


# --- evaluating a sketch -------------------------------------------------------------


def _view(system):
    view = getattr(system, "view", None) or {}
    axes = tuple(view.get("axes", (0, 1) if system.dimension == 2 else (0, 2)))
    y_down = bool(view.get("y_down", False))
    return axes, y_down


def _default_sketch(system):
    if system.dimension == 2:
        steps = [("support", (0, 0))]
        previous = (0, 0)
        for i in range(len(system.particles)):
            steps.append(("rod", previous, i))
            previous = i
        return steps
    return []


class _Points:
    """Evaluates the points a sketch refers to, for many states at once."""

    def __init__(self, system, parameters: Mapping):
        self.system = system
        values = system._numeric_parameters(parameters)
        self.values = values
        self._cache = {}

    def __call__(self, ref, q, times, positions):
        """ref → array (m, dim) for states q (n, m) at times (m,)."""
        m = q.shape[1]
        if isinstance(ref, int | np.integer):
            return positions[:, int(ref), :]
        if isinstance(ref, sp.MatrixBase):
            key = id(ref)
            if key not in self._cache:
                plain = self.system._plain
                expr = ref.applyfunc(plain.plain).subs(self.values)
                self._cache[key] = sp.lambdify([plain.q, t], list(expr), "numpy")
            out = self._cache[key](list(q), times)
            return np.stack(
                [np.broadcast_to(np.asarray(c, dtype=float), (m,)) for c in out], axis=-1
            )
        point = np.array([self.scalar(c) for c in ref], dtype=float)
        full = np.zeros(self.system.dimension)
        full[: point.size] = point
        return np.broadcast_to(full, (m, self.system.dimension))

    def scalar(self, value):
        if isinstance(value, sp.Basic):
            return float(sp.sympify(value).subs(self.values))
        return float(value)


def _spring_path(a, b, coils=8, width=0.06):
    """A zig-zag from a to b (2-vectors)."""
    d = b - a
    length = np.hypot(*d)
    if length == 0:
        return np.array([a, b])
    u = d / length
    nrm = np.array([-u[1], u[0]])
    s = np.linspace(0, 1, 2 * coils + 3)
    offsets = np.zeros_like(s)
    offsets[2:-2] = np.where(np.arange(2, len(s) - 2) % 2 == 0, 1, -1) * width * max(length, 0.3)
    ends = 0.1
    s = np.concatenate([[0], ends + (1 - 2 * ends) * np.linspace(0, 1, len(s) - 2), [1]])
    offsets = np.concatenate([[0], offsets[1:-1], [0]])
    return a + np.outer(s * length, u) + np.outer(offsets, nrm)


class ConfigurationDrawing:
    """The artists of one configuration drawing over states q (n, m); update(i) shows state i."""

    def __init__(self, system, parameters, q, times, ax, labels=None, trace=False):
        self.system, self.ax = system, ax
        self.axes, self.y_down = _view(system)
        self._states(parameters, q, times)
        sketch = getattr(system, "sketch", None) or _default_sketch(system)
        self.items = []
        for item in sketch:
            kind, *args = item
            self.items.append((kind, args, self._make(kind, args)))
        masses = np.array([self.points.scalar(m) for m in system.masses])
        self.hidden = set((getattr(system, "view", None) or {}).get("hide", []))
        self.sizes = 40 + 110 * (masses / masses.max()) ** (2 / 3)
        self.mass_artist = ax.scatter(
            np.zeros(len(masses)), np.zeros(len(masses)), s=self.sizes, **STYLE["mass"]
        )
        self.labels = []
        for i in range(len(masses)):
            text = labels[i] if labels is not None else f"$m_{{{i + 1}}}$"
            if text and i not in self.hidden:
                self.labels.append(
                    ax.annotate(text, (0, 0), xytext=(7, -3), textcoords="offset points")
                )
            else:
                self.labels.append(None)
        self.trace_artists = []
        if trace:
            for _ in range(len(masses)):
                (line,) = ax.plot([], [], **STYLE["trace"])
                self.trace_artists.append(line)
        self._frame_limits()
        self.update(0)

    def _states(self, parameters, q, times):
        system = self.system
        self.points = _Points(system, parameters)
        q = np.atleast_2d(np.asarray(q, dtype=float))
        if q.shape[0] != system.dof:
            q = q.T
        self.q = q
        self.times = np.broadcast_to(np.asarray(times, dtype=float), (q.shape[1],))
        drawn = (getattr(system, "view", None) or {}).get("positions")
        if drawn is not None:
            # The view draws the particles somewhere else (a hoop in its own turning plane).
            self.positions = np.stack([self.points(r, q, self.times, None) for r in drawn], axis=1)
        elif system.is_scleronomic:
            self.positions = system.positions_at(parameters, q.T)
        else:
            self.positions = np.stack(
                [
                    system.positions_at(parameters, qi, ti)
                    for qi, ti in zip(q.T, self.times, strict=True)
                ]
            )

    def set_states(self, parameters, q, times):
        """Show new states (and parameter values) with the same artists; returns them."""
        self._states(parameters, q, times)
        for kind, args, artist in self.items:
            if kind in ("pulley", "circle"):
                artist.set_radius(self.points.scalar(args[1]))
        self._frame_limits()
        return self.update(0)

    def _xy(self, points):
        a, b = self.axes
        return points[..., a], points[..., b]

    def _make(self, kind, args):
        ax = self.ax
        if kind in ("rod", "rope", "track", "spring"):
            (line,) = ax.plot([], [], **STYLE[kind])
            return line
        if kind == "support":
            (line,) = ax.plot([], [], linestyle="none", **STYLE["support"])
            return line
        if kind == "pulley":
            patch = mpl.patches.Circle((0, 0), self.points.scalar(args[1]), **STYLE["pulley"])
            ax.add_patch(patch)
            return patch
        if kind == "circle":
            patch = mpl.patches.Circle((0, 0), self.points.scalar(args[1]), **STYLE["circle"])
            ax.add_patch(patch)
            return patch
        raise LagrangeError(f"unknown sketch primitive {kind!r}.")

    def _evaluate(self, ref):
        return self.points(ref, self.q, self.times, self.positions)

    def _frame_limits(self):
        clouds = [self.positions.reshape(-1, self.system.dimension)]
        for kind, args, _ in self.items:
            for ref in args[:2] if kind not in ("pulley", "circle") else args[:1]:
                clouds.append(self._evaluate(ref))
            if kind in ("pulley", "circle"):
                c = self._evaluate(args[0])
                r = self.points.scalar(args[1])
                clouds.append(c + r)
                clouds.append(c - r)
        cloud = np.vstack(clouds)
        x, y = self._xy(cloud)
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
        for kind, args, artist in self.items:
            if kind in ("rod", "rope", "track"):
                a, b = self._evaluate(args[0])[i], self._evaluate(args[1])[i]
                xs, ys = self._xy(np.array([a, b]))
                artist.set_data(xs, ys)
            elif kind == "spring":
                a, b = self._evaluate(args[0])[i], self._evaluate(args[1])[i]
                pa, pb = np.array(self._xy(a)), np.array(self._xy(b))
                path = _spring_path(pa, pb)
                artist.set_data(path[:, 0], path[:, 1])
            elif kind == "support":
                x, y = self._xy(self._evaluate(args[0])[i])
                artist.set_data([x], [y])
            elif kind in ("pulley", "circle"):
                x, y = self._xy(self._evaluate(args[0])[i])
                artist.center = (x, y)
        x, y = self._xy(self.positions[i])
        self.mass_artist.set_offsets(np.column_stack([x, y]))
        if self.hidden:
            alpha = [0.0 if k in self.hidden else 1.0 for k in range(len(x))]
            self.mass_artist.set_alpha(alpha)
        for label, xx, yy in zip(self.labels, x, y, strict=True):
            if label is not None:
                label.xy = (xx, yy)
        for k, line in enumerate(self.trace_artists):
            px, py = self._xy(self.positions[: i + 1, k])
            line.set_data(px, py)
        return [a for _, _, a in self.items] + [self.mass_artist, *self.trace_artists]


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
    q = np.asarray(q, dtype=float).reshape(system.dof, 1)
    ConfigurationDrawing(system, parameters, q, [time], ax, labels=labels)
    return ax


def _labels(trajectory, names=None):
    return (
        list(names)
        if names is not None
        else [f"${tex_name(n)}$" for n in trajectory.coordinate_names]
    )


def tex_name(name: str) -> str:
    """LaTeX for a coordinate name: 'phi1' → '\\phi_{1}', 'x' → 'x'."""
    greek = {"phi", "theta", "psi", "alpha", "beta", "omega", "rho", "varphi", "chi", "eta"}
    base = name.rstrip("0123456789")
    index = name[len(base) :]
    base_tex = f"\\{base}" if base in greek else base
    return f"{base_tex}_{{{index}}}" if index else base_tex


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
    dpi: int = 72,
    labels=None,
    title: str | None = None,
):
    """A matplotlib animation of a trajectory, drawn with the system's sketch.

    The motion is resampled at ``frames`` evenly spaced times (the budget that keeps
    an embedded animation small). Show it on a page with :func:`animation_html`.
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
        clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, va="top", fontsize=8)
        fig.tight_layout()  # small figures keep their axis labels

        def frame(i):
            clock.set_text(f"t = {times[i]:.2f}")
            return [*drawing.update(i), clock]

        anim = mpl_animation.FuncAnimation(
            fig, frame, frames=frames, interval=1000 / fps, blit=False
        )
    plt.close(fig)
    anim._lagrange_frames = frames
    return anim


#: matplotlib's player loads Font Awesome 4 from a CDN for its button icons; the book's
#: pages load nothing from other hosts, so the buttons carry plain symbols instead.
_PLAYER_ICONS = {
    "minus": "−",
    "plus": "+",
    "fast-backward": "⏮",
    "step-backward": "⏪",
    "play fa-flip-horizontal": "◀",
    "pause": "⏸",
    "play": "▶",
    "step-forward": "⏩",
    "fast-forward": "⏭",
}


def _offline(html: str) -> str:
    html = re.sub(r"<link[^>]+font-awesome[^>]*>", "", html)
    for icon, symbol in _PLAYER_ICONS.items():
        html = html.replace(f'<i class="fa fa-{icon}"></i>', symbol)
    return html


def animation_html(anim, max_bytes: int = 2_000_000) -> str:
    """The animation as self-contained HTML/JavaScript (``to_jshtml``), within a byte budget.

    Raises :class:`AnimationTooLarge` rather than letting matplotlib drop frames silently
    when ``animation.embed_limit`` is reached, or when the page would exceed ``max_bytes``.
    """
    limit = float(mpl.rcParams["animation.embed_limit"]) * 1024 * 1024
    html = _offline(anim.to_jshtml(default_mode="loop"))
    expected = getattr(anim, "_lagrange_frames", None)
    if expected is not None:
        found = len(re.findall(r"frames\[\d+\] = ", html))
        if found < expected:
            raise AnimationTooLarge(
                f"matplotlib kept {found} of {expected} frames (animation.embed_limit = "
                f"{mpl.rcParams['animation.embed_limit']} MB); use fewer frames or a smaller "
                "figure."
            )
    if len(html) > min(max_bytes, limit):
        raise AnimationTooLarge(
            f"the animation is {len(html) / 1e6:.2f} MB, over the budget of "
            f"{min(max_bytes, limit) / 1e6:.2f} MB; use fewer frames, a smaller figure or dpi."
        )
    return html
