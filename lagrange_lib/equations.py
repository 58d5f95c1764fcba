"""Lagrange's equations as pure functions on sympy expressions  (§2-2 to §2-6).

Each function mirrors a formula of the text. Coordinates are functions of t, as made by
:func:`~lagrange_lib.coordinates.coordinates`, and results come back in q(t), q̇(t), q̈(t).
Internally everything is differentiated on plain symbols (see ``lagrange_lib._plain``); a
caller that already works on plain symbols (``System`` does) passes its
``PlainCoordinates`` instead of the coordinates and gets plain results, with no conversion.

The kinetic energy of particles at r_i(q, t) splits by degree in the velocities,

    E_c = ½ Σ_i m_i ṙ_i² = ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀ = T₂ + T₁ + T₀,

and Lagrange's equations of L = E_c − U(q, t) with generalized forces Φ are M q̈ = F, F given
by the Christoffel symbols of M and the rheonomic terms (:func:`christoffel_forcing`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import sympy as sp
from sympy.matrices.exceptions import NonInvertibleMatrixError

from ._plain import PlainCoordinates, plain_or_functions
from ._simplify import collect_parameters, is_zero, tidy
from .coordinates import as_expression, as_force, as_position, as_sequence, check_coordinates, t
from .errors import ConstraintError, LagrangeError, PositionError, SingularMassMatrixError

__all__ = [
    "lagrange_equations",
    "linear_in_accelerations",
    "solve_jointly",
    "solve_accelerations",
    "metric_tensor",
    "generalized_forces",
    "variation",
    "kinetic_energy_parts",
    "christoffel_forcing",
    "energy_function",
    "energy_function_from_parts",
    "pfaffian_form",
    "constraint_acceleration",
    "solve_with_multipliers",
]


def _plain(coords) -> tuple[PlainCoordinates, Callable, Callable]:
    """(plain symbols, to-plain, from-plain): for PlainCoordinates, nothing to convert."""
    if isinstance(coords, PlainCoordinates):
        return coords, _same, _same
    plain = PlainCoordinates.of(coords)
    return plain, plain.plain, plain.unplain


def _same(expr):
    return expr


def _forces_per_coordinate(forces, plain: PlainCoordinates) -> list:
    if forces is None:
        return [sp.Integer(0)] * len(plain.q)
    forces = as_sequence(forces, "forces")
    if len(forces) != len(plain.q):
        raise LagrangeError(
            f"forces: give one generalized force per coordinate "
            f"({', '.join(map(str, plain.coordinates))}), got {len(forces)}."
        )
    return [
        as_expression(f, f"generalized force Φ for {c}")
        for f, c in zip(forces, plain.coordinates, strict=True)
    ]


# --- Lagrange's equations ------------------------------------------------------------


def lagrange_equations(L, coords, forces=None) -> list:
    """Residuals of Lagrange's equations, one per coordinate  (§2-3, §2-5)::

        E_α = d/dt (∂L/∂q̇_α) − ∂L/∂q_α − Φ_α   (each = 0 on a motion)

    ``L`` is any Lagrangian in the coordinates q(t), their first derivatives and t;
    ``forces`` the generalized forces Φ_α of what L leaves out (``None``: none). With
    L = E_c and Φ_α the applied forces this is equation (6) of §2-3; with L = E_c − U
    and no Φ, the conservative form of §2-5.

    >>> import sympy as sp
    >>> from lagrange_lib import coordinates, t
    >>> (x,) = coordinates("x")
    >>> m, k = sp.symbols("m k", positive=True)
    >>> lagrange_equations(m * x.diff(t) ** 2 / 2 - k * x**2 / 2, [x])
    [k*x(t) + m*Derivative(x(t), (t, 2))]
    """
    L = as_expression(L, "the Lagrangian")
    plain, to_plain, back = _plain(coords)
    phi = [to_plain(f) for f in _forces_per_coordinate(forces, plain)]
    Lp = to_plain(L)
    return [
        back(plain.time_derivative(sp.diff(Lp, v)) - sp.diff(Lp, q) - f)
        for q, v, f in zip(plain.q, plain.qdot, phi, strict=True)
    ]


def linear_in_accelerations(equations, coords) -> tuple[sp.Matrix, sp.Matrix]:
    """(M, F) with the residuals E = M q̈ − F: M = ∂E/∂q̈, F = −E(q̈ = 0)."""
    plain, to_plain, back = _plain(coords)
    eqs = [to_plain(as_expression(e, "equation")) for e in as_sequence(equations, "equations")]
    if len(eqs) != len(plain.q):
        raise LagrangeError(f"give one equation per coordinate ({len(plain.q)}), got {len(eqs)}.")
    M = sp.Matrix(eqs).jacobian(plain.qddot)
    if M.has(*plain.qddot):
        raise LagrangeError("the equations are not linear in the accelerations q̈.")
    F = -sp.Matrix(eqs).xreplace({a: 0 for a in plain.qddot})
    return back(M), back(F)


def solve_jointly(M: sp.Matrix, F: sp.Matrix, coords: Sequence) -> sp.Matrix:
    """q̈ = M⁻¹ F, all components at once; a singular M is a clear error.

    ``F`` is a column, or a matrix of several columns solved with the same M.

    Up to three coordinates by the adjugate over the (tidied) determinant, beyond by LU.
    ``coords`` only names the coordinates in the error messages.
    """
    n = M.shape[0]
    for i in range(n):
        if all(is_zero(M[i, j]) for j in range(n)):
            raise SingularMassMatrixError(
                f"the mass matrix is singular: coordinate {coords[i]} carries no kinetic "
                "energy (its row of M is zero), so its acceleration is undetermined. "
                "Remove it, or give the particle it moves a mass."
            )
    F = sp.Matrix(F)
    if all(M[i, j] == 0 for i in range(n) for j in range(n) if i != j):  # diagonal: divide
        return sp.Matrix(n, F.shape[1], lambda i, k: F[i, k] / M[i, i])
    dependent = SingularMassMatrixError(
        "the mass matrix is singular (det M = 0): the coordinates "
        f"{', '.join(map(str, coords))} are not independent; drop one."
    )
    if n <= 3:
        det = sp.factor_terms(tidy(M.det(method="berkowitz")))
        if is_zero(det):
            raise dependent
        adj = M.adjugate()
        return sp.Matrix(
            n, F.shape[1], lambda i, k: sp.Add(*[adj[i, j] * F[j, k] for j in range(n)]) / det
        )
    try:
        return M.LUsolve(F)
    except NonInvertibleMatrixError:
        raise dependent from None


def solve_accelerations(equations, coords) -> dict:
    """{q̈_α: expression}, solved jointly from Lagrange's equations  (§2-3).

    The residuals are linear in the accelerations, E = M q̈ − F, so q̈ = M⁻¹ F. All
    accelerations are solved together: each equation generally contains several of them.
    """
    coords = check_coordinates(coords)
    M, F = linear_in_accelerations(equations, coords)
    acc = solve_jointly(M, F, coords)
    return {c.diff(t, 2): acc[i] for i, c in enumerate(coords)}


# --- the kinetic energy and the metric -------------------------------------------------


def _dot(u: sp.Matrix, v: sp.Matrix) -> sp.Expr:
    return tidy(sp.Add(*[a * b for a, b in zip(u, v, strict=True)]))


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
    symbols, plain = plain_or_functions(coords)
    r = as_position(position, what="position")
    if plain is not None:
        r = plain.plain(r)
    J = r.jacobian(symbols)
    n = len(symbols)
    g = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            g[i, j] = g[j, i] = collect_parameters(_dot(J[:, i], J[:, j]), symbols)
    return g if plain is None else plain.unplain(g)


def kinetic_energy_parts(
    masses: Sequence, positions: Sequence[sp.Matrix], coords
) -> tuple[sp.Matrix, sp.Matrix, sp.Expr]:
    """(M, b, T₀) with E_c = ½ Σ_i m_i ṙ_i² = ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀  (§2-3, §2-6)::

        M_αβ = Σ_i m_i ∂r_i/∂q_α · ∂r_i/∂q_β,   b_α = Σ_i m_i ∂r_i/∂q_α · ∂r_i/∂t,
        T₀ = ½ Σ_i m_i (∂r_i/∂t)²,

    from ṙ_i = Σ_α ∂r_i/∂q_α q̇_α + ∂r_i/∂t. M is Σ_i m_i times the metric of each particle's
    relations; b and T₀ vanish when no r_i depends on t explicitly (scleronomic).
    """
    plain, to_plain, back = _plain(coords)
    masses = [as_expression(m, "mass") for m in as_sequence(masses, "masses")]
    rs = [to_plain(as_position(r, what="particle position")) for r in positions]
    if len(rs) != len(masses):
        raise PositionError(f"give one mass per position ({len(rs)}), got {len(masses)}.")
    q, n = plain.q, len(plain.q)
    J = [r.jacobian(q) for r in rs]
    v0 = [r.applyfunc(lambda e: e.diff(t)) for r in rs]  # elementwise: cheaper than Matrix.diff

    def weighted(parts):
        return collect_parameters(sp.Add(*[m * p for m, p in zip(masses, parts, strict=True)]), q)

    M = sp.zeros(n, n)
    for a in range(n):
        for c in range(a, n):
            M[a, c] = M[c, a] = weighted([_dot(Ji[:, a], Ji[:, c]) for Ji in J])
    b = sp.zeros(n, 1)
    T0 = sp.Integer(0)
    if any(w != sp.zeros(*w.shape) for w in v0):
        for a in range(n):
            b[a] = weighted([_dot(Ji[:, a], w) for Ji, w in zip(J, v0, strict=True)])
        T0 = weighted([_dot(w, w) for w in v0]) / 2
    return back(M), back(b), back(T0)


def _partial(expr: sp.Expr, x: sp.Symbol) -> sp.Expr:
    """∂expr/∂x, term by term, leaving each term's factors free of x out of the product rule."""
    if not expr.has(x):
        return sp.S.Zero
    if expr.is_Add:
        return sp.Add(*[_partial(term, x) for term in expr.args])
    if expr.is_Mul:
        constant, varying = expr.as_independent(x, as_Add=False)
        if constant != 1:
            return constant * varying.diff(x)
    return expr.diff(x)


