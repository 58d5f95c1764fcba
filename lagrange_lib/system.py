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
from scipy.optimize import root

from ._plain import PlainCoordinates
from ._simplify import is_zero, tidy
from .coordinates import as_expression, as_force, as_position, as_sequence, check_coordinates, t
from .equations import (
    christoffel_forcing,
    constraint_acceleration,
    energy_function,
    energy_function_from_parts,
    generalized_forces,
    kinetic_energy_parts,
    lagrange_equations,
    linear_in_accelerations,
    pfaffian_form,
    solve_jointly,
    solve_with_multipliers,
)
from .errors import (
    ConstraintError,
    LagrangeError,
    LagrangeTypeError,
    MassError,
    ParameterError,
    PositionError,
    StateError,
)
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
from .oscillations import EquilibriumBranch, NormalModes, follow_branches, normal_modes
from .sketch import Layout, Primitive, View, chain, layout

__all__ = ["Particle", "System", "DEFAULT_STABILISATION"]

#: The rate α (1/s) at which the constraints' errors are damped in a simulation (Baumgarte):
#: ë + 2α ė + α² e = 0 for a holonomic f, ė + α e = 0 for a velocity constraint.
DEFAULT_STABILISATION = 1.0

# The stabilisation rate stays a symbol in the generated code, bound with the parameters.
_ALPHA = sp.Dummy("stabilisation", positive=True)


