"""Particles and systems: a cached view over the pure functions of the library.

A :class:`System` is built from particle positions r_i(q, t) in Cartesian
components — the transformation relations of §2-1 — and from them everything
else follows, each by one function of :mod:`lagrange_lib.equations`:

    kinetic_energy_parts   E_c = ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀
    generalized_forces     Φ_α = Σ_i F_i · ∂r_i/∂q_α
    christoffel_forcing    M q̈ = F
    energy_function_from_parts   h = T₂ − T₀ + U

Each property computes its quantity once, on first use, on plain symbols (see
``lagrange_lib._plain``), and hands it back in q(t), q̇(t), q̈(t). ``compile`` and
``simulate`` turn the equations into numbers through :mod:`lagrange_lib.numerics`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp

from ._plain import PlainCoordinates
from ._simplify import is_zero
from .coordinates import as_expression, as_force, as_position, as_sequence, check_coordinates, t
from .equations import (
    christoffel_forcing,
    energy_function,
    energy_function_from_parts,
    generalized_forces,
    kinetic_energy_parts,
    lagrange_equations,
    linear_in_accelerations,
    solve_jointly,
)
from .errors import LagrangeTypeError, MassError, PositionError, StateError
from .numerics import (
    DEFAULT_ATOL,
    DEFAULT_METHOD,
    DEFAULT_RTOL,
    SOLVE_SYMBOLICALLY_UP_TO,
    BoundModel,
    BoundPoints,
    ModelCode,
    ModelSpec,
    PointsCode,
    Trajectory,
    bind_parameters,
    generate,
    generate_points,
)
from .numerics import simulate as _simulate
from .numerics import simulate_ensemble as _simulate_ensemble
from .sketch import Layout, Primitive, View, chain, layout

__all__ = ["Particle", "System"]


@dataclass(frozen=True)
class Particle:
    """A point mass m at r(q, t), its transformation relation in 2 or 3 components  (§2-1)."""

    mass: sp.Expr
    position: sp.Matrix

    def __init__(self, mass, position):
        if isinstance(mass, str):
            raise LagrangeTypeError(
                f"mass {mass!r} is a string; use a sympy symbol or number, e.g. sympy.Symbol('m')."
            )
        mass = as_expression(mass, "mass")
        if (
            mass.is_zero
            or mass.is_negative
            or mass.is_extended_real is False
            or mass.has(sp.oo, -sp.oo, sp.I)
        ):
            raise MassError(f"mass {mass} must be a positive, finite number or symbol.")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "position", as_position(position, what="particle position"))


class System:
    """A mechanical system of point masses described by generalized coordinates  (§2-1 to §2-7).

    Parameters
    ----------
    particles : Particle or sequence of Particle
        The point masses; their positions are the transformation relations r_i(q, t).
    coordinates : sequence of functions of t
        The generalized coordinates q_α (made with :func:`~lagrange_lib.coordinates`).
    potential : sympy expression, optional
        U(q, t) (or a generalized potential U(q, q̇, t)).
    forces : sequence of vectors, optional
        One Cartesian force per particle for the non-conservative part (0 for none).
    sketch : sequence of sketch primitives, optional
        How the figures draw the system (:mod:`lagrange_lib.sketch`); by default, in the
        plane, a chain of rods from the origin through the particles.
    view : View, optional
        Which axes the figures show, and how the particles are drawn.
    """

    def __init__(self, particles, coordinates, potential=0, forces=None, *, sketch=None, view=None):
        if isinstance(particles, Particle):
            particles = [particles]
        particles = tuple(as_sequence(particles, "particles"))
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
        self.potential = as_expression(potential, "potential")
        self._check_positions()
        self.forces = self._check_forces(forces)
        if view is not None and not isinstance(view, View):
            raise LagrangeTypeError(f"view must be a lagrange_lib.sketch.View, got {view!r}.")
        self.view = view if view is not None else View()
        if sketch is None:
            sketch = chain(len(particles)) if self.dimension == 2 else []
        self.sketch: tuple[Primitive, ...] = tuple(as_sequence(sketch, "sketch"))
        self._check_sketch()  # a malformed sketch is refused now, not at the first figure

    def _check_positions(self):
        names = {str(c): c for c in self.coordinates}
        for i, p in enumerate(self.particles):
            stray = {
                f
                for f in p.position.atoms(sp.core.function.AppliedUndef)
                if f not in self.coordinates
            }
            twins = sorted(str(f) for f in stray if str(f) in names)
            if twins:
                raise PositionError(
                    f"position of particle {i} uses {', '.join(twins)} with other assumptions "
                    "than the coordinate of that name; make both with coordinates()."
                )
            if stray:
                raise PositionError(
                    f"position of particle {i} depends on {', '.join(sorted(map(str, stray)))}, "
                    f"which is not among the coordinates {', '.join(map(str, self.coordinates))};"
                    " add it to them."
                )
            if p.position.has(sp.Derivative):
                raise PositionError(
                    f"position of particle {i} contains a velocity; a transformation relation "
                    "r(q, t) depends on coordinates and time only."
                )

    def _check_forces(self, forces):
        if forces is None:
            return None
        forces = as_sequence(forces, "forces")
        if len(forces) != len(self.particles):
            raise PositionError(
                f"forces: give one force vector per particle ({len(self.particles)}), "
                f"got {len(forces)}; use zeros for particles without one."
            )
        return tuple(
            as_force(f, self.dimension, what=f"force on particle {i}") for i, f in enumerate(forces)
        )

    # --- what the transformation relations give at once -------------------------------

    @property
    def positions(self) -> tuple[sp.Matrix, ...]:
        """r_i(q, t) for every particle, in Cartesian components  (§2-1)."""
        return tuple(p.position for p in self.particles)

    @property
    def masses(self) -> tuple[sp.Expr, ...]:
        """m_i for every particle."""
        return tuple(p.mass for p in self.particles)

    @property
    def dof(self) -> int:
        """n, the number of generalized coordinates, one per degree of freedom  (§2-1)."""
        return len(self.coordinates)

    @cached_property
    def _plain(self) -> PlainCoordinates:
        return PlainCoordinates.of(self.coordinates)

    @cached_property
    def _plain_positions(self) -> tuple[sp.Matrix, ...]:
        return tuple(self._plain.plain(r) for r in self.positions)

    @property
    def jacobians(self) -> tuple[sp.Matrix, ...]:
        """∂r_i/∂q_α for every particle, a (components × n) matrix each  (§2-2)."""
        return tuple(self._plain.unplain(r.jacobian(self._plain.q)) for r in self._plain_positions)

    @property
    def velocities(self) -> tuple[sp.Matrix, ...]:
        """ṙ_i = Σ_α ∂r_i/∂q_α q̇_α + ∂r_i/∂t for every particle  (§2-2)."""
        qdot = sp.Matrix(self._plain.qdot)
        return tuple(
            self._plain.unplain(r.jacobian(self._plain.q) * qdot + r.diff(t))
            for r in self._plain_positions
        )

    @cached_property
    def is_scleronomic(self) -> bool:
        """True when no transformation relation depends on t explicitly  (§2-7)."""
        return not any(r.has(t) for r in self._plain_positions)

    @cached_property
    def _kinetic_parts(self) -> tuple[sp.Matrix, sp.Matrix, sp.Expr]:
        return kinetic_energy_parts(self.masses, self._plain_positions, self._plain)

    @property
    def mass_matrix(self) -> sp.Matrix:
        """M(q, t), with E_c = ½ Σ M_αβ q̇_α q̇_β + …  (§2-6).

        M_αβ = Σ_i m_i ∂r_i/∂q_α · ∂r_i/∂q_β; for one particle M = m g with g the metric
        tensor of the coordinates.
        """
        return self._plain.unplain(self._kinetic_parts[0])

    @property
    def metric(self) -> sp.Matrix:
        """The mass matrix, under the name the text's §2-6 suggests (an alias of mass_matrix)."""
        return self.mass_matrix

    @property
    def kinetic_energy_parts(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """(T₂, T₁, T₀), the parts of E_c quadratic, linear and free of the velocities.

        T₂ = ½ q̇ᵀ M q̇, T₁ = Σ_α b_α q̇_α with b_α = Σ_i m_i ∂r_i/∂q_α · ∂r_i/∂t, and
        T₀ = ½ Σ_i m_i (∂r_i/∂t)². T₁ and T₀ vanish for a scleronomic system.
        """
        M, b, T0 = self._kinetic_parts
        v = sp.Matrix(self._plain.qdot)
        parts = ((v.T * M * v)[0] / 2, (b.T * v)[0], T0)
        T2, T1, T0 = (self._plain.unplain(e) for e in parts)
        return T2, T1, T0

    @cached_property
    def _plain_kinetic(self) -> sp.Expr:
        M, b, T0 = self._kinetic_parts
        v = sp.Matrix(self._plain.qdot)
        return (v.T * M * v)[0] / 2 + (b.T * v)[0] + T0

    @property
    def kinetic_energy(self) -> sp.Expr:
        """E_c = ½ Σ_i m_i ṙ_i², written as ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀  (§2-3)."""
        return self._plain.unplain(self._plain_kinetic)

    @cached_property
    def _plain_potential(self) -> sp.Expr:
        return self._plain.plain(self.potential)

    @cached_property
    def _plain_lagrangian(self) -> sp.Expr:
        return self._plain_kinetic - self._plain_potential

    @property
    def lagrangian(self) -> sp.Expr:
        """L = E_c − U  (§2-5)."""
        return self._plain.unplain(self._plain_lagrangian)

    @cached_property
    def _plain_generalized_forces(self) -> tuple:
        if self.forces is None:
            return tuple(sp.Integer(0) for _ in self.coordinates)
        forces = [self._plain.plain(f) for f in self.forces]
        return tuple(generalized_forces(forces, self._plain_positions, self._plain))

    @property
    def generalized_forces(self) -> tuple:
        """Φ_α = Σ_i F_i · ∂r_i/∂q_α of the non-conservative forces (zeros if none)  (§2-2)."""
        return tuple(self._plain.unplain(f) for f in self._plain_generalized_forces)

    @cached_property
    def _plain_momenta(self) -> tuple:
        return tuple(sp.diff(self._plain_lagrangian, v) for v in self._plain.qdot)

    @property
    def momenta(self) -> tuple:
        """p_α = ∂L/∂q̇_α, the generalized momenta  (§2-4)."""
        return tuple(self._plain.unplain(p) for p in self._plain_momenta)

    # --- the equations of motion ---------------------------------------------------------

    @cached_property
    def _velocity_dependent_potential(self) -> bool:
        return self._plain_potential.has(*self._plain.qdot)

    @cached_property
    def _plain_equations_of_motion(self) -> tuple[sp.Matrix, sp.Matrix]:
        P = self._plain
        if self._velocity_dependent_potential:
            eqs = lagrange_equations(self._plain_lagrangian, P, self._plain_generalized_forces)
            return linear_in_accelerations(eqs, P)
        M, b, T0 = self._kinetic_parts
        F = christoffel_forcing(M, b, T0, self._plain_potential, self._plain_generalized_forces, P)
        return M, F

    @property
    def equations_of_motion(self) -> tuple[sp.Matrix, sp.Matrix]:
        """(M, F) with M(q, t) q̈ = F(q, q̇, t), Lagrange's equations linear in q̈  (§2-3)."""
        M, F = self._plain_equations_of_motion
        return self._plain.unplain(M), self._plain.unplain(F)

    @property
    def equations(self) -> tuple:
        """Lagrange residuals d/dt(∂L/∂q̇_α) − ∂L/∂q_α − Φ_α, one per coordinate  (§2-3, §2-5).

        Each equals M q̈ − F; a motion makes every one of them zero.
        """
        M, F = self._plain_equations_of_motion
        E = M * sp.Matrix(self._plain.qddot) - F
        return tuple(self._plain.unplain(e) for e in E)

    @cached_property
    def _plain_accelerations(self) -> sp.Matrix:
        M, F = self._plain_equations_of_motion
        return solve_jointly(M, F, self.coordinates)

    @property
    def accelerations(self) -> dict:
        """{q̈_α → expression}, M q̈ = F solved for all accelerations together  (§2-3)."""
        acc = self._plain_accelerations
        return {c.diff(t, 2): self._plain.unplain(acc[i]) for i, c in enumerate(self.coordinates)}

    # --- first integrals -----------------------------------------------------------------

    @cached_property
    def _plain_energy_function(self) -> sp.Expr:
        if self._velocity_dependent_potential:
            return energy_function(self._plain_lagrangian, self._plain)
        M, _, T0 = self._kinetic_parts
        return energy_function_from_parts(M, T0, self._plain_potential, self._plain)

    @property
    def energy_function(self) -> sp.Expr:
        """h = Σ_α p_α q̇_α − L, the Jacobi integral (= T₂ − T₀ + U)  (§2-5, §2-7).

        Conserved when ∂L/∂t = 0 and there are no generalized forces Φ; it equals the
        energy E_c + U only when the system is scleronomic.
        """
        return self._plain.unplain(self._plain_energy_function)

    @cached_property
    def _plain_power(self) -> sp.Expr:
        """dh/dt on a motion: Σ_α Φ_α q̇_α − ∂L/∂t."""
        work = sp.Add(
            *[f * v for f, v in zip(self._plain_generalized_forces, self._plain.qdot, strict=True)]
        )
        return work - sp.diff(self._plain_lagrangian, t)

    @cached_property
    def cyclic_coordinates(self) -> tuple:
        """The coordinates absent from L (∂L/∂q_α = 0), whose momenta are conserved  (§2-4)."""
        L = self._plain_lagrangian
        return tuple(
            c for c, q in zip(self.coordinates, self._plain.q, strict=True) if is_zero(L.diff(q))
        )

    @property
    def conserved_quantities(self) -> dict:
        """{name → expression} of the first integrals the Lagrangian shows at once  (§2-4, §2-5).

        ``p_<q>`` for each cyclic coordinate q on which Φ does no work (Φ_q = 0), and
        ``h``, the energy function, when ∂L/∂t = 0 and there are no generalized forces.
        """
        out = {}
        for c in self.cyclic_coordinates:
            i = self.coordinates.index(c)
            if is_zero(self._plain_generalized_forces[i]):
                out[f"p_{c.func}"] = self.momenta[i]
        if is_zero(self._plain_power):
            out["h"] = self.energy_function
        return out

    @cached_property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """Every symbol other than t on which the system depends (masses, lengths, g …)."""
        exprs = [*self.positions, *self.masses, self.potential, *(self.forces or ())]
        free = set().union(*(sp.sympify(e).free_symbols for e in exprs)) - {t}
        return tuple(sorted(free, key=str))

    # --- numbers ---------------------------------------------------------------------------

    @cached_property
    def _model_code(self) -> ModelCode:
        """The generated code of M q̈ = F, h, T, U and dh/dt; made once per system."""
        P = self._plain
        M, F = self._plain_equations_of_motion
        solved = self._plain_accelerations if self.dof <= SOLVE_SYMBOLICALLY_UP_TO else None
        power = self._plain_power
        spec = ModelSpec(
            M=M,
            F=F,
            q=P.q,
            qdot=P.qdot,
            parameters=self.parameters,
            names=P.names,
            solved=solved,
            energy=self._plain_energy_function,
            kinetic=self._plain_kinetic,
            potential=self._plain_potential,
            power=None if is_zero(power) else power,
        )
        return generate(spec)

    @cached_property
    def _positions_code(self) -> PointsCode:
        """The generated code of r_i(q, t): cheap, and separate from the dynamics."""
        return generate_points(
            self._plain_positions, self._plain.q, self.parameters, dimension=self.dimension
        )

    @cached_property
    def _layout(self) -> Layout:
        return layout(self.sketch, self.view, len(self.particles), self.dimension)

    @cached_property
    def _drawing_code(self) -> PointsCode:
        points = [self._plain.plain(r) for r in self._layout.moving]
        return generate_points(
            points, self._plain.q, self.parameters, self._layout.sizes, dimension=self.dimension
        )

    def _check_sketch(self):
        known = set(self.parameters) | {t}
        for item in (*self._layout.moving, *self._layout.sizes):
            stray = sp.sympify(item).free_symbols - known
            undefined = {
                f
                for f in sp.sympify(item).atoms(sp.core.function.AppliedUndef)
                if f not in self.coordinates
            }
            if stray or undefined:
                names = ", ".join(sorted(map(str, stray | undefined)))
                raise PositionError(
                    f"the sketch uses {names}, which is neither a coordinate nor a parameter "
                    "of the system; draw with the system's own symbols."
                )

    def compile(self, parameters: Mapping) -> BoundModel:
        """A numeric model for ``scipy.integrate.solve_ivp``: ``rhs(t, y)``, ``energy``, positions.

        ``parameters`` gives a number for every symbol of :attr:`parameters`, keyed by
        symbol or by name. The code is generated once per system; compiling for new
        values only binds them.

        >>> from lagrange_lib.catalogue import simple_pendulum
        >>> model = simple_pendulum().compile({"m": 1, "l": 1, "g": 9.81})
        >>> model.rhs(0.0, [0.5, 0.0])
        array([ 0.        , -4.70316...])
        """
        values = bind_parameters(self.parameters, parameters)
        return self._model_code.bind(values, points=self._positions_code.bind(values))

    def _bound_positions(self, parameters: Mapping) -> BoundPoints:
        return self._positions_code.bind(bind_parameters(self.parameters, parameters))

    def positions_at(self, parameters: Mapping, q: Sequence[float], time: float = 0.0):
        """Cartesian positions r_i(q, t) of every particle at the configuration(s) q.

        ``q`` holds one value per coordinate, shape (n,), giving an array of shape
        (N, dimension); or a batch of configurations, shape (k, n), giving (k, N, dimension).
        """
        points = self._bound_positions(parameters)
        configuration = self._configuration(q, time)
        return points(configuration.T, float(time))

    def _configuration(self, q, time) -> np.ndarray:
        try:
            q = np.asarray(q, dtype=float)
            time = float(time)
        except (TypeError, ValueError, OverflowError):
            raise StateError(
                f"a configuration is {self.dof} number(s) (one per coordinate "
                f"{', '.join(map(str, self.coordinates))}) and a time, got q={q!r}, time={time!r}."
            ) from None
        if not np.all(np.isfinite(q)) or not np.isfinite(time):
            raise StateError(f"the configuration q={q.tolist()} at time {time} is not finite.")
        if q.ndim not in (1, 2) or q.shape[-1] != self.dof:
            raise StateError(
                f"a configuration gives {self.dof} coordinate value(s) "
                f"({', '.join(map(str, self.coordinates))}); got an array of shape {q.shape}."
            )
        return q

    def drawing(self, parameters: Mapping):
        """(layout, drawn points) for figures: the sketch flattened and its points bound.

        The points callable takes configurations q of shape (n, m) and times (m,) and gives
        the array (m, N + P, dim) of the N particles followed by the sketch's P other points.
        """
        values = bind_parameters(self.parameters, parameters)
        positions = self._positions_code.bind(values)
        extra = self._drawing_code.bind(values)

        def points(q, times):
            q = np.asarray(q, dtype=float)
            return np.concatenate([positions(q, times), extra(q, times)], axis=-2)

        return self._layout, points, extra.sizes

    def initial_state(self, initial) -> np.ndarray:
        """A flat state [q…, q̇…] from a sequence, or from a dict keyed by coordinate and velocity.

        Dict keys are the coordinates (``phi`` or ``"phi"``) and velocities (``phi.diff(t)``
        or ``"phi_dot"``); a velocity left out is zero, a coordinate left out is an error.
        """
        names = list(self._plain.names)
        if isinstance(initial, Mapping):
            given = {self.state_name(key): value for key, value in initial.items()}
            known = self.state_names
            unknown = sorted(set(given) - set(known))
            if unknown:
                raise StateError(
                    f"unknown initial value(s) for {', '.join(unknown)}; the state is "
                    f"{', '.join(known)}."
                )
            missing = [n for n in names if n not in given]
            if missing:
                raise StateError(f"no initial value for the coordinate(s) {', '.join(missing)}.")
            flat = [given[n] for n in names] + [given.get(f"{n}_dot", 0.0) for n in names]
        else:
            if isinstance(initial, str) or initial is None:
                raise StateError(
                    f"initial must be a dict or a sequence of numbers, got {initial!r}."
                )
            flat = initial
        try:
            state = np.asarray(flat, dtype=float)
        except (TypeError, ValueError, OverflowError):
            raise StateError(f"the initial state {initial!r} is not made of numbers.") from None
        if state.shape != (2 * self.dof,):
            raise StateError(
                f"an initial state holds {2 * self.dof} numbers "
                f"({', '.join(map(str, self.coordinates))} and their velocities); "
                f"got shape {state.shape}."
            )
        return state

    @property
    def state_names(self) -> tuple[str, ...]:
        """The names of the state's components, the coordinates and then ``<name>_dot``."""
        names = self._plain.names
        return (*names, *(f"{n}_dot" for n in names))

    def state_name(self, key) -> str:
        """The state name of a key: a coordinate or its name, a velocity q.diff(t) or "q_dot"."""
        if isinstance(key, str):
            return key
        if isinstance(key, sp.Derivative) and key.expr in self.coordinates:
            return f"{key.expr.func}_dot"
        if key in self.coordinates:
            return str(key.func)
        return str(key)

    def simulate(
        self,
        parameters: Mapping,
        initial,
        t_span,
        t_eval=None,
        method: str = DEFAULT_METHOD,
        rtol: float = DEFAULT_RTOL,
        atol: float = DEFAULT_ATOL,
        **options,
    ) -> Trajectory:
        """Integrate the motion and return a :class:`~lagrange_lib.numerics.Trajectory`.

        ``initial``: a flat sequence [q…, q̇…] or a dict (see :meth:`initial_state`).
        The defaults (DOP853, rtol = atol = 1e-11) keep the energy drift of the double
        pendulum below 1e-9 over 20 s; other ``solve_ivp`` options pass through.

        >>> from lagrange_lib.catalogue import simple_pendulum
        >>> p = simple_pendulum()
        >>> (phi,) = p.coordinates
        >>> run = p.simulate({"m": 1, "l": 1, "g": 9.81}, {phi: 0.3}, (0, 2))
        >>> run.energy_drift < 1e-9
        True
        """
        model = self.compile(parameters)
        return _simulate(
            model, self.initial_state(initial), t_span, t_eval, method, rtol, atol, **options
        )

    def simulate_ensemble(self, parameters: Mapping, initial, t_span, t_eval=None, **options):
        """Integrate many initial states at once (shape (k, 2n)); returns (t, Y[k, 2n, m])."""
        return _simulate_ensemble(self.compile(parameters), initial, t_span, t_eval, **options)

    def __repr__(self) -> str:
        return (
            f"System({len(self.particles)} particle(s), coordinates "
            f"({', '.join(map(str, self.coordinates))}))"
        )
