"""Figures drawn from a System, so that a figure and its equations cannot disagree."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["STYLE", "draw_configuration"]

#: The book's shared figure style.
STYLE = {
    "rod": {"color": "#444444", "linewidth": 2.0, "solid_capstyle": "round", "zorder": 2},
    "mass": {"color": "#1f77b4", "edgecolor": "#0b3c5d", "zorder": 3},
    "pivot": {"color": "#222222", "marker": "^", "markersize": 9, "zorder": 4},
    "trace": {"color": "#d62728", "linewidth": 1.0, "alpha": 0.7},
}


def draw_configuration(
    system,
    parameters: Mapping,
    q: Sequence[float],
    *,
    ax=None,
    time: float = 0.0,
    pivot: Sequence[float] = (0.0, 0.0),
    y_down: bool = True,
    labels: Sequence[str] | None = None,
):
    """Draw a chain of rods pivot → particle 1 → particle 2 … at the configuration q.

    The positions come from the system's own transformation relations r_i(q, t), so
    the picture is the one the equations describe. With ``y_down`` the y axis points
    down, as in the book's pendulums. Returns the matplotlib Axes.
    """
    if system.dimension != 2:
        raise ValueError("draw_configuration draws plane systems (2 components per position).")
    points = system.positions_at(parameters, q, time)
    chain = np.vstack([np.asarray(pivot, dtype=float), points])
    if ax is None:
        _, ax = plt.subplots(figsize=(4, 4))
    ax.plot(chain[:, 0], chain[:, 1], **STYLE["rod"])
    ax.plot(*pivot, linestyle="none", **STYLE["pivot"])
    masses = np.array(
        [float(m.subs(system._numeric_parameters(parameters))) for m in system.masses]
    )
    sizes = 120 * (masses / masses.max()) ** (2 / 3)
    ax.scatter(points[:, 0], points[:, 1], s=sizes, **STYLE["mass"])
    for i, (x, y) in enumerate(points):
        text = labels[i] if labels is not None else f"$m_{{{i + 1}}}$"
        ax.annotate(text, (x, y), xytext=(8, -4), textcoords="offset points")
    reach = np.max(np.abs(chain - chain[0])) * 1.2 or 1.0
    ax.set_xlim(pivot[0] - reach, pivot[0] + reach)
    ax.set_ylim(pivot[1] - reach, pivot[1] + reach)
    ax.set_aspect("equal")
    if y_down:
        ax.invert_yaxis()
    ax.set_xlabel("$x$")
    ax.set_ylabel("$y$ (downward)" if y_down else "$y$")
    return ax