def _stabilisation_rate(value) -> float:
    try:
        rate = float(value)
    except (TypeError, ValueError):
        raise StateError(f"stabilisation must be a rate in 1/s, got {value!r}.") from None
    if not (np.isfinite(rate) and rate >= 0):
        raise StateError(f"stabilisation must be a finite rate ≥ 0 (1/s), got {rate}.")
    return rate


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
    constraints : sequence of expressions, optional
        Constraints kept with Lagrange multipliers instead of eliminated: each is holonomic,
        f(q, t) = 0, or Pfaffian, Σ_α a_α(q, t) q̇_α + a_t(q, t) = 0 (an expression, or an
        ``Eq``). Lagrange's equations then read M q̈ = F + Σ_k λ_k a_k (a holonomic f gives
        a_k = ∂f/∂q), and :attr:`accelerations` solves for q̈ and the λ_k together.
    """

    def __init__(
        self,
        particles,
        coordinates,
        potential=0,
        forces=None,
        *,
        constraints=None,
        sketch=None,
        view=None,
    ):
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
        self.constraints = self._check_constraints(constraints)
        if view is not None and not isinstance(view, View):
            raise LagrangeTypeError(f"view must be a lagrange_lib.sketch.View, got {view!r}.")
        self.view = view if view is not None else View()
        if sketch is None:
            sketch = chain(len(particles)) if self.dimension == 2 else []
        self.sketch: tuple[Primitive, ...] = tuple(as_sequence(sketch, "sketch"))
        self._check_sketch()  # a malformed sketch is refused now, not at the first figure
        if self.constraints:  # and malformed or dependent constraints now, not at a solve
            self._check_constraint_rank()  # reads, and so checks, every constraint's row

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

    def _check_constraints(self, constraints) -> tuple:
        if constraints is None:
            return ()
        if isinstance(constraints, sp.Basic | str):
            constraints = [constraints]
        out = []
        for k, c in enumerate(as_sequence(constraints, "constraints")):
            if isinstance(c, str):
                raise LagrangeTypeError(
                    f"constraint {k} is the string {c!r}; write it as a sympy expression "
                    "f with f = 0 (or an Eq), e.g. r - l."
                )
            if isinstance(c, sp.Equality):
                c = c.lhs - c.rhs
            if c is sp.true or c is sp.false:
                raise ConstraintError(
                    f"constraint {k} is {c}: an Eq that sympy already evaluated; "
                    "pass the expression f of f = 0 itself."
                )
            c = as_expression(c, f"constraint {k}")
            stray = {
                f
                for f in c.atoms(sp.core.function.AppliedUndef)
                if f not in self.coordinates and f.args == (t,)
            }
            if stray:
                raise ConstraintError(
                    f"constraint {k}, {c} = 0, depends on "
                    f"{', '.join(sorted(map(str, stray)))}, which is not among the coordinates "
                    f"{', '.join(map(str, self.coordinates))}; add it to them."
                )
            out.append(c)
        return tuple(out)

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

        Each equals M q̈ − F (− Σ_k λ_k a_kα with constraints kept by :attr:`multipliers`);
        a motion makes every one of them zero.
        """
        M, F = self._plain_equations_of_motion
        E = M * sp.Matrix(self._plain.qddot) - F
        if self.constraints:
            E -= self._constraint_rows[0].T * sp.Matrix(self.multipliers)
        return tuple(self._plain.unplain(e) for e in E)

    @cached_property
    def _plain_accelerations(self) -> sp.Matrix:
        if self.constraints:
            return self._plain_stabilised_solution[0].xreplace({_ALPHA: 0})
        M, F = self._plain_equations_of_motion
        return solve_jointly(M, F, self.coordinates)

    @property
    def accelerations(self) -> dict:
        """{q̈_α → expression}, M q̈ = F solved for all accelerations together  (§2-3).

        With constraints kept by multipliers, q̈ and the λ_k are solved jointly from
        M q̈ = F + aᵀ λ and the constraints' second rates; the dict holds both, keyed by
        ``q.diff(t, 2)`` and by the symbols of :attr:`multipliers`.
        """
        acc = self._plain_accelerations
        out = {c.diff(t, 2): self._plain.unplain(acc[i]) for i, c in enumerate(self.coordinates)}
        for k, lam in enumerate(self.multipliers):
            out[lam] = self._plain.unplain(self._plain_multipliers[k])
        return out

    # --- constraints kept with multipliers ---------------------------------------------------

    @cached_property
    def _constraint_rows(self) -> tuple[sp.Matrix, sp.Matrix, tuple[bool, ...]]:
        """(a, a_t, holonomic) on plain symbols: every constraint as a q̇ + a_t = 0."""
        rows, free, kinds = [], [], []
        for k, c in enumerate(self.constraints):
            label = f"{k}, {c} = 0,"
            row, a_t, holonomic = pfaffian_form(self._plain.plain(c), self._plain, label)
            rows.append(row)
            free.append(a_t)
            kinds.append(holonomic)
        a = sp.Matrix.vstack(*rows) if rows else sp.zeros(0, self.dof)
        return a, sp.Matrix(free), tuple(kinds)

    @cached_property
    def _plain_constraints(self) -> tuple:
        """The residual of each constraint on plain symbols: f(q, t), or a q̇ + a_t."""
        return tuple(self._plain.plain(c) for c in self.constraints)

    def _check_constraint_rank(self) -> None:
        """Refuse a constraint whose row a is a combination of the rows before it.

        The first row is judged too, also when it is the only one: a constraint whose row
        vanishes identically (sin²q + cos²q − 1 = 0, or a Pfaffian whose coefficients are all
        zero) says nothing of q̇, and its multiplier is undetermined.

        The rows are tidied first, so that a coefficient such as sin²q + cos²q − 1 is the
        exact 0 it is, not a rounding error that the scaling below would make a unit row.
        They are then evaluated at three generic configurations where they are finite. The
        coordinates are drawn from (0.3, 1.3), and from boxes halved towards 0 when the rows
        are not finite there (a bead on z = √(1 − x² − y²) has rows only where x² + y² < 1);
        the parameters and the time keep draws from (0.3, 1.3). Rows finite nowhere in 30
        draws are not judged here.
        """
        a = self._constraint_rows[0].applyfunc(tidy)
        symbols = sorted(a.free_symbols, key=str)
        coordinate = np.array([s in self._plain.q for s in symbols], dtype=bool)
        rows = sp.lambdify(symbols, a, ["numpy", "scipy"])  # scipy: besselj, gamma, …
        rng = np.random.default_rng(7)
        best = [0] * a.shape[0]
        samples = 0
        for draw in range(30):
            values = rng.uniform(0.3, 1.3, len(symbols))
            values[coordinate] *= 0.5 ** (draw // 3)
            with np.errstate(all="ignore"):
                try:
                    A = np.array(rows(*values), dtype=float)
                except (TypeError, ValueError, ZeroDivisionError):
                    continue
            if not np.all(np.isfinite(A)):
                continue
            # Each row scaled to unit length: a constraint times a factor is the same one, so
            # 10²⁰ (x − l) = 0 beside y = 0 is not read as y's row being rounding.
            norms = np.linalg.norm(A, axis=1, keepdims=True)
            A = A / np.where(norms > 0, norms, 1.0)  # a zero row stays zero
            for k in range(1, A.shape[0] + 1):
                sv = np.linalg.svd(A[:k], compute_uv=False)
                best[k - 1] = max(best[k - 1], int(np.sum(sv > 1e-10)))
            samples += 1
            if samples == 3:
                break
        if samples == 0:
            return
        for k, rank in enumerate(best):
            if rank < k + 1:
                earlier = "the ones before it" if k else "the coordinates"
                raise ConstraintError(
                    f"constraint {k}, {self.constraints[k]} = 0, is not independent of "
                    f"{earlier}: its row a = {list(self.constraint_matrix[0].row(k))} is a "
                    "combination of theirs, so the set is redundant or contradictory "
                    "(rank-deficient) and its multipliers are undetermined; drop it."
                )

    @property
    def constraint_matrix(self) -> tuple[sp.Matrix, sp.Matrix]:
        """The constraints as a(q, t) q̇ + a_t(q, t) = 0, the pair of a (m × n) and a_t  (§2-7).

        A holonomic f(q, t) = 0 enters through its rate: a_kα = ∂f_k/∂q_α, a_tk = ∂f_k/∂t.
        """
        a, a_t, _ = self._constraint_rows
        return self._plain.unplain(a), self._plain.unplain(a_t)

    @cached_property
    def multipliers(self) -> tuple[sp.Symbol, ...]:
        """λ_1 … λ_m, one Lagrange multiplier per constraint (empty without constraints)."""
        taken = {str(p) for p in self.parameters}
        out = tuple(sp.Symbol(f"lambda_{k + 1}", real=True) for k in range(len(self.constraints)))
        clash = sorted(str(x) for x in out if str(x) in taken)
        if clash:
            raise ConstraintError(
                f"the multipliers are named {', '.join(clash)}, like parameters of the system; "
                "rename those parameters."
            )
        return out

    @cached_property
    def _plain_stabilised_solution(self) -> tuple[sp.Matrix, sp.Matrix]:
        """(q̈, λ) with each constraint's error damped at the rate α (Baumgarte).

        a q̈ = c − 2α ḟ − α² f for a holonomic f (ḟ = a q̇ + a_t), a q̈ = c − α g for a
        velocity constraint g = a q̇ + a_t; α = 0 gives the exact equations.
        """
        a, a_t, holonomic = self._constraint_rows
        P = self._plain
        M, F = self._plain_equations_of_motion
        c = constraint_acceleration(a, a_t, P)
        rate = a * sp.Matrix(P.qdot) + a_t
        damped = [
            c[k] - 2 * _ALPHA * rate[k] - _ALPHA**2 * self._plain_constraints[k]
            if holonomic[k]
            else c[k] - _ALPHA * rate[k]
            for k in range(len(self.constraints))
        ]
        labels = [str(x) for x in self.constraints]
        return solve_with_multipliers(M, F, a, sp.Matrix(damped), self.coordinates, labels)

    @cached_property
    def _plain_multipliers(self) -> sp.Matrix:
        return self._plain_stabilised_solution[1].xreplace({_ALPHA: 0})

    @property
    def constraint_forces(self) -> tuple:
        """Q_α = Σ_k λ_k a_kα, the generalized forces of the constraints, λ solved  (§2-2, §2-7).

        For a holonomic constraint written as a length (r − l = 0 with r a coordinate) Q_r is
        the physical force along r: the pendulum's rod pulls with −Q_r.
        """
        a = self._constraint_rows[0]
        lam = self._plain_multipliers
        return tuple(
            self._plain.unplain(sp.Add(*[lam[k] * a[k, j] for k in range(a.shape[0])]))
            for j in range(self.dof)
        )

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

        ``p_<q>`` for each cyclic coordinate q on which neither Φ nor a constraint acts
        (Φ_q = 0 and a_kq = 0), and ``h``, the energy function, when ∂L/∂t = 0, there are no
        generalized forces and no constraint depends on t (a_t = 0).
        """
        out = {}
        a, a_t, _ = self._constraint_rows
        for c in self.cyclic_coordinates:
            i = self.coordinates.index(c)
            free = all(is_zero(a[k, i]) for k in range(a.shape[0]))
            if free and is_zero(self._plain_generalized_forces[i]):
                out[f"p_{c.func}"] = self.momenta[i]
        if is_zero(self._plain_power) and all(is_zero(x) for x in a_t):
            out["h"] = self.energy_function
        return out

    @cached_property
    def parameters(self) -> tuple[sp.Symbol, ...]:
        """Every symbol other than t on which the system depends (masses, lengths, g …)."""
        exprs = [*self.positions, *self.masses, self.potential, *(self.forces or ())]
        exprs += list(self.constraints)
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
        parameters = self.parameters
        residuals = None
        if self.constraints:
            # Always solved symbolically (q̈ and λ together), stabilised at the rate α.
            solved, lam = self._plain_stabilised_solution
            a = self._constraint_rows[0]
            power = power + (lam.T * a * sp.Matrix(P.qdot))[0]
            parameters = (*parameters, _ALPHA)
            residuals = self._plain_constraints
        spec = ModelSpec(
            M=M,
            F=F,
            q=P.q,
            qdot=P.qdot,
            parameters=parameters,
            names=P.names,
            solved=solved,
            energy=self._plain_energy_function,
            kinetic=self._plain_kinetic,
            potential=self._plain_potential,
            power=None if is_zero(power) else power,
            constraints=residuals,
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
        for size in self._layout.sizes:
            size = sp.sympify(size)
            coords = {f for f in size.atoms(sp.core.function.AppliedUndef) if f in self.coordinates}
            rest = size.xreplace({c: sp.Dummy() for c in coords})
            moving = coords | (rest.free_symbols & {t})
            if moving:
                names = ", ".join(sorted(map(str, moving)))
                raise PositionError(
                    f"the sketch draws a radius {size} that changes with {names}; a radius is "
                    "drawn once for the parameters' values, so write it with parameters alone."
                )

    def compile(
        self, parameters: Mapping, stabilisation: float = DEFAULT_STABILISATION
    ) -> BoundModel:
        """A numeric model for ``scipy.integrate.solve_ivp``: ``rhs(t, y)``, ``energy``, positions.

        ``parameters`` gives a number for every symbol of :attr:`parameters`, keyed by
        symbol or by name. The code is generated once per system; compiling for new
        values only binds them. With constraints kept by multipliers, ``stabilisation`` is
        the rate α (1/s) at which a constraint's error is damped (Baumgarte; 0: not at all).

        >>> from lagrange_lib.catalogue import simple_pendulum
        >>> model = simple_pendulum().compile({"m": 1, "l": 1, "g": 9.81})
        >>> model.rhs(0.0, [0.5, 0.0])
        array([ 0.        , -4.70316...])
        """
        values = bind_parameters(self.parameters, parameters)
        points = self._positions_code.bind(values)
        if not self.constraints:
            return self._model_code.bind(values, points=points)
        rate = _stabilisation_rate(stabilisation)
        model = self._model_code.bind([*values, rate], points=points)
        # The rate is the integrator's, not the system's: parameter_values keeps the system's
        # own parameters (the figures re-bind them), and the rate is kept beside them.
        del model.parameter_values[str(_ALPHA)]
        model.stabilisation = rate
        return model

    @cached_property
    def _constraint_rates(self):
        """f and ḟ of the holonomic constraints, g of the others, as numbers (for the start)."""
        a, a_t, holonomic = self._constraint_rows
        P = self._plain
        rates = a * sp.Matrix(P.qdot) + a_t
        checks = [*self._plain_constraints]
        checks += [rates[k] for k in range(len(holonomic)) if holonomic[k]]
        return sp.lambdify([t, [*P.q, *P.qdot], self.parameters], checks, "math")

    def _check_start_on_constraints(self, parameters: Mapping, y0: np.ndarray, t0: float):
        values = bind_parameters(self.parameters, parameters)
        try:
            residuals = [float(r) for r in self._constraint_rates(t0, list(y0), values)]
        except (ValueError, TypeError, ZeroDivisionError):
            raise StateError(
                f"the constraints cannot be evaluated at the initial state {y0.tolist()}."
            ) from None
        tol = 1e-8 * max(1.0, float(np.max(np.abs(y0))))
        m = len(self.constraints)
        holonomic = [k for k in range(m) if self._constraint_rows[2][k]]
        labels = [*range(m), *holonomic]
        for i, r in enumerate(residuals):
            if abs(r) > tol:
                k = labels[i]
                what = "its rate a q̇ + a_t" if i >= m else "its residual"
                fix = (
                    "give velocities along the constraint"
                    if i >= m
                    else "start on the constraint (for a holonomic one, with velocities along it)"
                )
                raise StateError(
                    f"the initial state is off constraint {k} ({self.constraints[k]} = 0): "
                    f"{what} is {r:.3g} at t = {t0}; {fix}."
                )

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

    @property
    def model_spec(self) -> ModelSpec:
        """M q̈ = F and what is evaluated along a motion, on plain symbols, as ``compile`` has it.

        With constraints kept by multipliers its parameters end with the stabilisation rate
        (see :meth:`compile`). The JavaScript of a live view is generated from it.
        """
        return self._model_code.spec

    def drawn_points(self) -> tuple[Layout, tuple, tuple]:
        """(layout, points, sizes) of the sketch on plain symbols, for a renderer of its own.

        ``points``: the N particles' positions, then the sketch's other points (as vectors
        of the system's dimension, in the plain symbols of :attr:`model_spec`); ``sizes``:
        the sketch's radii. ``layout`` indexes both (:class:`~lagrange_lib.sketch.Layout`).
        """
        moving = tuple(self._plain.plain(r) for r in self._layout.moving)
        return self._layout, (*self._plain_positions, *moving), self._layout.sizes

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
        stabilisation: float = DEFAULT_STABILISATION,
        **options,
    ) -> Trajectory:
        """Integrate the motion and return a :class:`~lagrange_lib.numerics.Trajectory`.

        ``initial``: a flat sequence [q…, q̇…] or a dict (see :meth:`initial_state`).
        The defaults (DOP853, rtol = atol = 1e-11) keep the energy drift of the double
        pendulum below 1e-9 over 20 s; other ``solve_ivp`` options pass through. With
        constraints kept by multipliers the start must satisfy them, ``stabilisation`` damps
        their error (see :meth:`compile`) and ``Trajectory.constraint_drift`` reports it.

        >>> from lagrange_lib.catalogue import simple_pendulum
        >>> p = simple_pendulum()
        >>> (phi,) = p.coordinates
        >>> run = p.simulate({"m": 1, "l": 1, "g": 9.81}, {phi: 0.3}, (0, 2))
        >>> run.energy_drift < 1e-9
        True
        """
        model = self.compile(parameters, stabilisation)
        y0 = self.initial_state(initial)
        if self.constraints:
            try:
                t0 = float(np.asarray(t_span, dtype=float).ravel()[0])
            except (TypeError, ValueError, IndexError, OverflowError):
                t0 = None  # the integrator's own check names a malformed span
            if t0 is not None and np.isfinite(t0) and np.all(np.isfinite(y0)):
                self._check_start_on_constraints(parameters, y0, t0)
        return _simulate(model, y0, t_span, t_eval, method, rtol, atol, **options)

    def simulate_ensemble(self, parameters: Mapping, initial, t_span, t_eval=None, **options):
        """Integrate many initial states at once (shape (k, 2n)); returns (t, Y[k, 2n, m])."""
        return _simulate_ensemble(self.compile(parameters), initial, t_span, t_eval, **options)

    # --- equilibria and small oscillations ---------------------------------------------------

    @cached_property
    def _rest_functions(self):
        """M(q), F(q, 0), −∂F/∂q(q, 0) and −∂F/∂q̇(q, 0) as one numeric function of q."""
        if self.constraints:
            raise ConstraintError(
                "equilibria and normal modes are found for systems without constraints kept by "
                "multipliers; describe the system with coordinates that satisfy them."
            )
        P = self._plain
        rest = {v: 0 for v in P.qdot}
        q, n = P.q, self.dof
        if self._velocity_dependent_potential or self.forces is not None:
            M, F = self._plain_equations_of_motion
            F0 = F.xreplace(rest)
            C = -F.jacobian(P.qdot).xreplace(rest)
        else:
            # At rest only the parts free of q̇ remain: F₀ = −∂_t b + ∂T₀ − ∂U, and the terms
            # linear in q̇ (∂_β b_α − ∂_α b_β, the gyroscopic ones) give −∂F/∂q̇.
            M, b, T0 = self._kinetic_parts
            U = self._plain_potential
            F0 = sp.Matrix([-b[i].diff(t) + T0.diff(q[i]) - U.diff(q[i]) for i in range(n)])
            C = sp.Matrix(n, n, lambda i, j: b[i].diff(q[j]) - b[j].diff(q[i]))
        if M.has(t) or F0.has(t) or C.has(t):
            raise LagrangeError(
                "the equations at rest depend on t explicitly, so there is no equilibrium in "
                "the coordinates; describe the system in a frame where they do not."
            )
        K = -F0.jacobian(q)
        free = [i for i in range(self.dof) if not F0.has(P.q[i])]
        fn = sp.lambdify([P.q, self.parameters], [M, F0, K, C], "numpy", cse=True)
        return fn, free

    def _at_rest(self, parameters: Mapping, q) -> tuple[np.ndarray, ...]:
        fn, _ = self._rest_functions
        values = bind_parameters(self.parameters, parameters)
        with np.errstate(all="ignore"):
            M, F0, K, C = (np.array(x, dtype=float) for x in fn(list(q), values))
        return M, F0.ravel(), K, C

    def equilibria(self, parameters: Mapping, guesses=None) -> np.ndarray:
        """The configurations q* where the system can stay at rest, F(q*, q̇ = 0) = 0.

        For L = T − U these are the stationary points of U − T₀, the effective potential
        (U alone when the system is scleronomic; T₀ brings in the centrifugal term of a
        rotating frame, as for the bead on the turning hoop). Found numerically from the
        ``guesses`` (shape (k, n)), by default a grid over [−π, π] in each coordinate; a
        coordinate on which F does not depend (a free translation) is kept at its guess (0).
        An angle (F 2π-periodic in it) is reported in (−π, π]. Rows sorted, duplicates removed.
        """
        _, free = self._rest_functions
        n = self.dof
        bound = [i for i in range(n) if i not in free]
        starts = self._equilibrium_starts(guesses, bound)
        values = bind_parameters(self.parameters, parameters)
        periodic = self._periodic_coordinates(values)
        found: list[np.ndarray] = []
        for start in starts:
            q = np.array(start, dtype=float)

            def residual(x, q=q):
                q[bound] = x
                return self._at_rest(parameters, q)[1][bound]

            def jacobian(x, q=q):
                q[bound] = x
                return -self._at_rest(parameters, q)[2][np.ix_(bound, bound)]

            if bound:
                sol = root(residual, q[bound], jac=jacobian, method="hybr")
                if not sol.success or not np.all(np.isfinite(sol.x)):
                    continue
                q[bound] = sol.x
            if not self._is_equilibrium(parameters, q):
                continue
            for i in periodic:
                q[i] = np.pi - np.mod(np.pi - q[i], 2 * np.pi)
                if q[i] + np.pi <= 1e-7:  # a root just past π is π, not −π + ε
                    q[i] = np.pi
            if not any(np.allclose(q, other, rtol=0, atol=1e-7) for other in found):
                found.append(q.copy())
        found.sort(key=tuple)
        return np.array(found).reshape(len(found), n)

    def _equilibrium_starts(self, guesses, bound: list[int]) -> np.ndarray:
        n = self.dof
        if guesses is not None:
            try:
                starts = np.atleast_2d(np.asarray(guesses, dtype=float))
            except (TypeError, ValueError):
                raise StateError(
                    f"guesses must be numbers, shape (k, {n}); got {guesses!r}."
                ) from None
            if starts.ndim != 2 or starts.shape[1] != n or not np.all(np.isfinite(starts)):
                raise StateError(
                    f"guesses hold one finite configuration of {n} number(s) per row "
                    f"({', '.join(map(str, self.coordinates))}); got shape {starts.shape}."
                )
            return starts
        k = len(bound)
        if k <= 3:
            axis = np.linspace(-np.pi, np.pi, 7)
            grid = np.array(np.meshgrid(*[axis] * k, indexing="ij")).reshape(k, -1).T
        else:
            rng = np.random.default_rng(3)
            grid = np.vstack([np.zeros(k), rng.uniform(-np.pi, np.pi, (200, k))])
        starts = np.zeros((len(grid), n))
        starts[:, bound] = grid
        return starts

    def _periodic_coordinates(self, values) -> list[int]:
        """The coordinates in which the equations at rest and M are 2π-periodic (angles)."""
        fn, _ = self._rest_functions
        rng = np.random.default_rng(5)
        out = []
        for i in range(self.dof):
            same = True
            for _ in range(2):
                q = rng.uniform(-1.0, 1.0, self.dof)
                shifted = q.copy()
                shifted[i] += 2 * np.pi
                with np.errstate(all="ignore"):
                    a = [np.array(x, dtype=float) for x in fn(list(q), values)[:2]]
                    b = [np.array(x, dtype=float) for x in fn(list(shifted), values)[:2]]
                same = same and all(
                    np.allclose(x, y, rtol=1e-9, atol=1e-12) for x, y in zip(a, b, strict=True)
                )
            if same:
                out.append(i)
        return out

    def _is_equilibrium(self, parameters, q) -> bool:
        _, F0, K, _ = self._at_rest(parameters, q)
        if not (np.all(np.isfinite(F0)) and np.all(np.isfinite(K))):
            return False
        return bool(np.max(np.abs(F0), initial=0.0) <= self._rest_tolerance(K, q))

    @staticmethod
    def _rest_tolerance(K, q) -> float:
        scale = max(1.0, float(np.max(np.abs(K), initial=0.0)) * max(1.0, float(np.max(np.abs(q)))))
        return 1e-8 * scale

    def normal_modes(self, parameters: Mapping, equilibrium) -> NormalModes:
        """The small oscillations about an equilibrium: M₀ δq̈ + K δq = 0  (normal modes).

        ``equilibrium``: the configuration q* (a sequence, or a dict keyed by coordinate), at
        rest; found, for instance, by :meth:`equilibria`. M₀ = M(q*), K = −∂F/∂q at rest,
        and K A = ω² M₀ A is solved by ``scipy.linalg.eigh``: the result gives the
        frequencies (ascending, rad/s), the shapes, and for an unstable equilibrium the
        growth rates of its unstable directions (see
        :class:`~lagrange_lib.oscillations.NormalModes`).

        >>> from lagrange_lib.catalogue import double_pendulum
        >>> modes = double_pendulum().normal_modes(
        ...     {"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 1}, [0, 0])
        >>> modes.frequencies ** 2       # (2 ∓ √2) g/l
        array([0.58578644, 3.41421356])
        """
        if isinstance(equilibrium, Mapping):
            missing = [
                c
                for c in self.coordinates
                if c not in equilibrium and str(c.func) not in equilibrium
            ]
            if missing:
                raise StateError(f"no equilibrium value for {', '.join(map(str, missing))}.")
            equilibrium = [
                equilibrium[c] if c in equilibrium else equilibrium[str(c.func)]
                for c in self.coordinates
            ]
        q = self._configuration(equilibrium, 0.0)
        if q.ndim != 1:
            raise StateError(f"an equilibrium is one configuration of {self.dof} number(s).")
        M0, F0, K, C = self._at_rest(parameters, q)
        if not self._is_equilibrium(parameters, q):
            worst = int(np.argmax(np.abs(F0)))
            raise StateError(
                f"{q.tolist()} is not an equilibrium: the generalized force at rest on "
                f"{self.coordinates[worst]} is {F0[worst]:.3g}, not 0; find one with "
                "System.equilibria(parameters) and pass it."
            )
        if np.max(np.abs(C), initial=0.0) > 1e-9 * max(1.0, float(np.max(np.abs(M0)))):
            raise LagrangeError(
                "the linearised equations have terms in δq̇ (gyroscopic forces of a moving "
                "frame, or velocity-dependent forces such as damping): M₀ δq̈ + C δq̇ + K δq = 0 "
                "has no normal modes of the form M₀ δq̈ + K δq = 0."
            )
        names = tuple(str(c.func) for c in self.coordinates)
        return normal_modes(M0, K, names, q)

    def equilibrium_branches(
        self,
        parameters: Mapping,
        parameter: str,
        values,
        guesses=None,
        reach: float = 0.5,
    ) -> list[EquilibriumBranch]:
        """The equilibria and their normal modes followed through a sweep of one parameter.

        At each of the ``values`` of ``parameter`` (the other parameters as in ``parameters``)
        the equilibria are found by :meth:`equilibria` (from ``guesses``) and the small
        oscillations about each by :meth:`normal_modes`. Equilibria of neighbouring values
        are joined into branches by :func:`~lagrange_lib.oscillations.follow_branches` (within
        ``reach`` in every coordinate, angles modulo 2π); a branch born at a bifurcation
        starts from the equilibrium it splits from. Drawn against the parameter, stable
        pieces solid and unstable ones dashed
        (:meth:`~lagrange_lib.oscillations.EquilibriumBranch.pieces`), the branches are the
        bifurcation diagram.

        >>> from lagrange_lib.catalogue import bead_on_rotating_hoop
        >>> branches = bead_on_rotating_hoop().equilibrium_branches(
        ...     {"m": 1, "R": 1, "g": 9.81}, "omega", [2.0, 3.0, 3.3, 3.6])
        >>> branches[0]
        EquilibriumBranch(omega from 2 to 3.6, 4 point(s): stable, unstable)
        >>> len(branches)  # the bottom, the top and the two sides born at ω² = g/R
        4
        """
        name = str(parameter)
        known = [str(p) for p in self.parameters]
        if name not in known:
            raise ParameterError(
                f"cannot sweep {name!r}: it is not a parameter of the system; the parameters "
                f"are {', '.join(known) or 'none'}."
            )
        try:
            sweep = np.asarray(values, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(f"the values of {name} must be numbers; got {values!r}.") from None
        if sweep.ndim != 1 or not sweep.size or not np.all(np.isfinite(sweep)):
            raise ParameterError(
                f"the values of {name} must be a non-empty sequence of finite numbers; "
                f"got {values!r}."
            )
        if not isinstance(parameters, Mapping):
            raise ParameterError(
                f"parameters must be a dict of numbers keyed by name, got {parameters!r}."
            )
        fixed = {str(k): v for k, v in parameters.items() if str(k) != name}
        settings = [{**fixed, name: float(v)} for v in sweep]
        found = [self.equilibria(p, guesses) for p in settings]
        modes = [
            [self.normal_modes(p, q) for q in rows] for p, rows in zip(settings, found, strict=True)
        ]
        periodic = self._periodic_coordinates(bind_parameters(self.parameters, settings[0]))
        return follow_branches(name, sweep, found, modes, periodic, reach)

    def __repr__(self) -> str:
        return (
            f"System({len(self.particles)} particle(s), coordinates "
            f"({', '.join(map(str, self.coordinates))}))"
        )
