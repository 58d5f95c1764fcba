"""How a system is drawn: sketch primitives and a view, as plain data  (the book's figures).

A sketch is a list of small frozen dataclasses (:class:`Rod`, :class:`Spring`, :class:`Rope`,
:class:`Track`, :class:`Pulley`, :class:`Circle`, :class:`Support`). Their points are

* a particle's index (an ``int``): the primitive follows that particle;
* a fixed point, a tuple of numbers or parameter expressions (shorter tuples are padded with
  zeros, so ``(0, 0)`` is the origin of a plane or of space);
* a moving point, a sympy Matrix in the coordinates, t and the parameters (a driven pivot).

A primitive draws itself on a *pen*, a renderer with three operations,
``line(style, points)``, ``circle(style, centre, radius)`` and ``marker(style, point)``, so
the same description is drawn by matplotlib (:mod:`lagrange_lib.plotting`) and, through
:meth:`Primitive.to_data`, by the browser's canvas. A new
primitive is one class here, plus its few lines in the browser's renderer.

A :class:`View` says which Cartesian axes are drawn, whether the second one points down, which
particles are not drawn as dots, and optionally where the particles are drawn (a bead on a
turning hoop is drawn in the hoop's own plane).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar, Protocol, TypeAlias

import numpy as np
import sympy as sp

from .coordinates import as_expression
from .errors import LagrangeError, LagrangeTypeError

__all__ = [
    "Primitive",
    "Pen",
    "Rod",
    "Rope",
    "Track",
    "Spring",
    "Support",
    "Pulley",
    "Circle",
    "View",
    "Layout",
    "layout",
    "chain",
    "spring_path",
]

Point: TypeAlias = int | tuple | sp.MatrixBase


class Pen(Protocol):
    """What a renderer offers a primitive: lines, circles and markers in the view's plane."""

    def line(self, style: str, points: np.ndarray) -> None:
        """A polyline through the points (an array (k, 2)), in the named style."""

    def circle(self, style: str, centre: np.ndarray, radius: float) -> None:
        """A circle about centre."""

    def marker(self, style: str, point: np.ndarray) -> None:
        """A marker at the point."""


def spring_path(a, b, coils: int = 8, width: float = 0.06) -> np.ndarray:
    """A zig-zag from a to b (2-vectors): ``2·coils`` kinks between two straight ends."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = b - a
    length = float(np.hypot(*d))
    if length == 0:
        return np.array([a, b])
    u = d / length
    normal = np.array([-u[1], u[0]])
    kinks = 2 * coils + 1
    s = np.concatenate([[0.0], 0.1 + 0.8 * np.linspace(0, 1, kinks), [1.0]])
    offsets = np.zeros_like(s)
    offsets[2:-2] = np.where(np.arange(2, len(s) - 2) % 2 == 0, 1, -1) * width * max(length, 0.3)
    return a + np.outer(s * length, u) + np.outer(offsets, normal)


@dataclass(frozen=True)
class Primitive:
    """A drawing primitive: its points (see the module), its sizes, how it draws itself."""

    kind: ClassVar[str] = ""

    def points(self) -> tuple:
        """The points it is drawn from, in order."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name in _POINT_FIELDS)

    def sizes(self) -> tuple:
        """Its lengths (a radius), expressions of the parameters."""
        return tuple(getattr(self, f.name) for f in fields(self) if f.name in _SIZE_FIELDS)

    def draw(self, pen: Pen, points: Sequence[np.ndarray], sizes: Sequence[float]) -> None:
        """Draw on ``pen`` with the points and sizes evaluated (in the view's plane)."""
        raise NotImplementedError

    def to_data(self, point_index: Sequence[int], size_index: Sequence[int]) -> dict[str, Any]:
        """Plain data for another renderer: the kind and indices into evaluated arrays."""
        data: dict[str, Any] = {"kind": self.kind, "points": list(point_index)}
        if size_index:
            data["sizes"] = list(size_index)
        for f in fields(self):
            if f.name not in _POINT_FIELDS and f.name not in _SIZE_FIELDS:
                data[f.name] = getattr(self, f.name)
        return data


_POINT_FIELDS = {"a", "b", "at", "centre"}
_SIZE_FIELDS = {"radius"}


@dataclass(frozen=True)
class Rod(Primitive):
    """A rigid massless rod from a to b."""

    a: Point
    b: Point
    kind: ClassVar[str] = "rod"

    def draw(self, pen, points, sizes):
        """A straight line from a to b."""
        pen.line(self.kind, np.array(points))


@dataclass(frozen=True)
class Rope(Rod):
    """A taut rope from a to b."""

    kind: ClassVar[str] = "rope"


@dataclass(frozen=True)
class Track(Rod):
    """A rail or guide from a to b (drawn dashed)."""

    kind: ClassVar[str] = "track"


@dataclass(frozen=True)
class Spring(Primitive):
    """A coil spring from a to b."""

    a: Point
    b: Point
    coils: int = 8
    kind: ClassVar[str] = "spring"

    def draw(self, pen, points, sizes):
        """A zig-zag from a to b."""
        pen.line(self.kind, spring_path(points[0], points[1], self.coils))


