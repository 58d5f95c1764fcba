"""ipywidgets explorers: sliders for parameters and initial conditions, a plot that redraws.

An :class:`Explorer` compiles its system once (the code is generated on the first
compile and only re-bound to new parameter values), integrates on each change and
moves the data of its existing lines; it never re-derives the equations and never
makes a new figure. Sliders report on release (``continuous_update=False``), and
``with explorer.hold():`` groups several changes into one refresh.
"""

from __future__ import annotations

import contextlib
import io
import math
import time
from collections.abc import Mapping

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import display

from .errors import LagrangeError
from .numerics import simulate
from .plotting import ConfigurationDrawing, book_style, tex_name

__all__ = ["Explorer", "explore", "slider_range"]


def slider_range(value: float, *, angle: bool = False) -> tuple[float, float, float]:
    """A (min, max, step) around a default value: ±π for angles, [v/4, 4v] for positive values."""
    if angle:
        return -math.pi, math.pi, math.pi / 180
    if value > 0:
        lo, hi = value / 4, value * 4
    elif value < 0:
        lo, hi = value * 4, value / 4
    else:
        lo, hi = -1.0, 1.0
    return lo, hi, (hi - lo) / 200


def _spec(name, spec, *, angle=False):
    """(value, min, max, step) from a number or a tuple (min, max[, value[, step]])."""
    if isinstance(spec, tuple | list):
        if len(spec) < 2:
            raise LagrangeError(f"slider {name}: give (min, max) or (min, max, value).")
        lo, hi = float(spec[0]), float(spec[1])
        value = float(spec[2]) if len(spec) > 2 else (lo + hi) / 2
        step = float(spec[3]) if len(spec) > 3 else (hi - lo) / 200
        return value, lo, hi, step
    value = float(spec)
    lo, hi, step = slider_range(value, angle=angle)
    return value, lo, hi, step


def _slider(name, value, lo, hi, step):
    """A slider that reports on release (the explorer's debounce)."""
    return w.FloatSlider(
        value=value,
        min=lo,
        max=hi,
        step=step,
        description=name,
        continuous_update=False,
        readout_format=".3g",
    )


_ANGLES = ("phi", "theta", "psi", "alpha", "varphi", "chi")


