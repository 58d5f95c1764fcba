"""Generalized coordinates and the standard transformation relations  (§2-1, §2-6).

The ground floor of the library. A generalized coordinate q_α is a sympy function
of the time symbol ``t``; a transformation relation is a position vector
r(q, t) written in Cartesian components.

>>> from lagrange_lib import t, coordinates, polar
>>> r, phi = coordinates("r phi")
>>> polar(r, phi)
Matrix([
[r(t)*cos(phi(t))],
[r(t)*sin(phi(t))]])
"""

from __future__ import annotations

from collections.abc import Iterable

import sympy as sp

from .errors import CoordinateError, LagrangeTypeError, PositionError

#: The time symbol every coordinate depends on.
t = sp.Symbol("t", real=True)

__all__ = [
    "t",
    "coordinates",
    "check_coordinates",
    "as_position",
    "cartesian",
    "polar",
    "cylindrical",
    "spherical",
]


def coordinates(names: str | Iterable[str]) -> tuple[sp.Function, ...]:
    """Generalized coordinates q_α(t) named by ``names``  (§2-1).

    ``names`` is a space- or comma-separated string (``"q1 q2"``) or an iterable of
    names. The result is always a tuple, also for a single name, so that
    ``(phi,) = coordinates("phi")`` reads the same as the two-coordinate case.
    Coordinates are real functions of :data:`t`.
    """
    split = names.replace(",", " ").split() if isinstance(names, str) else list(names)
    if not split:
        raise CoordinateError("coordinates() needs at least one name, e.g. coordinates('q1 q2').")
    for name in split:
        if not isinstance(name, str) or not name.isidentifier():
            raise CoordinateError(
                f"coordinate name {name!r} is not a valid identifier; "
                "use names such as 'phi' or 'q1'."
            )
    if len(set(split)) != len(split):
        repeated = sorted({n for n in split if split.count(n) > 1})
        raise CoordinateError(f"coordinate names repeat: {', '.join(repeated)}; give each once.")
    return tuple(sp.Function(name, real=True)(t) for name in split)


def check_coordinates(coords) -> tuple:
    """Validate a sequence of generalized coordinates and return it as a tuple.

    Each must be an undefined function of :data:`t` alone (as made by
    :func:`coordinates`), and none may repeat.
    """
    if isinstance(coords, sp.Basic):
        coords = (coords,)
    if isinstance(coords, str):
        raise LagrangeTypeError(
            f"coordinates must be sympy functions of t, not the string {coords!r}; "
            f"make them with coordinates({coords!r})."
        )
    try:
        coords = tuple(coords)
    except TypeError:
        raise LagrangeTypeError(
            f"coordinates must be a sequence of functions of t, got {type(coords).__name__}."
        ) from None
    if not coords:
        raise CoordinateError("a system needs at least one generalized coordinate.")
    for q in coords:
        if not isinstance(q, sp.Basic):
            raise LagrangeTypeError(
                f"coordinate {q!r} is a {type(q).__name__}, not a sympy function of t; "
                "make coordinates with coordinates('q1 q2')."
            )
        if not (isinstance(q, sp.core.function.AppliedUndef) and q.args == (t,)):
            raise CoordinateError(
                f"coordinate {q} is not a function of t alone; "
                f"write it as {sp.Function(str(q).split('(')[0])(t)}, e.g. with coordinates('{q}')."
            )
    seen = set()
    for q in coords:
        if q in seen:
            raise CoordinateError(f"coordinate {q} appears twice; list each coordinate once.")
        seen.add(q)
    return coords


def as_position(position, *, what: str = "position") -> sp.Matrix:
    """A position vector as a column ``sympy.Matrix`` of 2 or 3 Cartesian components."""
    if isinstance(position, str):
        raise LagrangeTypeError(
            f"{what} must be a sympy Matrix of Cartesian components, not the string {position!r}."
        )
    try:
        vector = sp.Matrix(position)
    except (TypeError, ValueError, sp.SympifyError) as exc:
        raise PositionError(
            f"{what} {position!r} cannot be read as a vector of components: {exc}"
        ) from None
    if vector.shape[1] != 1:
        vector = vector.T if vector.shape[0] == 1 else vector
    if vector.shape[1] != 1 or vector.shape[0] not in (2, 3):
        raise PositionError(
            f"{what} must have 2 or 3 Cartesian components, got shape {vector.shape}."
        )
    for component in vector:
        if not isinstance(component, sp.Expr) or isinstance(component, sp.MatrixBase):
            raise PositionError(f"{what} component {component!r} is not a scalar expression.")
    return vector


def cartesian(x, y, z=None) -> sp.Matrix:
    """r = x i + y j (+ z k): the identity map, g_ij = δ_ij  (§2-6)."""
    return sp.Matrix([x, y] if z is None else [x, y, z])


def polar(r, phi) -> sp.Matrix:
    """r = (r cos φ, r sin φ): plane polar coordinates, ds² = dr² + r² dφ²."""
    return sp.Matrix([r * sp.cos(phi), r * sp.sin(phi)])


def cylindrical(rho, phi, z) -> sp.Matrix:
    """r = (ρ cos φ, ρ sin φ, z): ds² = dρ² + ρ² dφ² + dz²  (§2-6)."""
    return sp.Matrix([rho * sp.cos(phi), rho * sp.sin(phi), z])


def spherical(r, theta, phi) -> sp.Matrix:
    """r = r e_r with e_r = (sin θ cos φ, sin θ sin φ, cos θ)  (§2-6).

    ds² = dr² + r² dθ² + r² sin²θ dφ².
    """
    return sp.Matrix(
        [
            r * sp.sin(theta) * sp.cos(phi),
            r * sp.sin(theta) * sp.sin(phi),
            r * sp.cos(theta),
        ]
    )