def _symmetric_partial(M: sp.Matrix, x: sp.Symbol) -> sp.Matrix:
    """∂M/∂x of a symmetric matrix, each entry above the diagonal differentiated once."""
    n = M.shape[0]
    D = sp.zeros(n, n)
    for i in range(n):
        for j in range(i, n):
            D[i, j] = D[j, i] = _partial(M[i, j], x)
    return D


def christoffel_forcing(M, b, T0, U, forces, coords) -> sp.Matrix:
    """F of M q̈ = F, Lagrange's equations of L = ½ q̇ᵀ M q̇ + bᵀ q̇ + T₀ − U with forces Φ::

        F_α = Φ_α − Σ_βγ Γ_α,βγ q̇_β q̇_γ − Σ_β (∂_t M_αβ + ∂_β b_α − ∂_α b_β) q̇_β
              − ∂_t b_α + ∂_α T₀ − ∂_α U,
        Γ_α,βγ = ½ (∂_γ M_αβ + ∂_β M_αγ − ∂_α M_βγ)   (Christoffel symbols of the first kind).

    M, b, T₀ and U depend on q and t only (U not on the velocities); ``forces`` holds one Φ_α
    per coordinate (or ``None``). The term ∂_β b_α − ∂_α b_β is the gyroscopic (Coriolis)
    force of a moving frame, −∂_t b_α and ∂_α T₀ its transport forces.
    """
    plain, to_plain, back = _plain(coords)
    M, b = to_plain(sp.Matrix(M)), to_plain(sp.Matrix(b))
    T0, U = to_plain(as_expression(T0, "T₀")), to_plain(as_expression(U, "the potential"))
    if U.has(*plain.qdot):
        raise LagrangeError(
            "the potential depends on velocities; use lagrange_equations on the Lagrangian."
        )
    phi = [to_plain(f) for f in _forces_per_coordinate(forces, plain)]
    q, v, n = plain.q, plain.qdot, len(plain.q)
    dM = [_symmetric_partial(M, qk) for qk in q]
    rheonomic = M.has(t) or b != sp.zeros(n, 1) or T0 != 0
    F = []
    for a in range(n):
        terms = []
        for j in range(n):
            for k in range(j, n):
                gamma = (dM[k][a, j] + dM[j][a, k] - dM[a][j, k]) / 2
                if gamma != 0:
                    terms.append((1 if j == k else 2) * gamma * v[j] * v[k])
        if rheonomic:
            for j in range(n):
                coeff = M[a, j].diff(t) + b[a].diff(q[j]) - b[j].diff(q[a])
                if coeff != 0:
                    terms.append(coeff * v[j])
            terms.append(b[a].diff(t) - T0.diff(q[a]))
        terms.append(collect_parameters(U.diff(q[a]), q))
        F.append(phi[a] - sp.Add(*terms))
    return back(sp.Matrix(F))


