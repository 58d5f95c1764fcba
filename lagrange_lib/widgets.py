"""ipywidgets explorers: sliders for parameters and initial conditions, a plot that redraws.

An :class:`Explorer` compiles its system once (the code is generated on the first
compile and only re-bound to new parameter values), integrates on each change and
moves the data of its existing lines; it never re-derives the equations and never
makes a new figure. Sliders report on release (``continuous_update=False``), and
``with explorer.hold():`` groups several changes into one refresh. A page adds its own
curves with :meth:`Explorer.overlay` and updates them (or other widgets) in a callback
given to :meth:`Explorer.on_refresh`, which runs inside each refresh.
"""

from __future__ import annotations

import contextlib
import io
import math
import time
from collections.abc import Callable, Mapping, Sequence

import ipywidgets as w
import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from IPython.display import Image, display

from .coordinates import tex_name
from .errors import LagrangeError, StateError
from .numerics import Trajectory, bind_parameters, simulate
from .plotting import ConfigurationDrawing, book_style, text_metadata

__all__ = ["Explorer", "explore", "slider_range", "slider_spec", "is_angle"]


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


def is_angle(system, coordinate) -> bool:
    """Is ``coordinate`` an angle: does every position repeat when it turns by 2π?"""
    shifted = {coordinate: coordinate + 2 * sp.pi}
    moved = [r for r in system.positions if r.has(coordinate)]
    return bool(moved) and all(
        sp.expand(r.xreplace(shifted) - r) == sp.zeros(*r.shape) for r in moved
    )


def slider_spec(name: str, spec, *, angle: bool = False) -> tuple[float, float, float, float]:
    """(value, min, max, step) from a number or a tuple (min, max[, value[, step]])."""
    try:
        if isinstance(spec, tuple | list):
            if len(spec) < 2:
                raise LagrangeError(f"slider {name}: give (min, max) or (min, max, value).")
            lo, hi = float(spec[0]), float(spec[1])
            value = float(spec[2]) if len(spec) > 2 else (lo + hi) / 2
            step = float(spec[3]) if len(spec) > 3 else (hi - lo) / 200
        else:
            value = float(spec)
            lo, hi, step = slider_range(value, angle=angle)
    except (TypeError, ValueError):
        raise LagrangeError(
            f"slider {name}: {spec!r} is not a number or (min, max, value)."
        ) from None
    if not all(math.isfinite(v) for v in (value, lo, hi, step)) or not lo < hi:
        raise LagrangeError(f"slider {name}: the range ({lo}, {hi}) must be finite with min < max.")
    if not lo <= value <= hi:
        raise LagrangeError(f"slider {name}: the value {value} lies outside ({lo}, {hi}).")
    return value, lo, hi, step


def _slider(name, description, value, lo, hi, step):
    """A slider that reports on release (the explorer's debounce)."""
    return w.FloatSlider(
        value=value,
        min=lo,
        max=hi,
        step=step,
        description=description,
        description_allow_html=False,
        continuous_update=False,
        readout_format=".3g",
    )


