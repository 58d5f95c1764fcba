"""Particles and systems: a cached view over the pure functions of the library.

A :class:`System` is built from particle positions r_i(q, t) in Cartesian
components — the transformation relations of §2-1 — and from them everything
else follows:

    ∂r_i/∂q_α (Jacobians)  →  ṙ_i = Σ_α ∂r_i/∂q_α q̇_α + ∂r_i/∂t
    E_c = ½ Σ_i m_i ṙ_i² = ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀,    M_αβ = Σ_i m_i ∂r_i/∂q_α · ∂r_i/∂q_β
    L = E_c − U,   Φ_α = Σ_i F_i · ∂r_i/∂q_α,   M q̈ = F (Christoffel symbols of M)

Every quantity is computed once, on first use, and cached.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp

from .coordinates import as_expression, as_position, as_sequence, check_coordinates, t
from .equations import (
    PlainCoordinates,
    collect_parameters,
    is_zero,
    lagrange_equations,
    linear_in_accelerations,
    solve_jointly,
    tidy,
)
from .errors import LagrangeTypeError, ParameterError, PositionError, StateError
from .numerics import (
    DEFAULT_ATOL,
    DEFAULT_METHOD,
    DEFAULT_RTOL,
    SOLVE_SYMBOLICALLY_UP_TO,
    CodeModel,
    Model,
    Trajectory,
    bind_parameters,
    generate,
)
from .numerics import simulate as _simulate
from .numerics import simulate_ensemble as _simulate_ensemble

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
            raise PositionError(f"mass {mass} must be a positive, finite number or symbol.")
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "position", as_position(position, what="particle position"))


class System:
    """A mechanical system of point masses described by generalized coordinates  (§2-1 to §2-7).

    ``particles``: the :class:`Particle` s, whose positions are the transformation
    relations r_i(q, t). ``coordinates``: the generalized coordinates q_α (functions of
    :data:`~lagrange_lib.coordinates.t`). ``potential``: U(q, t). ``forces``: one Cartesian force
    vector per particle for the non-conservative part (or ``None``).

    ``sketch`` and ``view`` only tell the figures how to draw the system (rods, springs,
    pulleys; which Cartesian axes to show): see :mod:`lagrange_lib.plotting`.
    """

    def __init__(self, particles, coordinates, potential=0, forces=None, *, sketch=None, view=None):
        self.sketch = list(sketch) if sketch is not None else None
        self.view = dict(view) if view is not None else None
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

    def _check_positions(self):
        for i, p in enumerate(self.particles):
            stray = {
                f
                for f in p.position.atoms(sp.core.function.AppliedUndef)
                if f not in self.coordinates
            }
            names = {str(c): c for c in self.coordinates}
            twins = sorted(str(f) for f in stray if str(f) in names)
            if twins:
                raise PositionError(
                    f"position of particle {i} uses {', '.join(twins)} with other assumptions "
                    "than the coordinate of that name; make both with coordinates()."
                )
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
        forces = as_sequence(forces, "forces")
        if len(forces) != len(self.particles):
            raise PositionError(
                f"forces: give one force vector per particle ({len(self.particles)}), "
                f"got {len(forces)}; use zeros for particles without one."
            )
        out = []
        for i, f in enumerate(forces):
            if not isinstance(f, bool) and isinstance(f, int | float | sp.Expr) and f == 0:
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
        """r_i(q, t) for every particle, in Cartesian components  (§2-1)."""
        return tuple(p.position for p in self.particles)

    @property
    def masses(self) -> tuple[sp.Expr, ...]:
        return tuple(p.mass for p in self.particles)

    @property
    def dof(self) -> int:
        """n: the number of generalized coordinates, one per degree of freedom  (§2-1)."""
        return len(self.coordinates)

    @cached_property
    def _plain(self) -> PlainCoordinates:
        return PlainCoordinates.of(self.coordinates)

    @cached_property
    def _plain_positions(self) -> tuple[sp.Matrix, ...]:
        return tuple(r.applyfunc(self._plain.plain) for r in self.positions)

    @cached_property
    def _plain_jacobians(self) -> tuple[sp.Matrix, ...]:
        return tuple(r.jacobian(self._plain.q) for r in self._plain_positions)

    @property
    def jacobians(self) -> tuple[sp.Matrix, ...]:
        """∂r_i/∂q_α for every particle: a (components × n) matrix each  (§2-2)."""
        return tuple(J.applyfunc(self._plain.unplain) for J in self._plain_jacobians)

    @property
    def velocities(self) -> tuple[sp.Matrix, ...]:
        """ṙ_i = Σ_α ∂r_i/∂q_α q̇_α + ∂r_i/∂t for every particle  (§2-2)."""
        qdot = sp.Matrix(self._plain.qdot)
        return tuple(
            (J * qdot + r.diff(t)).applyfunc(self._plain.unplain)
            for J, r in zip(self._plain_jacobians, self._plain_positions, strict=True)
        )

    @cached_property
    def is_scleronomic(self) -> bool:
        """True when no transformation relation depends on t explicitly  (§2-7)."""
        return not any(r.has(t) for r in self._plain_positions)

    @cached_property
    def _kinetic_parts(self):
        """(M, b, T₀) on plain symbols, with E_c = ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀."""
        n = self.dof
        J = self._plain_jacobians
        v0 = [r.diff(t) for r in self._plain_positions]
        q = self._plain.q
        M = sp.zeros(n, n)
        for a in range(n):
            for b in range(a, n):
                terms = [
                    m * tidy((Ji[:, a].T * Ji[:, b])[0])
                    for m, Ji in zip(self.masses, J, strict=True)
                ]
                M[a, b] = M[b, a] = collect_parameters(sp.Add(*terms), q)
        bvec = sp.zeros(n, 1)
        T0 = sp.Integer(0)
        if not self.is_scleronomic:
            for a in range(n):
                terms = [
                    m * tidy((Ji[:, a].T * w)[0])
                    for m, Ji, w in zip(self.masses, J, v0, strict=True)
                ]
                bvec[a] = collect_parameters(sp.Add(*terms), q)
            terms = [m * tidy((w.T * w)[0]) for m, w in zip(self.masses, v0, strict=True)]
            T0 = collect_parameters(sp.Add(*terms), q) / 2
        return M, bvec, T0

    @property
    def metric(self) -> sp.Matrix:
        """The mass matrix M(q, t), with E_c = ½ Σ M_αβ q̇_α q̇_β + …  (§2-6).

        M_αβ = Σ_i m_i ∂r_i/∂q_α · ∂r_i/∂q_β; for one particle M = m g with g the metric
        tensor of the coordinates.
        """
        return self._kinetic_parts[0].applyfunc(self._plain.unplain)

    @property
    def kinetic_energy_parts(self) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """(T₂, T₁, T₀): the parts of E_c quadratic, linear and free of the velocities.

        T₂ = ½ q̇ᵀ M q̇, T₁ = Σ_α b_α q̇_α with b_α = Σ_i m_i ∂r_i/∂q_α · ∂r_i/∂t, and
        T₀ = ½ Σ_i m_i (∂r_i/∂t)². T₁ and T₀ vanish for a scleronomic system.
        """
        M, bvec, T0 = self._kinetic_parts
        v = sp.Matrix(self._plain.qdot)
        T2 = (v.T * M * v)[0] / 2
        T1 = (bvec.T * v)[0]
        return tuple(self._plain.unplain(e) for e in (T2, T1, T0))

    @cached_property
    def _plain_kinetic(self):
        M, bvec, T0 = self._kinetic_parts
        v = sp.Matrix(self._plain.qdot)
        return (v.T * M * v)[0] / 2 + (bvec.T * v)[0] + T0

    @property
    def kinetic_energy(self) -> sp.Expr:
        """E_c = ½ Σ_i m_i ṙ_i², written as ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀  (§2-3)."""
        return self._plain.unplain(self._plain_kinetic)

    @cached_property
    def _plain_potential(self):
        return self._plain.plain(self.potential)

    @cached_property
    def _plain_lagrangian(self):
        return self._plain_kinetic - self._plain_potential

    @property
    def lagrangian(self) -> sp.Expr:
        """L = E_c − U  (§2-5)."""
        return self._plain.unplain(self._plain_lagrangian)

    @cached_property
    def _plain_generalized_forces(self) -> tuple:
        if self.forces is None:
            return tuple(sp.Integer(0) for _ in self.coordinates)
        forces = [f.applyfunc(self._plain.plain) for f in self.forces]
        pairs = list(zip(forces, self._plain_jacobians, strict=True))
        return tuple(
            collect_parameters(sp.Add(*[tidy((f.T * J[:, a])[0]) for f, J in pairs]), self._plain.q)
            for a in range(self.dof)
        )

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
        """(M, F) on plain symbols with M q̈ = F.

        F_α = Φ_α − Σ_βγ Γ_αβγ q̇_β q̇_γ − Σ_β (∂_t M_αβ + ∂_β b_α − ∂_α b_β) q̇_β
              − ∂_t b_α + ∂_α T₀ − ∂_α U,
        with the Christoffel symbols Γ_αβγ = ½ (∂_γ M_αβ + ∂_β M_αγ − ∂_α M_βγ).
        """
        P = self._plain
        if self._velocity_dependent_potential:
            eqs = lagrange_equations(self.lagrangian, self.coordinates, self.generalized_forces)
            M, F = linear_in_accelerations(eqs, self.coordinates)
            return M.applyfunc(P.plain), F.applyfunc(P.plain)
        M, bvec, T0 = self._kinetic_parts
        q, v, n = P.q, P.qdot, self.dof
        dM = [M.diff(qk) for qk in q]
        U = self._plain_potential
        F = []
        for a in range(n):
            terms = []
            for j in range(n):
                for k in range(j, n):
                    gamma = (dM[k][a, j] + dM[j][a, k] - dM[a][j, k]) / 2
                    if gamma != 0:
                        terms.append((1 if j == k else 2) * gamma * v[j] * v[k])
            if not self.is_scleronomic:
                for j in range(n):
                    coeff = M[a, j].diff(t) + bvec[a].diff(q[j]) - bvec[j].diff(q[a])
                    if coeff != 0:
                        terms.append(coeff * v[j])
                terms.append(bvec[a].diff(t) - T0.diff(q[a]))
            terms.append(collect_parameters(U.diff(q[a]), q))
            F.append(self._plain_generalized_forces[a] - sp.Add(*terms))
        return M, sp.Matrix(F)

    def equations_of_motion(self) -> tuple[sp.Matrix, sp.Matrix]:
        """(M, F) with M(q, t) q̈ = F(q, q̇, t): Lagrange's equations, linear in q̈  (§2-3)."""
        M, F = self._plain_equations_of_motion
        return M.applyfunc(self._plain.unplain), F.applyfunc(self._plain.unplain)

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
        """{q̈_α: expression}: M q̈ = F solved for all accelerations together  (§2-3)."""
        acc = self._plain_accelerations
        return {c.diff(t, 2): self._plain.unplain(acc[i]) for i, c in enumerate(self.coordinates)}

    # --- first integrals -----------------------------------------------------------------

    @cached_property
    def _plain_energy_function(self):
        if self._velocity_dependent_potential:
            Lp = self._plain_lagrangian
            return sp.Add(*[sp.diff(Lp, v) * v for v in self._plain.qdot]) - Lp
        # Euler's theorem on homogeneous functions: Σ p q̇ − L = T₂ − T₀ + U.
        M, _, T0 = self._kinetic_parts
        v = sp.Matrix(self._plain.qdot)
        return (v.T * M * v)[0] / 2 - T0 + self._plain_potential

    @property
    def energy_function(self) -> sp.Expr:
        """h = Σ_α p_α q̇_α − L, the Jacobi integral (= T₂ − T₀ + U)  (§2-5, §2-7).

        Conserved when ∂L/∂t = 0 and there are no generalized forces Φ; it equals the
        energy E_c + U only when the system is scleronomic.
        """
        return self._plain.unplain(self._plain_energy_function)

    @cached_property
    def _explicitly_time_dependent(self) -> bool:
        return not is_zero(sp.diff(self._plain_lagrangian, t))

    @cached_property
    def _cyclic(self) -> tuple:
        L = self._plain_lagrangian
        return tuple(
            c
            for c, q in zip(self.coordinates, self._plain.q, strict=True)
            if is_zero(sp.diff(L, q))
        )

    @property
    def cyclic_coordinates(self) -> tuple:
        """The coordinates absent from L (∂L/∂q_α = 0): their momenta are conserved  (§2-4)."""
        return self._cyclic

    @property
    def conserved_quantities(self) -> dict:
        """{name: expression} of the first integrals the Lagrangian shows at once  (§2-4, §2-5).

        ``p_<q>`` for each cyclic coordinate q on which Φ does no work (Φ_q = 0), and
        ``h``, the energy function, when ∂L/∂t = 0 and there are no generalized forces.
        """
        out = {}
        index = {c: i for i, c in enumerate(self.coordinates)}
        for c in self._cyclic:
            i = index[c]
            if is_zero(self._plain_generalized_forces[i]):
                out[f"p_{c.func}"] = self.momenta[i]
        no_forces = all(is_zero(f) for f in self._plain_generalized_forces)
        if not self._explicitly_time_dependent and no_forces:
            out["h"] = self.energy_function
        return out

    @cached_property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """Every symbol other than t on which the system depends (masses, lengths, g …)."""
        exprs = [*self.positions, *self.masses, self.potential]
        if self.forces is not None:
            exprs.extend(self.forces)
        free = set().union(*(sp.sympify(e).free_symbols for e in exprs)) - {t}
        return tuple(sorted(free, key=str))

    def _numeric_parameters(self, parameters: Mapping) -> dict:
        """{symbol: float} for every parameter, validated by ``numerics.bind_parameters``."""
        values = bind_parameters(self.parameters, parameters)
        return dict(zip(self.parameters, values, strict=True))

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
        try:
            q = np.asarray(q, dtype=float)
            time = float(time)
        except (TypeError, ValueError, OverflowError):
            raise ParameterError(
                f"a configuration is {self.dof} number(s) (one per coordinate "
                f"{', '.join(map(str, self.coordinates))}) and a time, got q={q!r}, time={time!r}."
            ) from None
        if not np.all(np.isfinite(q)) or not np.isfinite(time):
            raise ParameterError(f"the configuration q={q.tolist()} at time {time} is not finite.")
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

    # --- numbers ---------------------------------------------------------------------------

    @cached_property
    def _code(self) -> CodeModel:
        """The generated code of M q̈ = F, h, T, U, dh/dt and r_i; made once per system."""
        P = self._plain
        M, F = self._plain_equations_of_motion
        solved = self._plain_accelerations if self.dof <= SOLVE_SYMBOLICALLY_UP_TO else None
        # dh/dt on a motion = Σ Φ_α q̇_α − ∂L/∂t: integrated alongside, it balances h.
        power = sp.Add(
            *[f * v for f, v in zip(self._plain_generalized_forces, P.qdot, strict=True)]
        ) - sp.diff(self._plain_lagrangian, t)
        return generate(
            M,
            F,
            P.q,
            P.qdot,
            self.parameters,
            energy=self._plain_energy_function,
            scale=(self._plain_kinetic, self._plain_potential),
            power=None if is_zero(power) else power,
            positions=self._plain_positions,
            solved=solved,
            names=[str(c.func) for c in self.coordinates],
        )

    def compile(self, parameters: Mapping) -> Model:
        """A numeric model for ``scipy.integrate.solve_ivp``: ``rhs(t, y)``, ``energy``, positions.

        ``parameters`` gives a number for every symbol of :attr:`parameters`, keyed by
        symbol or by name. The code is generated once per system; compiling for new
        values only binds them.

        >>> from lagrange_lib.catalogue import simple_pendulum
        >>> model = simple_pendulum().compile({"m": 1, "l": 1, "g": 9.81})
        >>> model.rhs(0.0, [0.5, 0.0])
        array([ 0.        , -4.70316...])
        """
        return self._code.bind(bind_parameters(self.parameters, parameters))

    def initial_state(self, initial) -> np.ndarray:
        """A flat state [q…, q̇…] from a sequence, or from a dict keyed by coordinate and velocity.

        Dict keys are the coordinates (``phi`` or ``"phi"``) and velocities (``phi.diff(t)``
        or ``"phi_dot"``); a velocity left out is zero, a coordinate left out is an error.
        """
        if isinstance(initial, Mapping):
            names = [str(c.func) for c in self.coordinates]
            given = {}
            for key, value in initial.items():
                if isinstance(key, str):
                    name = key
                elif isinstance(key, sp.Derivative) and key.expr in self.coordinates:
                    name = f"{key.expr.func}_dot"
                elif key in self.coordinates:
                    name = str(key.func)
                else:
                    name = str(key)
                given[name] = value
            known = set(names) | {f"{n}_dot" for n in names}
            unknown = sorted(set(given) - known)
            if unknown:
                raise StateError(
                    f"unknown initial value(s) for {', '.join(unknown)}; the state is "
                    f"{', '.join(names)} and {', '.join(n + '_dot' for n in names)}."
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
