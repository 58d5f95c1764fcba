"""Plain symbols for q(t), q̇(t), q̈(t): the library differentiates on these.

A coordinate q(t), its velocity q̇ and its acceleration q̈ are replaced by three independent
symbols; partial derivatives are taken on those, and the total time derivative is the chain
rule

    d/dt f(q, q̇, t) = Σ_α (∂f/∂q_α q̇_α + ∂f/∂q̇_α q̈_α) + ∂f/∂t .

Results are handed back in terms of q(t), q̇(t), q̈(t), so that they print the way the text
writes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from .coordinates import as_sequence, check_coordinates, t, total_time_derivative
from .errors import CoordinateError, LagrangeError

__all__ = ["PlainCoordinates", "plain_or_functions"]


@dataclass(frozen=True)
class PlainCoordinates:
    """The plain symbols (q, q̇, q̈) standing for coordinates q(t) and their derivatives."""

    coordinates: tuple
    q: tuple
    qdot: tuple
    qddot: tuple
    _to_plain: dict = field(init=False, repr=False, compare=False)
    _from_plain: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        to_plain = {}
        for c, a, v, q in zip(self.coordinates, self.qddot, self.qdot, self.q, strict=True):
            to_plain[c.diff(t, 2)] = a
            to_plain[c.diff(t)] = v
            to_plain[c] = q
        object.__setattr__(self, "_to_plain", to_plain)
        object.__setattr__(self, "_from_plain", {v: k for k, v in to_plain.items()})

    @classmethod
    def of(cls, coords) -> PlainCoordinates:
        """Fresh plain symbols for the coordinates ``coords`` (functions of t)."""
        coords = check_coordinates(coords)
        names = [str(c.func) for c in coords]
        return cls(
            coords,
            tuple(sp.Dummy(n, real=True) for n in names),
            tuple(sp.Dummy(f"{n}_dot", real=True) for n in names),
            tuple(sp.Dummy(f"{n}_ddot", real=True) for n in names),
        )

    @property
    def names(self) -> tuple[str, ...]:
        """The coordinates' names, in order."""
        return tuple(str(c.func) for c in self.coordinates)

    def plain(self, expr):
        """expr with q(t), q̇(t), q̈(t) replaced by the plain symbols."""
        expr = sp.sympify(expr)
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(self.plain)
        for d in expr.atoms(sp.Derivative) if expr.has(sp.Derivative) else ():
            if d.expr in self.coordinates and d.derivative_count > 2:
                raise LagrangeError(
                    f"{d} appears; Lagrangians and forces may depend on "
                    f"{d.expr} and its first derivative only."
                )
        return expr.xreplace(self._to_plain)

    def unplain(self, expr):
        """expr with the plain symbols replaced by q(t), q̇(t), q̈(t)."""
        expr = sp.sympify(expr)
        if isinstance(expr, sp.MatrixBase):
            return expr.applyfunc(self.unplain)
        return expr.xreplace(self._from_plain)

    def time_derivative(self, expr):
        """d/dt of a plain expression in q, q̇, t (chain rule, nothing evaluated as a function)."""
        return total_time_derivative(expr, self.q, self.qdot, self.qddot)


def plain_or_functions(coords) -> tuple[tuple, PlainCoordinates | None]:
    """Coordinates given as plain symbols or as functions of t: (symbols, back-map or None)."""
    if isinstance(coords, sp.Basic) and not isinstance(coords, sp.Tuple):
        coords = (coords,)
    coords = tuple(as_sequence(coords, "coordinates"))
    if coords and all(isinstance(c, sp.Symbol) for c in coords):
        for c in coords:
            if coords.count(c) > 1:
                raise CoordinateError(f"coordinate {c} appears twice; list each coordinate once.")
        return coords, None
    plain = PlainCoordinates.of(coords)
    return plain.q, plain
