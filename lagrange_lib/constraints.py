"""Constraints and degrees of freedom  (§2-1, §2-7).

A holonomic constraint is an equation C(r_1, …, r_N, t) = 0 between Cartesian
coordinates. K such constraints leave n = 3N − K degrees of freedom, where K
counts the *independent* constraints: the rank of the constraint Jacobian
∂C_α/∂x_j on the configurations that satisfy the constraints.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from scipy.optimize import least_squares

from .coordinates import as_expression, as_sequence, t
from .errors import ConstraintError, LagrangeTypeError

__all__ = [
    "degrees_of_freedom",
    "independent_constraints",
    "classify_constraint",
    "ConstraintKind",
    "is_integrable",
]

_SEED = 20240917  # fixed, so that a count is the same on every run


def _as_expressions(constraints) -> list[sp.Expr]:
    if isinstance(constraints, sp.Basic | str):
        constraints = [constraints]
    out = []
    for k, c in enumerate(as_sequence(constraints, "constraints")):
        if isinstance(c, str):
            raise LagrangeTypeError(
                f"constraint {c!r} is a string; write it as a sympy expression or Eq, "
                "e.g. sympy.Eq(x**2 + y**2, l**2)."
            )
        if isinstance(c, sp.Equality):
            c = c.lhs - c.rhs
        if c is sp.true or c is sp.false:
            raise ConstraintError(
                f"constraint {k} is {c}: an Eq that sympy already evaluated; "
                "pass the expression C of C = 0 itself."
            )
        c = as_expression(c, f"constraint {k}")
        if c.has(sp.I):
            raise ConstraintError(f"constraint {c} = 0 is complex; constraints are real equations.")
        out.append(c)
    return out


def _as_variables(cartesian) -> list[sp.Expr]:
    if isinstance(cartesian, sp.Basic) and not isinstance(cartesian, sp.Tuple):
        cartesian = [cartesian]
    variables = as_sequence(cartesian, "the Cartesian coordinates")
    if not variables:
        raise ConstraintError("give the Cartesian coordinates x_1 … x_3N the constraints bind.")
    for v in variables:
        if not isinstance(v, sp.Symbol | sp.core.function.AppliedUndef):
            raise ConstraintError(
                f"{v!r} is not a coordinate symbol; list the Cartesian coordinates as symbols "
                "such as sympy.symbols('x y z')."
            )
    for v in variables:
        if variables.count(v) > 1:
            raise ConstraintError(f"coordinate {v} appears twice in the list; give each once.")
    return variables


def _check_holonomic(exprs, variables) -> None:
    for c in exprs:
        if c.has(sp.Derivative):
            raise ConstraintError(
                f"constraint {c} involves velocities: it is not holonomic, and it restricts "
                "velocities rather than positions; test it with is_integrable instead."
            )
        if not any(c.has(v) for v in variables):
            raise ConstraintError(
                f"constraint {c} = 0 involves none of the coordinates "
                f"{', '.join(map(str, variables))}; drop it or list its coordinates."
            )


def _numeric_constraints(exprs, variables, rng):
    """(residual, jacobian, number of variables) with parameters at fixed generic values."""
    # Real, as the coordinates are: |x| then differentiates to sign(x).
    plain = [sp.Dummy(f"x{j}", real=True) for j in range(len(variables))]
    exprs = [c.subs(dict(zip(variables, plain, strict=True))) for c in exprs]
    # Given functions of time (a length l(t) pulled in) are parameters like any other.
    given = set().union(*(c.atoms(sp.core.function.AppliedUndef) for c in exprs))
    if given:
        stand_ins = {f: sp.Dummy(str(f.func)) for f in given}
        exprs = [c.subs(stand_ins) for c in exprs]
    parameters = sorted(set().union(*(c.free_symbols for c in exprs)) - set(plain), key=str)
    values = dict(zip(parameters, rng.uniform(0.7, 1.6, len(parameters)).tolist(), strict=True))
    exprs = [c.subs(values) for c in exprs]
    # numpy and scipy, lambdify's own default when scipy is there: besselj, gamma, erf, …
    f = sp.lambdify([plain], exprs, ["numpy", "scipy"])
    fj = sp.lambdify([plain], sp.Matrix(exprs).jacobian(plain), ["numpy", "scipy"])

    def residual(x):
        return np.asarray(f(x), dtype=float).ravel()

    def jacobian(x):
        return np.asarray(fj(x), dtype=float).reshape(len(exprs), len(plain))

    return residual, jacobian, len(plain)


def _ranks_on_the_constraint_set(residual, jacobian, size, rng, wanted=5, tries=40) -> list[int]:
    """Ranks of the constraint Jacobian at points found by least squares from random starts."""
    ranks = []
    for _ in range(tries):
        x0 = rng.uniform(-1.5, 1.5, size)
        try:
            sol = least_squares(residual, x0, jac=jacobian, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        except (ValueError, FloatingPointError, ZeroDivisionError):
            continue
        if not np.all(np.isfinite(sol.x)) or np.max(np.abs(sol.fun)) > 1e-9:
            continue
        # Each row scaled to unit length first: a constraint times a factor is the same
        # constraint, so 10⁹ x = 0 and y = 0 are two, whatever the units of each.
        J = jacobian(sol.x)
        norms = np.linalg.norm(J, axis=1, keepdims=True)
        J = J / np.where(norms > 0, norms, 1.0)  # a zero row stays zero
        s = np.linalg.svd(J, compute_uv=False)
        ranks.append(int(np.sum(s > 1e-7)))
        if len(ranks) == wanted:
            break
    return ranks


def independent_constraints(constraints, cartesian) -> int:
    """K: the number of independent holonomic constraints among ``constraints``  (§2-1).

    K is the rank of the Jacobian J_αj = ∂C_α/∂x_j at generic configurations that
    satisfy every constraint, so a constraint implied by the others does not count.
    Parameters (lengths, masses) and the time take fixed generic values; points on
    the constraint set are found by least squares from seeded random starts, and
    the rank is read from the singular values of J there, each row scaled to unit length
    first, so that the count does not depend on the units of each constraint. (A
    constraint whose gradient vanishes on its own set, such as x² = 0, is degenerate: its
    row is read where least squares stops, near the set, and counts as one.)
    """
    exprs = _as_expressions(constraints)
    variables = _as_variables(cartesian)
    if not exprs:
        return 0
    _check_holonomic(exprs, variables)
    rng = np.random.default_rng(_SEED)
    residual, jacobian, size = _numeric_constraints(exprs, variables, rng)
    ranks = _ranks_on_the_constraint_set(residual, jacobian, size, rng)
    if not ranks:
        raise ConstraintError(
            "no configuration satisfies all the constraints "
            f"{', '.join(f'{c} = 0' for c in exprs)}; are they consistent?"
        )
    return max(ranks)


def degrees_of_freedom(constraints, cartesian) -> int:
    """n = 3N − K: degrees of freedom left by K independent holonomic constraints  (§2-1).

    ``cartesian`` lists the 3N (or 2N, for a plane problem) Cartesian coordinates;
    ``constraints`` the expressions C_α (or ``sympy.Eq``) with C_α = 0. A redundant
    constraint, one implied by the others, does not reduce n.

    >>> import sympy as sp
    >>> x, y, z, l = sp.symbols("x y z l", real=True)
    >>> degrees_of_freedom([z, x**2 + y**2 - l**2], [x, y, z])
    1
    """
    variables = _as_variables(cartesian)
    return len(variables) - independent_constraints(constraints, variables)


# --- kinds of constraint (§2-7) ------------------------------------------------------


@dataclass(frozen=True)
class ConstraintKind:
    """How a constraint is classified  (§2-7).

    ``holonomic``: expressible as f(r_1, …, r_N, t) = 0. ``rheonomic``: depends on
    time explicitly (∂f/∂t ≠ 0); ``scleronomic`` is its opposite. For a velocity
    constraint, ``pfaffian`` holds its coefficients (a_1, …, a_m; a_t) in
    Σ a_i ẋ_i + a_t = 0, and ``integrable`` whether that form is integrable.
    """

    holonomic: bool
    rheonomic: bool
    kind: str
    pfaffian: tuple | None = None
    integrable: bool | None = None

    @property
    def scleronomic(self) -> bool:
        """True when the constraint does not depend on t explicitly."""
        return not self.rheonomic

    def __str__(self) -> str:
        return self.kind


def _explicit_time(expr, variables) -> bool:
    """Does expr depend on t other than through the listed coordinates?"""
    stand_in = {v: sp.Dummy() for v in variables if not isinstance(v, sp.Symbol)}
    plain = expr.xreplace(stand_in)
    return bool(plain.has(t))


def classify_constraint(constraint, cartesian) -> ConstraintKind:
    """Holonomic or not, rheonomic or scleronomic  (§2-7).

    ``constraint`` is an expression (or ``Eq``) equal to zero, or an inequality.
    A constraint between the coordinates (and t) only is holonomic. A constraint on
    velocities — coordinates given as functions of t, with their derivatives — that
    is linear in them is a Pfaffian form Σ a_i ẋ_i + a_t = 0: it is holonomic exactly
    when the form is integrable (:func:`is_integrable`), integrating factor or not.
    An inequality, or a constraint non-linear in the velocities, is non-holonomic.
    A constraint is rheonomic when it involves t explicitly (∂f/∂t ≠ 0).
    """
    variables = _as_variables(cartesian)
    if isinstance(constraint, sp.core.relational.Relational) and not isinstance(
        constraint, sp.Equality
    ):
        expr = constraint.lhs - constraint.rhs
        return ConstraintKind(
            False,
            _explicit_time(expr, variables),
            "non-holonomic (an inequality, not an equation)",
        )
    (expr,) = _as_expressions([constraint])
    velocities = [v.diff(t) for v in variables if not isinstance(v, sp.Symbol)]
    if not expr.has(sp.Derivative):
        rheo = _explicit_time(expr, variables)
        return ConstraintKind(True, rheo, f"holonomic, {'rheonomic' if rheo else 'scleronomic'}")
    if len(velocities) != len(variables):
        raise ConstraintError(
            f"constraint {expr} involves velocities; give the coordinates as functions of t "
            "(e.g. sympy.Function('x')(t)) so that their derivatives can be recognised."
        )
    stray = {d for d in expr.atoms(sp.Derivative) if d not in velocities}
    if stray:
        raise ConstraintError(
            f"constraint {expr} contains {', '.join(map(str, stray))}, which is not the "
            "velocity of a listed coordinate."
        )
    plain_v = [sp.Dummy(f"v{i}") for i in range(len(velocities))]
    flat = expr.xreplace(dict(zip(velocities, plain_v, strict=True)))
    coeffs = [sp.diff(flat, v) for v in plain_v]
    if any(c.has(*plain_v) for c in coeffs):
        rheo = _explicit_time(flat, variables)
        return ConstraintKind(False, rheo, "non-holonomic (non-linear in the velocities)")
    a_t = sp.expand(flat.xreplace({v: 0 for v in plain_v}))
    # Each coefficient on its own: in t ẋ + (1 − t) ẏ the sum of the coefficients is free of t.
    rheo = any(_explicit_time(c, variables) for c in (*coeffs, a_t)) or a_t != 0
    plain_x = [sp.Dummy(str(v.func)) for v in variables]
    to_plain = dict(zip(variables, plain_x, strict=True))
    form = [c.xreplace(to_plain) for c in coeffs]
    names = list(plain_x)
    if rheo:
        form.append(a_t.xreplace(to_plain))
        names.append(t)
    integrable = is_integrable([form], names)
    time = "rheonomic" if rheo else "scleronomic"
    if integrable:
        kind = f"holonomic ({time}), an integrable velocity constraint"
    else:
        kind = f"non-holonomic, a non-integrable Pfaffian form ({time})"
    return ConstraintKind(integrable, rheo, kind, (*coeffs, a_t), integrable)


def _check_variables(variables) -> list:
    if isinstance(variables, sp.Basic) and not isinstance(variables, sp.Tuple):
        variables = [variables]
    variables = as_sequence(variables, "variables")
    if not variables:
        raise ConstraintError("give the variables of the forms, e.g. [x, y, theta].")
    for v in variables:
        if not isinstance(v, sp.Symbol):
            raise ConstraintError(f"{v!r} is not a plain symbol; Pfaffian forms use symbols.")
        if variables.count(v) > 1:
            raise ConstraintError(f"variable {v} appears twice; give the variables once each.")
    return variables


def _check_forms(forms, variables) -> sp.Matrix:
    """The coefficients a_ki as a matrix, one row per constraint, or an error saying why not."""
    if isinstance(forms, sp.MatrixBase):
        forms = forms.tolist()
    forms = as_sequence(forms, "forms")
    if not forms:
        raise ConstraintError("give at least one Pfaffian form (a list of coefficients).")
    if not any(isinstance(f, list | tuple | sp.MatrixBase | sp.Tuple) for f in forms):
        raise ConstraintError(
            "forms is one flat list of coefficients; give a list of forms, one list of "
            f"coefficients per constraint, e.g. [{list(forms)}]."
        )
    rows = []
    for k, f in enumerate(forms):
        f = as_sequence(f, f"Pfaffian form {k}")
        if len(f) != len(variables):
            raise ConstraintError(
                f"Pfaffian form {k} has {len(f)} coefficients for {len(variables)} variables "
                f"({', '.join(map(str, variables))}); give one coefficient per variable."
            )
        rows.append([as_expression(c, f"coefficient {j} of form {k}") for j, c in enumerate(f)])
    A = sp.Matrix(rows)
    if all(c == 0 for c in A):
        raise ConstraintError("every coefficient is zero: the forms constrain nothing.")
    return A


def lie_bracket(X, Y, variables) -> sp.Matrix:
    """[X, Y]^i = Σ_j (X^j ∂_j Y^i − Y^j ∂_j X^i): the bracket of two vector fields."""
    return sp.Matrix(
        [
            sum(X[j] * sp.diff(Y[k], v) - Y[j] * sp.diff(X[k], v) for j, v in enumerate(variables))
            for k in range(len(variables))
        ]
    )


def is_integrable(forms, variables) -> bool:
    """Are the Pfaffian constraints Σ_i a_ki dx_i = 0 (k = 1 … K) integrable?  (§2-7, Frobenius)

    ``forms`` holds one list of coefficients a_k1 … a_km per constraint, ``variables``
    the m variables x_i (include t as a variable for a time-dependent form). The allowed
    directions X (with Σ_i a_ki X^i = 0 for every k) form a distribution; by Frobenius'
    theorem the constraints integrate to K relations f_k(x) = 0 — they are holonomic —
    exactly when every Lie bracket [X, Y] of two allowed directions is allowed again. A
    form that needs an integrating factor, such as y dx − x dy, is integrable.

    >>> import sympy as sp
    >>> x, y, th = sp.symbols("x y theta")
    >>> is_integrable([[sp.sin(th), -sp.cos(th), 0]], [x, y, th])   # knife edge
    False
    >>> is_integrable([[y, -x]], [x, y])
    True
    """
    variables = _check_variables(variables)
    A = _check_forms(forms, variables)
    directions = A.nullspace(simplify=True)
    for i, X in enumerate(directions):
        for Y in directions[i + 1 :]:
            residual = A * lie_bracket(X, Y, variables)
            if any(sp.simplify(sp.together(r)) != 0 for r in residual):
                return False
    return True