# --- generalized forces -----------------------------------------------------------------


def generalized_forces(forces, positions, coords) -> list:
    """Φ_α = Σ_i F_i · ∂r_i/∂q_α: the generalized forces by virtual work  (§2-2).

    δW = Σ_i F_i · δr_i = Σ_α Φ_α δq_α, with δr_i = Σ_α ∂r_i/∂q_α δq_α at fixed t.
    ``forces`` and ``positions`` hold one Cartesian vector per particle (a force may be
    given as 0); ``coords`` are plain symbols or functions of t.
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
        as_force(f, r.shape[0], what=f"force on particle {i}")
        for i, (f, r) in enumerate(zip(forces, positions, strict=True))
    ]
    if isinstance(coords, PlainCoordinates):
        symbols, plain = coords.q, None
    else:
        symbols, plain = plain_or_functions(coords)
    if plain is not None:
        positions = [plain.plain(r) for r in positions]
        forces = [plain.plain(f) for f in forces]
    phi = [
        collect_parameters(
            sp.Add(*[_dot(f, r.diff(a)) for f, r in zip(forces, positions, strict=True)]),
            symbols,
        )
        for a in symbols
    ]
    return phi if plain is None else [plain.unplain(p) for p in phi]


def variation(expr, coords, deltas):
    """δf = Σ_α ∂f/∂q_α δq_α: the virtual differential, at fixed t  (§2-2).

    ``expr`` is f(q, t) (a scalar or a Matrix, such as a position r_i); ``deltas`` holds the
    virtual displacements δq_α, one per coordinate (symbols, or anything sympy multiplies).
    There is no ∂f/∂t δt term: a virtual displacement is taken with the clock stopped.

    >>> import sympy as sp
    >>> from lagrange_lib import coordinates, polar
    >>> r, phi = coordinates("r phi")
    >>> dr, dphi = sp.symbols("delta_r delta_phi")
    >>> variation(polar(r, phi), [r, phi], [dr, dphi])
    Matrix([
    [-delta_phi*r(t)*sin(phi(t)) + delta_r*cos(phi(t))],
    [ delta_phi*r(t)*cos(phi(t)) + delta_r*sin(phi(t))]])
    """
    plain, to_plain, back = _plain(coords)
    deltas = [sp.sympify(d) for d in as_sequence(deltas, "deltas")]
    if len(deltas) != len(plain.q):
        raise LagrangeError(
            f"give one virtual displacement per coordinate ({len(plain.q)}), got {len(deltas)}."
        )
    if isinstance(expr, sp.MatrixBase):
        return sp.Matrix(expr).applyfunc(lambda e: variation(e, coords, deltas))
    f = to_plain(as_expression(expr, "the quantity to vary"))
    if f.has(*plain.qdot):
        raise LagrangeError("a variation is taken of f(q, t); this expression holds velocities.")
    return back(sp.Add(*[sp.diff(f, q) * d for q, d in zip(plain.q, deltas, strict=True)]))


# --- the energy function ----------------------------------------------------------------


def energy_function(L, coords):
    """h = Σ_α p_α q̇_α − L with p_α = ∂L/∂q̇_α: the Jacobi integral  (§2-5).

    dh/dt = −∂L/∂t + Σ_α Φ_α q̇_α on a motion, so h is conserved when L does not depend on t
    explicitly and no generalized force does work; it equals E_c + U only when the
    transformation relations do not depend on time (scleronomic) and U does not depend on
    velocities.
    """
    L = as_expression(L, "the Lagrangian")
    plain, to_plain, back = _plain(coords)
    Lp = to_plain(L)
    return back(sp.Add(*[sp.diff(Lp, v) * v for v in plain.qdot]) - Lp)


def energy_function_from_parts(M, T0, U, coords):
    """h = T₂ − T₀ + U for L = T₂ + T₁ + T₀ − U(q, t)  (Euler's theorem on homogeneous functions).

    Σ_α q̇_α ∂T_k/∂q̇_α = k T_k for the part T_k of degree k in the velocities, so
    Σ p q̇ − L = 2T₂ + T₁ − (T₂ + T₁ + T₀ − U) = T₂ − T₀ + U, with T₂ = ½ q̇ᵀ M q̇.
    """
    plain, to_plain, back = _plain(coords)
    v = sp.Matrix(plain.qdot)
    M = to_plain(sp.Matrix(M))
    return back((v.T * M * v)[0] / 2 - to_plain(sp.sympify(T0)) + to_plain(sp.sympify(U)))


# --- constraints kept with multipliers ----------------------------------------------------


def pfaffian_form(constraint, coords, label: str | None = None) -> tuple[sp.Matrix, sp.Expr, bool]:
    """(a, a_t, holonomic): the constraint as Σ_α a_α(q, t) q̇_α + a_t(q, t) = 0  (§2-7).

    A holonomic constraint f(q, t) = 0 (no velocity in it) gives its rate,
    a_α = ∂f/∂q_α and a_t = ∂f/∂t; a Pfaffian one is read off as it stands. ``a`` is a
    1 × n row. Anything else (an acceleration, a velocity squared, a constraint on none of
    the coordinates) is refused with a :class:`~lagrange_lib.errors.ConstraintError` that
    names the constraint (as ``label`` when given).
    """
    plain, to_plain, back = _plain(coords)
    if isinstance(constraint, sp.Equality):
        constraint = constraint.lhs - constraint.rhs
    given = as_expression(constraint, "constraint")
    name = label if label is not None else f"{given} = 0"
    g = to_plain(given)
    if g.has(*plain.qddot):
        raise ConstraintError(
            f"constraint {name} contains an acceleration; a constraint restricts "
            "positions, f(q, t) = 0, or velocities, Σ a(q, t) q̇ + a_t(q, t) = 0."
        )
    if not g.has(*plain.q, *plain.qdot):
        raise ConstraintError(
            f"constraint {name} involves none of the coordinates "
            f"{', '.join(map(str, plain.coordinates))}; drop it or write it in them."
        )
    if not g.has(*plain.qdot):
        row = sp.Matrix([[sp.diff(g, q) for q in plain.q]])
        return back(row), back(sp.diff(g, t)), True
    row = sp.Matrix([[sp.diff(g, v) for v in plain.qdot]])
    if row.has(*plain.qdot):
        raise ConstraintError(
            f"constraint {name} is not linear in the velocities; a velocity constraint "
            "the library keeps with a multiplier is Pfaffian, Σ_α a_α(q, t) q̇_α + a_t(q, t) = 0."
        )
    a_t = g.xreplace({v: 0 for v in plain.qdot})
    return back(row), back(a_t), False


def constraint_acceleration(a, a_t, coords) -> sp.Matrix:
    """c with a q̈ = c on a motion that keeps a q̇ + a_t = 0: c = −(ȧ q̇ + ȧ_t)  (§2-7).

    ``a`` is the m × n matrix of the constraints' rows, ``a_t`` their m free terms; the
    time derivatives are total ones along q(t) (the chain rule, as for d/dt ∂L/∂q̇).
    """
    plain, to_plain, back = _plain(coords)
    a, a_t = to_plain(sp.Matrix(a)), to_plain(sp.Matrix(a_t))
    v = sp.Matrix(plain.qdot)
    rates = []
    for k in range(a.shape[0]):
        total = plain.time_derivative(a_t[k])
        for j in range(a.shape[1]):
            total += plain.time_derivative(a[k, j]) * v[j]
        rates.append(-total)
    return back(sp.Matrix(rates))


def solve_with_multipliers(M, F, a, c, coords, labels) -> tuple[sp.Matrix, sp.Matrix]:
    """(q̈, λ) of M q̈ = F + aᵀ λ, a q̈ = c: Lagrange's equations with multipliers  (§2-7).

    Solved through the Schur complement: with X = M⁻¹ aᵀ and y = M⁻¹ F,
    λ = (a X)⁻¹ (c − a y) and q̈ = y + X λ. ``labels`` names the constraints in the error
    raised when a X is singular (constraints that repeat or contradict one another).
    """
    M, F, a, c = (sp.Matrix(x) for x in (M, F, a, c))
    m = a.shape[0]
    both = solve_jointly(M, sp.Matrix.hstack(a.T, F), coords)
    X, y = both[:, :m], both[:, m:]
    S = (a * X).applyfunc(lambda e: sp.factor_terms(tidy(sp.together(e))))
    r = c - a * y
    dependent = ConstraintError(
        f"the constraints {', '.join(labels)} are not independent (a M⁻¹ aᵀ is "
        "singular): one repeats or contradicts the others; drop it."
    )
    if m <= 3:
        det = sp.factor_terms(tidy(S.det(method="berkowitz")))
        if is_zero(det):
            raise dependent
        lam = S.adjugate() * r / det
    else:
        try:
            lam = S.LUsolve(r)
        except NonInvertibleMatrixError:
            raise dependent from None
    return y + X * lam, lam
