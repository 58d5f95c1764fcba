"""Lagrange's equations as pure functions on sympy expressions  (§2-2 to §2-6).

Everything here differentiates on plain symbols: a coordinate q(t), its velocity
q̇ and its acceleration q̈ are replaced by three independent symbols, partial
derivatives are taken on those, and the total time derivative is the chain rule

    d/dt f(q, q̇, t) = Σ_α (∂f/∂q_α q̇_α + ∂f/∂q̇_α q̈_α) + ∂f/∂t .

Results are handed back in terms of q(t), q̇(t), q̈(t), so that they print the way
the text writes them. No blanket ``simplify`` is applied; :func:`tidy` applies two
cheap trigonometric rules where they pay (sin²a + cos²a = 1 and
cos a cos b + sin a sin b = cos(a − b)).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import sympy as sp
from sympy.simplify.fu import TR10i

from .coordinates import as_expression, as_position, as_sequence, check_coordinates, t
from .errors import LagrangeError, PositionError, SingularMassMatrixError

__all__ = [
    "PlainCoordinates",
    "tidy",
    "collect_parameters",
    "is_zero",
    "solve_jointly",
    "total_time_derivative",
    "lagrange_equations",
    "solve_accelerations",
    "linear_in_accelerations",
    "metric_tensor",
    "generalized_forces",
    "energy_function",
]


# --- plain symbols ------------------------------------------------------------------


@dataclass(frozen=True)
class PlainCoordinates:
    """The plain symbols (q, q̇, q̈) standing for coordinates q(t) and their derivatives."""

    coordinates: tuple
    q: tuple
    qdot: tuple
    qddot: tuple

    @classmethod
    def of(cls, coords) -> PlainCoordinates:
        coords = check_coordinates(coords)
        names = [str(c.func) for c in coords]
        return cls(
            coords,
            tuple(sp.Dummy(n, real=True) for n in names),
            tuple(sp.Dummy(f"{n}_dot", real=True) for n in names),
            tuple(sp.Dummy(f"{n}_ddot", real=True) for n in names),
        )

    @property
    def _to_plain(self) -> dict:
        out = {}
        for c, a, v, q in zip(self.coordinates, self.qddot, self.qdot, self.q, strict=True):
            out[c.diff(t, 2)] = a
            out[c.diff(t)] = v
            out[c] = q
        return out

    @property
    def _from_plain(self) -> dict:
        return {v: k for k, v in self._to_plain.items()}

    def plain(self, expr):
        """expr with q(t), q̇(t), q̈(t) replaced by the plain symbols."""
        expr = sp.sympify(expr)
        for c in self.coordinates:
            for order in (3, 4):
                if expr.has(c.diff(t, order)):
                    raise LagrangeError(
                        f"{c.diff(t, order)} appears; Lagrangians and forces may depend on "
                        f"{c} and its first derivative only."
                    )
        return expr.xreplace(self._to_plain)

    def unplain(self, expr):
        """expr with the plain symbols replaced by q(t), q̇(t), q̈(t)."""
        return sp.sympify(expr).xreplace(self._from_plain)

    def time_derivative(self, expr):
        """d/dt of a plain expression in q, q̇, t (chain rule, nothing evaluated as a function)."""
        return total_time_derivative(expr, self.q, self.qdot, self.qddot)


def total_time_derivative(expr, q: Sequence, qdot: Sequence, qddot: Sequence):
    """d f/dt = Σ_α (∂f/∂q_α q̇_α + ∂f/∂q̇_α q̈_α) + ∂f/∂t, on plain symbols."""
    total = sp.diff(expr, t)
    for a, v, acc in zip(q, qdot, qddot, strict=True):
        total += sp.diff(expr, a) * v + sp.diff(expr, v) * acc
    return total


# --- targeted simplification --------------------------------------------------------


def _pythagoras(expr):
    """Replace c·sin²a + c·cos²a by c wherever a common coefficient c appears."""
    expr = sp.expand(expr)
    changed = True
    while changed:
        changed = False
        for s in expr.atoms(sp.sin):
            a = s.args[0]
            S, C = sp.sin(a) ** 2, sp.cos(a) ** 2
            A, B = expr.coeff(S), expr.coeff(C)
            if A == 0 or B == 0:
                continue
            common = set(sp.Add.make_args(sp.expand(A))) & set(sp.Add.make_args(sp.expand(B)))
            if common:
                c = sp.Add(*common)
                expr = sp.expand(expr - c * S - c * C + c)
                changed = True
                break
    return expr


@lru_cache(maxsize=4096)
def tidy(expr):
    """Two cheap identities: sin²a + cos²a = 1 and cos a cos b + sin a sin b = cos(a − b).

    Used on the small pieces a mass matrix is built from (one dot product of two
    Jacobian columns of one particle), where they turn, say, l₁l₂(cos φ₁ cos φ₂ +
    sin φ₁ sin φ₂) into l₁l₂ cos(φ₁ − φ₂). Results are cached.
    """
    expr = sp.sympify(expr)
    if expr.is_number or not expr.has(sp.sin, sp.cos):
        return sp.expand(expr) if expr.is_Add or expr.is_Mul else expr
    out = _pythagoras(expr)
    if out.has(sp.sin, sp.cos):
        out = TR10i(out)
    return out


def collect_parameters(expr, variables):
    """Σ_k c_k(parameters) f_k(q, t) with each coefficient c_k factored.

    Terms with the same dependence f_k on the ``variables`` (and t) are gathered and
    their parameter coefficients factored, so that m₁²m₂/(m₁+m₂)² + m₁m₂²/(m₁+m₂)²
    becomes m₁m₂/(m₁+m₂) and l₁²m₁ + l₁²m₂ becomes l₁²(m₁+m₂).
    """
    expr = sp.expand(expr)
    if expr == 0:
        return expr
    groups: dict = {}
    for term in sp.Add.make_args(expr):
        coeff, shape = term.as_independent(*variables, t, as_Add=False)
        groups[shape] = groups.get(shape, 0) + coeff
    return sp.Add(*[sp.factor(c) * shape for shape, c in groups.items()])


def is_zero(expr) -> bool:
    """Zero after the cheap rules; falls back to simplify only for small expressions."""
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    reduced = tidy(expr)
    if reduced == 0:
        return True
    if sp.count_ops(reduced) < 200:
        return sp.simplify(reduced) == 0
    return False


# --- Lagrange's equations -----------------------------------------------------------


def _check_expression(expr, what: str):
    return as_expression(expr, what)


def _check_generalized_forces(forces, n: int, coords):
    if forces is None:
        return [sp.Integer(0)] * n
    forces = as_sequence(forces, "forces")
    if len(forces) != n:
        raise LagrangeError(
            f"forces: give one generalized force per coordinate "
            f"({', '.join(map(str, coords))}), got {len(forces)}."
        )
    return [
        _check_expression(f, f"generalized force Φ for {c}")
        for f, c in zip(forces, coords, strict=True)
    ]


def lagrange_equations(L, coords, forces=None) -> list:
    """Residuals of Lagrange's equations, one per coordinate  (§2-3, §2-5).

        E_α = d/dt (∂L/∂q̇_α) − ∂L/∂q_α − Φ_α   (each = 0 on a motion)

    ``L`` is any Lagrangian in the coordinates q(t), their first derivatives and t;
    ``forces`` the generalized forces Φ_α of what L leaves out (``None``: none). With
    L = E_c and Φ_α the applied forces this is equation (6) of §2-3; with L = E_c − U
    and no Φ, the conservative form of §2-5.
    """
    L = _check_expression(L, "the Lagrangian")
    plain = PlainCoordinates.of(coords)
    phi = [
        plain.plain(f) for f in _check_generalized_forces(forces, len(plain.q), plain.coordinates)
    ]
    Lp = plain.plain(L)
    residuals = []
    for a, v, f in zip(plain.q, plain.qdot, phi, strict=True):
        residuals.append(plain.time_derivative(sp.diff(Lp, v)) - sp.diff(Lp, a) - f)
    return [plain.unplain(r) for r in residuals]


def linear_in_accelerations(equations, coords):
    """(M, F) with the residuals E = M q̈ − F: M = ∂E/∂q̈, F = −E(q̈ = 0)."""
    plain = PlainCoordinates.of(coords)
    eqs = [
        plain.plain(_check_expression(e, "equation")) for e in as_sequence(equations, "equations")
    ]
    if len(eqs) != len(plain.q):
        raise LagrangeError(f"give one equation per coordinate ({len(plain.q)}), got {len(eqs)}.")
    M = sp.Matrix(eqs).jacobian(plain.qddot)
    if M.has(*plain.qddot):
        raise LagrangeError("the equations are not linear in the accelerations q̈.")
    F = -sp.Matrix(eqs).xreplace({a: 0 for a in plain.qddot})
    return plain.unplain(M), plain.unplain(F)


def solve_jointly(M: sp.Matrix, F: sp.Matrix, coords) -> sp.Matrix:
    """q̈ = M⁻¹ F, all components at once; a singular M is a clear error."""
    n = M.shape[0]
    for i in range(n):
        if all(is_zero(M[i, j]) for j in range(n)):
            raise SingularMassMatrixError(
                f"the mass matrix is singular: coordinate {coords[i]} carries no kinetic "
                "energy (its row of M is zero), so its acceleration is undetermined. "
                "Remove it, or give the particle it moves a mass."
            )
    if n <= 3:
        det = sp.factor_terms(tidy(M.det(method="berkowitz")))
        if is_zero(det):
            raise SingularMassMatrixError(
                "the mass matrix is singular (det M = 0): the coordinates "
                f"{', '.join(map(str, coords))} are not independent; drop one."
            )
        adj = M.adjugate()
        return sp.Matrix([sp.Add(*[adj[i, j] * F[j] for j in range(n)]) / det for i in range(n)])
    return M.LUsolve(F)


def solve_accelerations(equations, coords) -> dict:
    """{q̈_α: expression}, solved jointly from Lagrange's equations  (§2-3).

    The residuals are linear in the accelerations, E = M q̈ − F, so q̈ = M⁻¹ F. All
    accelerations are solved together: each equation generally contains several of them.
    """
    coords = check_coordinates(coords)
    M, F = linear_in_accelerations(equations, coords)
    acc = solve_jointly(M, F, coords)
    return {c.diff(t, 2): acc[i] for i, c in enumerate(coords)}


# --- metric and generalized forces --------------------------------------------------


def _plain_or_functions(coords):
    """Coordinates may be plain symbols or functions of t; return (symbols, back-map)."""
    if isinstance(coords, sp.Basic) and not isinstance(coords, sp.Tuple):
        coords = (coords,)
    coords = tuple(as_sequence(coords, "coordinates"))
    if coords and all(isinstance(c, sp.Symbol) for c in coords):
        for c in coords:
            if coords.count(c) > 1:
                raise LagrangeError(f"coordinate {c} appears twice; list each coordinate once.")
        return coords, None
    plain = PlainCoordinates.of(coords)
    return plain.q, plain


def metric_tensor(position, coords) -> sp.Matrix:
    """g_ij = ∂r/∂q_i · ∂r/∂q_j, so that ds² = Σ_ij g_ij dq_i dq_j  (§2-6).

    ``position`` is r(q) in Cartesian components; ``coords`` plain symbols or
    functions of t. For a particle of mass m, E_c = (m/2) Σ g_ij q̇_i q̇_j.

    >>> import sympy as sp
    >>> from lagrange_lib import spherical
    >>> r, th, ph = sp.symbols("r theta phi", positive=True)
    >>> metric_tensor(spherical(r, th, ph), [r, th, ph])
    Matrix([
    [1,    0,                  0],
    [0, r**2,                  0],
    [0,    0, r**2*sin(theta)**2]])
    """
    symbols, plain = _plain_or_functions(coords)
    r = as_position(position, what="position")
    if plain is not None:
        r = r.applyfunc(plain.plain)
    J = r.jacobian(symbols)
    n = len(symbols)
    g = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            g[i, j] = g[j, i] = collect_parameters(tidy((J[:, i].T * J[:, j])[0]), symbols)
    return g if plain is None else g.applyfunc(plain.unplain)


def generalized_forces(forces, positions, coords) -> list:
    """Φ_α = Σ_i F_i · ∂r_i/∂q_α: the generalized forces by virtual work  (§2-2).

    δW = Σ_i F_i · δr_i = Σ_α Φ_α δq_α, with δr_i = Σ_α ∂r_i/∂q_α δq_α at fixed t.
    ``forces`` and ``positions`` hold one Cartesian vector per particle.
    """
    if isinstance(positions, sp.MatrixBase):
        positions = [positions]
    if isinstance(forces, sp.MatrixBase):
        forces = [forces]
    positions = [
        as_position(r, what=f"position of particle {i}")
        for i, r in enumerate(as_sequence(positions, "positions"))
    ]
    forces = as_sequence(forces, "forces")
    if len(forces) != len(positions):
        raise PositionError(
            f"forces: give one force vector per particle ({len(positions)}), got {len(forces)}."
        )
    forces = [
        sp.zeros(r.shape[0], 1)
        if (not isinstance(f, bool) and isinstance(f, int | float | sp.Expr) and f == 0)
        else as_position(f, what=f"force on particle {i}")
        for i, (f, r) in enumerate(zip(forces, positions, strict=True))
    ]
    for i, (f, r) in enumerate(zip(forces, positions, strict=True)):
        if f.shape != r.shape:
            raise PositionError(
                f"force on particle {i} has {f.shape[0]} components, its position {r.shape[0]}."
            )
    symbols, plain = _plain_or_functions(coords)
    if plain is not None:
        positions = [r.applyfunc(plain.plain) for r in positions]
        forces = [f.applyfunc(plain.plain) for f in forces]
    phi = []
    for a in symbols:
        total = sp.Add(
            *[tidy((f.T * r.diff(a))[0]) for f, r in zip(forces, positions, strict=True)]
        )
        phi.append(collect_parameters(total, symbols))
    return phi if plain is None else [plain.unplain(p) for p in phi]


def energy_function(L, coords):
    """h = Σ_α p_α q̇_α − L with p_α = ∂L/∂q̇_α: the Jacobi integral  (§2-5).

    dh/dt = −∂L/∂t on a motion, so h is conserved when L does not depend on t
    explicitly; it equals E_c + U only when the transformation relations do not
    depend on time (scleronomic) and U does not depend on velocities.
    """
    L = _check_expression(L, "the Lagrangian")
    plain = PlainCoordinates.of(coords)
    Lp = plain.plain(L)
    h = sp.Add(*[sp.diff(Lp, v) * v for v in plain.qdot]) - Lp
    return plain.unplain(h)
