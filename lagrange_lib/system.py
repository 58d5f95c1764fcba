"""Particles and systems: a cached view over the pure functions of the library  (§2-1).

A :class:`System` is built from particle positions r_i(q, t) in Cartesian
components — the transformation relations of §2-1 — and from them everything
else follows.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp

from .coordinates import as_position, check_coordinates, t
from .errors import LagrangeTypeError, ParameterError, PositionError

__all__ = ["Particle", "System"]


@dataclass(frozen=True)
class Particle:
    """A point mass m at the position r(q, t), a 2- or 3-component sympy Matrix."""

    mass: sp.Expr
    position: sp.Matrix

    def __init__(self, mass, position):
        if isinstance(mass, str):
            raise LagrangeTypeError(
                f"mass {mass!r} is a string; use a sympy symbol or number, e.g. sympy.Symbol('m')."
            )
        try:
            mass = sp.sympify(mass)
        except sp.SympifyError:
            raise LagrangeTypeError(f"mass {mass!r} is not a number or sympy expression.") from None
        if not isinstance(mass, sp.Expr) or mass.is_zero or mass.is_negative:
            raise PositionError(f"mass {mass} must be a positive number or symbol.")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "position", as_position(position, what="particle position"))


class System:
    """A mechanical system of point masses described by generalized coordinates.

    ``particles``: the :class:`Particle` s, whose positions are the transformation
    relations r_i(q, t). ``coordinates``: the generalized coordinates q_α (functions of
    :data:`~lagrange_lib.t`). ``potential``: U(q, t). ``forces``: one Cartesian force
    vector per particle for the non-conservative part (or ``None``).
    """

    def __init__(self, particles, coordinates, potential=0, forces=None):
        if isinstance(particles, Particle):
            particles = [particles]
        particles = tuple(particles)
        if not particles:
            raise PositionError("a system needs at least one Particle.")
        for p in particles:
            if not isinstance(p, Particle):
                raise LagrangeTypeError(
                    f"{p!r} is not a Particle; build particles as Particle(mass, position)."
                )
        dims = {p.position.shape[0] for p in particles}
        if len(dims) != 1:
            raise PositionError(
                "all particle positions must have the same number of components "
                f"(got {sorted(dims)}); write plane problems with 2 and space problems with 3."
            )
        self.particles = particles
        self.coordinates = check_coordinates(coordinates)
        self.dimension = dims.pop()
        self.potential = sp.sympify(potential)
        self._check_positions()
        self.forces = self._check_forces(forces)

    def _check_positions(self):
        for i, p in enumerate(self.particles):
            stray = {
                f
                for f in p.position.atoms(sp.core.function.AppliedUndef)
                if f not in self.coordinates
            }
            if stray:
                names = ", ".join(sorted(map(str, stray)))
                raise PositionError(
                    f"position of particle {i} depends on {names}, which is not among the "
                    f"coordinates {', '.join(map(str, self.coordinates))}; add it to them."
                )
            if p.position.has(sp.Derivative):
                raise PositionError(
                    f"position of particle {i} contains a velocity; a transformation relation "
                    "r(q, t) depends on coordinates and time only."
                )

    def _check_forces(self, forces):
        if forces is None:
            return None
        forces = list(forces)
        if len(forces) != len(self.particles):
            raise PositionError(
                f"forces: give one force vector per particle ({len(self.particles)}), "
                f"got {len(forces)}; use zeros for particles without one."
            )
        out = []
        for i, f in enumerate(forces):
            if isinstance(f, int | float | sp.Expr) and f == 0:
                out.append(sp.zeros(self.dimension, 1))
                continue
            vector = as_position(f, what=f"force on particle {i}")
            if vector.shape[0] != self.dimension:
                raise PositionError(
                    f"force on particle {i} has {vector.shape[0]} components; the positions "
                    f"have {self.dimension}."
                )
            out.append(vector)
        return tuple(out)

    # --- what the transformation relations give at once -------------------------------

    @property
    def positions(self) -> tuple[sp.Matrix, ...]:
        """r_i(q, t) for every particle, in Cartesian components."""
        return tuple(p.position for p in self.particles)

    @property
    def masses(self) -> tuple[sp.Expr, ...]:
        return tuple(p.mass for p in self.particles)

    @property
    def dof(self) -> int:
        """n: the number of generalized coordinates, one per degree of freedom  (§2-1)."""
        return len(self.coordinates)

    @cached_property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """Every symbol other than t on which the system depends (masses, lengths, g …)."""
        exprs = [*self.positions, *self.masses, self.potential]
        if self.forces is not None:
            exprs.extend(self.forces)
        free = set().union(*(sp.sympify(e).free_symbols for e in exprs)) - {t}
        return tuple(sorted(free, key=str))

    def _numeric_parameters(self, parameters: Mapping) -> dict:
        by_name = {}
        for key, value in dict(parameters or {}).items():
            name = key if isinstance(key, str) else str(key)
            by_name[name] = value
        known = {str(p) for p in self.parameters}
        unknown = sorted(set(by_name) - known)
        if unknown:
            raise ParameterError(
                f"unknown parameter(s) {', '.join(unknown)}; this system's parameters are "
                f"{', '.join(sorted(known)) or 'none'}."
            )
        values = {}
        for p in self.parameters:
            if str(p) not in by_name:
                raise ParameterError(
                    f"parameter {p} has no numeric value; pass it, e.g. {{'{p}': 1.0}}."
                )
            try:
                v = float(by_name[str(p)])
            except (TypeError, ValueError):
                raise ParameterError(
                    f"parameter {p} = {by_name[str(p)]!r} is not a number."
                ) from None
            if not np.isfinite(v):
                raise ParameterError(f"parameter {p} = {v} is not finite.")
            values[p] = v
        return values

    @cached_property
    def _position_function(self):
        """r_i(q, t; parameters) compiled once with numpy, for drawing and inverse checks."""
        plain = [sp.Dummy(str(c.func)) for c in self.coordinates]
        matrix = sp.Matrix.hstack(*self.positions).T
        matrix = matrix.subs(dict(zip(self.coordinates, plain, strict=True)))
        return sp.lambdify([plain, t, list(self.parameters)], list(matrix), "numpy")

    def positions_at(self, parameters: Mapping, q: Sequence[float], time: float = 0.0):
        """Cartesian positions r_i(q, t) of every particle at the configuration(s) q.

        ``q`` holds one value per coordinate, shape (n,), giving an array of shape
        (N, dimension); or a batch of configurations, shape (k, n), giving (k, N, dimension).
        """
        values = self._numeric_parameters(parameters)
        q = np.asarray(q, dtype=float)
        batch = q.ndim == 2
        if q.ndim not in (1, 2) or q.shape[-1] != self.dof:
            raise ParameterError(
                f"a configuration gives {self.dof} coordinate value(s) "
                f"({', '.join(map(str, self.coordinates))}); got an array of shape {q.shape}."
            )
        columns = q.T if batch else q
        flat = self._position_function(list(columns), time, [values[p] for p in self.parameters])
        k = q.shape[0] if batch else 1
        out = np.stack([np.broadcast_to(np.asarray(c, dtype=float), (k,)) for c in flat], axis=-1)
        out = out.reshape(k, len(self.particles), self.dimension)
        return out if batch else out[0]

    def __repr__(self) -> str:
        return (
            f"System({len(self.particles)} particle(s), coordinates "
            f"({', '.join(map(str, self.coordinates))}))"
        )