class Explorer:
    """An interactive view of one system: sliders, a configuration plot and q(t).

    ``parameters``: {name: value or (min, max, value)}; ``initial``: the same for the
    coordinates and, with the suffix ``_dot``, their velocities (missing ones start at 0
    and get no slider). ``t_span`` sets the duration; ``samples`` the plotted points.
    """

    def __init__(
        self,
        system,
        parameters: Mapping,
        initial: Mapping,
        t_span=(0.0, 10.0),
        *,
        samples: int = 400,
        rtol: float = 1e-7,
        atol: float = 1e-7,
        figsize=(8.5, 3.6),
        dpi: int = 72,
    ):
        self.system = system
        self.t_span = tuple(float(v) for v in t_span)
        self.samples = int(samples)
        self.rtol, self.atol = rtol, atol
        self.refreshes = 0
        self.last_refresh_seconds = float("nan")
        self._held = 0
        self._pending = False
        names = [str(c.func) for c in system.coordinates]
        self.state_names = names + [f"{n}_dot" for n in names]
        self.parameter_sliders = {}
        for p in system.parameters:
            key = str(p)
            if key not in {str(k) for k in parameters}:
                raise LagrangeError(f"explore: give a value for the parameter {key}.")
        for key, spec in parameters.items():
            name = str(key)
            self.parameter_sliders[name] = _slider(name, *_spec(name, spec))
        initial = {
            str(k.func) if hasattr(k, "func") and k in system.coordinates else str(k): v
            for k, v in initial.items()
        }
        unknown = sorted(set(initial) - set(self.state_names))
        if unknown:
            raise LagrangeError(
                f"explore: unknown initial value(s) {', '.join(unknown)}; the state is "
                f"{', '.join(self.state_names)}."
            )
        self.initial_sliders = {}
        for name in self.state_names:
            if name not in initial:
                if not name.endswith("_dot"):
                    raise LagrangeError(f"explore: give an initial value for {name}.")
                continue
            is_angle = name.rstrip("0123456789").startswith(_ANGLES) and not name.endswith("_dot")
            self.initial_sliders[name] = _slider(name, *_spec(name, initial[name], angle=is_angle))
        self._fixed_initial = {n: 0.0 for n in self.state_names if n not in self.initial_sliders}
        for slider in self.sliders.values():
            slider.observe(self._on_change, names="value")
        self.status = w.HTML()
        # The figure is shown as a PNG in an Image widget: one draw per refresh, no flicker.
        self.image = w.Image(format="png")
        self.dpi = dpi
        self._compiled_for = None
        self._model = None
        with book_style():
            self.figure, (self.ax_config, self.ax_series) = plt.subplots(1, 2, figsize=figsize)
        plt.close(self.figure)
        self._drawing = None
        self.series_lines = []
        self._build_plot()
        self.widget = w.VBox(
            [
                w.HBox(
                    [
                        w.VBox([w.HTML("<b>parameters</b>"), *self.parameter_sliders.values()]),
                        w.VBox([w.HTML("<b>initial state</b>"), *self.initial_sliders.values()]),
                    ]
                ),
                self.status,
                self.image,
            ]
        )
        self.refresh()

    # --- state ---------------------------------------------------------------------------

    @property
    def sliders(self) -> dict:
        return {**self.parameter_sliders, **self.initial_sliders}

    @property
    def parameters(self) -> dict:
        return {k: s.value for k, s in self.parameter_sliders.items()}

    @property
    def initial(self) -> np.ndarray:
        values = {**self._fixed_initial, **{k: s.value for k, s in self.initial_sliders.items()}}
        return np.array([values[n] for n in self.state_names], dtype=float)

    @property
    def model(self):
        """The compiled model for the current parameters (re-bound only when they change)."""
        key = tuple(sorted(self.parameters.items()))
        if key != self._compiled_for:
            self._model = self.system.compile(self.parameters)
            self._compiled_for = key
        return self._model

    # --- drawing -------------------------------------------------------------------------

    def _build_plot(self):
        ax = self.ax_series
        names = [f"${tex_name(n)}$" for n in self.state_names[: self.system.dof]]
        for label in names:
            (line,) = ax.plot([], [], label=label)
            self.series_lines.append(line)
        ax.set_xlabel("$t$")
        ax.legend(loc="upper right")
        self.ax_config.set_title("configuration at the end (trace: path)")

    def _on_change(self, change):
        if self._held:
            self._pending = True
            return
        self.refresh()

    @contextlib.contextmanager
    def hold(self):
        """Group several slider changes into one refresh at the end of the block."""
        self._held += 1
        try:
            yield self
        finally:
            self._held -= 1
            if self._held == 0 and self._pending:
                self._pending = False
                self.refresh()

    def refresh(self):
        """Integrate with the current sliders and move the plot's data; redraw the figure."""
        start = time.perf_counter()
        times = np.linspace(*self.t_span, self.samples)
        try:
            run = simulate(
                self.model, self.initial, self.t_span, t_eval=times, rtol=self.rtol, atol=self.atol
            )
        except LagrangeError as exc:
            self.status.value = f"<span style='color:#b00'>{exc}</span>"
            return None
        self.trajectory = run
        for line, q in zip(self.series_lines, run.q, strict=True):
            line.set_data(run.t, q)
        ax = self.ax_series
        ax.relim()
        ax.autoscale_view()
        if self._drawing is None:
            self._drawing = ConfigurationDrawing(
                self.system, self.parameters, run.q, run.t, self.ax_config, trace=True
            )
        else:
            self._drawing.set_states(self.parameters, run.q, run.t)
        self._drawing.update(len(run.t) - 1)
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=self.dpi)
        self.image.value = buffer.getvalue()
        self.refreshes += 1
        self.last_refresh_seconds = time.perf_counter() - start
        self.status.value = (
            f"h drift {run.energy_drift:.1e} · {run.nfev} evaluations · "
            f"{1000 * self.last_refresh_seconds:.0f} ms"
        )
        return run

    def _ipython_display_(self):
        display(self.widget)


def explore(
    system, parameters: Mapping, initial: Mapping, t_span=(0.0, 10.0), **options
) -> Explorer:
    """An ipywidgets explorer of ``system``: sliders for parameters and initial conditions.

    >>> from lagrange_lib.catalogue import simple_pendulum
    >>> ex = explore(simple_pendulum(), {"m": 1, "l": 1, "g": 9.81}, {"phi": 1.0})
    >>> ex.sliders["phi"].value = 2.0      # the plot's data follow at once
    >>> float(ex.series_lines[0].get_ydata()[0])
    2.0
    """
    return Explorer(system, parameters, initial, t_span, **options)