class Explorer:
    """An interactive view of one system: sliders, a configuration plot and q(t).

    Parameters
    ----------
    system : System
        What to explore.
    parameters : dict
        {name or symbol: value or (min, max[, value[, step]])}, one for every parameter.
    initial : dict
        The same for the coordinates and velocities, keyed as for
        :meth:`~lagrange_lib.system.System.initial_state` (``phi``, ``"phi"``, ``phi.diff(t)``,
        ``"phi_dot"``); velocities left out start at 0 and get no slider.
    t_span : (float, float)
        The duration shown.
    samples : int
        Points plotted along the motion.
    labels : sequence of str, optional
        Legend labels of the coordinates' curves (LaTeX allowed); default their symbols.
    ylabel : str, optional
        The label of the time-series axis.
    y_down : bool
        Draw the time series with its axis pointing down (depths measured downward).
    legend : str or dict
        Where the time series' legend goes: a matplotlib ``loc``, or the keyword arguments of
        ``Axes.legend``.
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
        labels: Sequence[str] | None = None,
        ylabel: str | None = None,
        y_down: bool = False,
        legend: str | Mapping = "upper right",
        figsize=(8.5, 3.6),
        dpi: int = 72,
    ):
        self.system = system
        start, end = (float(v) for v in t_span)
        self.t_span = (start, end)
        self.samples = int(samples)
        self.rtol, self.atol = rtol, atol
        self.refreshes = 0
        self.last_refresh_seconds = float("nan")
        self._held = 0
        self._pending = False
        self._callbacks: list[Callable] = []
        self.trajectory: Trajectory | None = None
        self.state_names = system.state_names
        self.parameter_sliders = self._parameter_sliders(parameters)
        self.initial_sliders, self._fixed_initial = self._initial_sliders(initial)
        for slider in self.sliders.values():
            slider.observe(self._on_change, names="value")
        self.status = w.HTML()
        # The figure is shown as a PNG in an Image widget: one draw per refresh, no flicker.
        self.image = w.Image(format="png")
        self.dpi = dpi
        self._text_record: dict[str, str] | None = None
        self._compiled_for: tuple | None = None
        self._model = None
        with book_style():
            self._figure, (self._ax_config, self._ax_series) = plt.subplots(1, 2, figsize=figsize)
        plt.close(self._figure)
        self._drawing: ConfigurationDrawing | None = None
        self._build_plot(labels, ylabel, y_down, legend)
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

    # --- validation, through the library's own checks -------------------------------------

    def _parameter_sliders(self, parameters: Mapping) -> dict:
        if not isinstance(parameters, Mapping):
            raise LagrangeError(f"explore: parameters must be a dict, got {parameters!r}.")
        specs = {str(k): v for k, v in parameters.items()}
        # Names, completeness and unknown keys are checked as for compile().
        bind_parameters(self.system.parameters, {k: slider_spec(k, v)[0] for k, v in specs.items()})
        return {
            name: _slider(name, f"${tex_name(name)}$", *slider_spec(name, spec))
            for name, spec in specs.items()
        }

    def _initial_sliders(self, initial: Mapping) -> tuple[dict, dict]:
        if not isinstance(initial, Mapping):
            raise StateError(f"explore: initial must be a dict, got {initial!r}.")
        specs = {self.system.state_name(k): v for k, v in initial.items()}
        angles = {str(c.func): is_angle(self.system, c) for c in self.system.coordinates}
        values = {k: slider_spec(k, v, angle=angles.get(k, False)) for k, v in specs.items()}
        # Unknown names and missing coordinates are refused as System.initial_state does.
        self.system.initial_state({k: v[0] for k, v in values.items()})
        sliders = {}
        for name in self.state_names:
            if name in values:
                base = name.removesuffix("_dot")
                label = tex_name(base)
                description = f"$\\dot{{{label}}}$" if name.endswith("_dot") else f"${label}$"
                sliders[name] = _slider(name, description, *values[name])
        fixed = {n: 0.0 for n in self.state_names if n not in sliders}
        return sliders, fixed

    # --- state ---------------------------------------------------------------------------

    @property
    def sliders(self) -> dict:
        """Every slider by name, the parameters' and then the initial state's."""
        return {**self.parameter_sliders, **self.initial_sliders}

    @property
    def parameters(self) -> dict:
        """The current parameter values, by name."""
        return {k: s.value for k, s in self.parameter_sliders.items()}

    @property
    def initial(self) -> np.ndarray:
        """The current initial state [q…, q̇…]."""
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

    def _build_plot(self, labels, ylabel, y_down, legend):
        ax = self._ax_series
        n = self.system.dof
        names = [f"${tex_name(c)}$" for c in self.state_names[:n]]
        if labels is not None:
            labels = list(labels)
            if len(labels) != n:
                raise LagrangeError(
                    f"explore: give one label per coordinate ({n}), got {len(labels)}."
                )
            names = labels
        self._series_lines = [ax.plot([], [], label=label)[0] for label in names]
        ax.set_xlabel("$t$")
        if ylabel is not None:
            ax.set_ylabel(ylabel)
        if y_down:
            ax.invert_yaxis()
        self._legend = dict(legend) if isinstance(legend, Mapping) else {"loc": legend}
        ax.legend(**self._legend)
        self._ax_config.set_title("configuration at the end (trace: path)")

    def overlay(self, label: str | None = None, **style):
        """A line of the page's own in the time-series panel; set its data in ``on_refresh``."""
        (line,) = self._ax_series.plot([], [], label=label, **style)
        self._ax_series.legend(**self._legend)
        return line

    def series_title(self, text: str) -> None:
        """The title over the time series (a page may set it in ``on_refresh``)."""
        self._ax_series.set_title(text)

    def on_refresh(self, callback: Callable[[Trajectory], None]):
        """Call ``callback(trajectory)`` in every refresh, after integrating and before drawing."""
        self._callbacks.append(callback)
        if self.trajectory is not None:
            self.refresh()
        return callback

    def plotted(self) -> list[np.ndarray]:
        """The y data of each coordinate's curve as drawn now (for checks)."""
        return [np.asarray(line.get_ydata()) for line in self._series_lines]

    def snapshot(self) -> Image:
        """The explorer's current figure as a PNG (the recorded view on a static page)."""
        return Image(data=self.image.value, format="png")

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
        for line, q in zip(self._series_lines, run.q, strict=True):
            line.set_data(run.t, q)
        for callback in self._callbacks:
            callback(run)
        ax = self._ax_series
        ax.relim()
        ax.autoscale_view()
        if self._drawing is None:
            self._drawing = ConfigurationDrawing(
                self.system, self.parameters, run.q, run.t, self._ax_config, trace=True
            )
        else:
            self._drawing.set_states(self.parameters, run.q, run.t)
        self._drawing.update(len(run.t) - 1)
        if self._text_record is None:
            # The text sizes do not change when the sliders move: find them once (it costs a
            # draw of the figure), not at every refresh.
            self._text_record = text_metadata(self._figure, self.dpi)
        buffer = io.BytesIO()
        self._figure.savefig(buffer, format="png", dpi=self.dpi, metadata=self._text_record)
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
    >>> float(ex.plotted()[0][0])
    2.0
    """
    return Explorer(system, parameters, initial, t_span, **options)