@dataclass(frozen=True)
class Support(Primitive):
    """A fixed (or driven) support, drawn as a small triangle."""

    at: Point
    kind: ClassVar[str] = "support"

    def draw(self, pen, points, sizes):
        """A marker at the support."""
        pen.marker(self.kind, points[0])


@dataclass(frozen=True)
class Pulley(Primitive):
    """A pulley wheel of the given radius about its centre."""

    centre: Point
    radius: Any
    kind: ClassVar[str] = "pulley"

    def draw(self, pen, points, sizes):
        """A circle about the centre."""
        pen.circle(self.kind, points[0], sizes[0])


@dataclass(frozen=True)
class Circle(Pulley):
    """A hoop or guide circle (an outline)."""

    kind: ClassVar[str] = "circle"


@dataclass(frozen=True)
class View:
    """Which Cartesian axes a figure shows, and how the particles are drawn.

    ``axes``: the two components drawn (default (0, 1) in the plane, (0, 2) in space);
    ``y_down``: the second axis points down (the text's pendulums); ``hide``: particles drawn
    without a dot (a pulley's own mass); ``positions``: where each particle is drawn, when not
    at its position (sympy vectors in q and t).
    """

    axes: tuple[int, int] | None = None
    y_down: bool = False
    hide: tuple[int, ...] = ()
    positions: tuple | None = None

    def axes_for(self, dimension: int) -> tuple[int, int]:
        """The two Cartesian components drawn for a system of ``dimension`` components."""
        if self.axes is not None:
            return tuple(self.axes)  # type: ignore[return-value]
        return (0, 1) if dimension == 2 else (0, 2)


@dataclass(frozen=True)
class Layout:
    """A sketch flattened for evaluation: every point and size once, primitives by index.

    ``moving``: the points that are not particles, as sympy vectors of the system's dimension
    (fixed points included, as constant vectors); the evaluated array holds the N particles
    first, then these. ``particles``: where each particle is drawn, an index into that array.
    ``items``: (primitive, point indices, size indices).
    """

    moving: tuple
    sizes: tuple
    particles: tuple[int, ...]
    items: tuple


def _as_point(ref, dimension: int, n_particles: int):
    """A particle index (int) or a sympy column vector of the system's dimension."""
    if isinstance(ref, bool):
        raise LagrangeTypeError(f"sketch point {ref!r} is a bool; give an index or a point.")
    if isinstance(ref, int | np.integer):
        if not 0 <= int(ref) < n_particles:
            raise LagrangeError(
                f"sketch point {ref} names particle {ref}, but the system has {n_particles}."
            )
        return int(ref)
    if isinstance(ref, sp.MatrixBase | tuple | list):
        entries = list(ref)
    else:
        raise LagrangeTypeError(
            f"sketch point {ref!r} is neither a particle index, a tuple nor a sympy vector."
        )
    if len(entries) > dimension:
        raise LagrangeError(
            f"sketch point {ref} has {len(entries)} components; the system has {dimension}."
        )
    entries = [as_expression(e, "sketch point component") for e in entries]
    return sp.Matrix(entries + [0] * (dimension - len(entries)))


def layout(sketch: Sequence[Primitive], view: View, n_particles: int, dimension: int) -> Layout:
    """Flatten a sketch (and the view's drawn positions) into evaluable points and sizes."""
    moving: list = []

    def index(point) -> int:
        if isinstance(point, int):
            return point
        for k, known in enumerate(moving):
            if known == point:
                return n_particles + k
        moving.append(point)
        return n_particles + len(moving) - 1

    if view.positions is not None:
        if len(view.positions) != n_particles:
            raise LagrangeError(
                f"the view draws {len(view.positions)} particle position(s); the system has "
                f"{n_particles}."
            )
        drawn = [_as_point(r, dimension, n_particles) for r in view.positions]
        particles = tuple(index(p) for p in drawn)
    else:
        particles = tuple(range(n_particles))
    sizes: list = []
    items = []
    for primitive in sketch:
        if not isinstance(primitive, Primitive):
            raise LagrangeTypeError(
                f"sketch item {primitive!r} is not a sketch primitive (Rod, Spring, Pulley, …)."
            )
        points = [index(_as_point(p, dimension, n_particles)) for p in primitive.points()]
        size_index = []
        for s in primitive.sizes():
            sizes.append(as_expression(s, f"size of {primitive.kind}"))
            size_index.append(len(sizes) - 1)
        items.append((primitive, tuple(points), tuple(size_index)))
    return Layout(tuple(moving), tuple(sizes), particles, tuple(items))


def chain(n: int) -> list[Primitive]:
    """A support at the origin and rods through particles 0 … n−1: the default plane sketch."""
    items: list[Primitive] = [Support((0, 0))]
    previous: Point = (0, 0)
    for i in range(n):
        items.append(Rod(previous, i))
        previous = i
    return items
