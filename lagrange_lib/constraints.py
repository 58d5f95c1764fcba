"""Constraints and degrees of freedom  (§2-1, §2-7).

A holonomic constraint is an equation C(r_1, …, r_N, t) = 0 between Cartesian
coordinates. K such constraints leave n = 3N − K degrees of freedom, where K
counts the *independent* constraints: the rank of the constraint Jacobian
∂C_α/∂x_j on the configurations that satisfy the constraints.
"""

from __future__ import annotations

import numpy as np
import sympy as sp
from scipy.optimize import least_squares

from .errors import ConstraintError, LagrangeTypeError

__all__ = ["degrees_of_freedom", "independent_constraints"]

_SEED = 20240917  # fixed, so that a count is the same on every run


def _as_expressions(constraints) -> list[sp.Expr]:
    if isinstance(constraints, sp.Basic | str):
        constraints = [constraints]
    out = []
    for c in constraints:
        if isinstance(c, str):
            raise LagrangeTypeError(
                f"constraint {c!r} is a string; write it as a sympy expression or Eq, "
                "e.g. sympy.Eq(x**2 + y**2, l**2)."
            )
        if isinstance(c, sp.Equality):
            c = c.lhs - c.rhs
        try:
            c = sp.sympify(c)
        except sp.SympifyError:
            raise LagrangeTypeError(f"constraint {c!r} is not a sympy expression.") from None
        if c is sp.true or c is sp.false or not isinstance(c, sp.Expr):
            raise ConstraintError(
                f"constraint {c} is not an equation C = 0 (an Eq that sympy already "
                "evaluated to True or False?); pass the expression C itself."
            )
        out.append(c)
    return out


def _as_variables(cartesian) -> list[sp.Expr]:
    if isinstance(cartesian, sp.Basic):
        cartesian = [cartesian]
    variables = list(cartesian)
    if not variables:
        raise ConstraintError("give the Cartesian coordinates x_1 … x_3N the constraints bind.")
    for v in variables:
        if not isinstance(v, sp.Symbol | sp.core.function.AppliedUndef):
            raise ConstraintError(
                f"{v!r} is not a coordinate symbol; list the Cartesian coordinates as symbols "
                "such as sympy.symbols('x y z')."
            )
    if len(set(variables)) != len(variables):
        raise ConstraintError("a Cartesian coordinate appears twice in the list; give each once.")
    return variables


def independent_constraints(constraints, cartesian) -> int:
    """K: the number of independent holonomic constraints among ``constraints``  (§2-1).

    K is the rank of the Jacobian J_αj = ∂C_α/∂x_j at generic configurations that
    satisfy every constraint, so a constraint implied by the others does not count.
    Parameters (lengths, masses) and the time take fixed generic values; points on
    the constraint set are found by least squares from seeded random starts, and
    the rank is read from the singular values of J there.
    """
    exprs = _as_expressions(constraints)
    variables = _as_variables(cartesian)
    if not exprs:
        return 0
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

    plain = [sp.Dummy(f"x{j}") for j in range(len(variables))]
    exprs = [c.subs(dict(zip(variables, plain, strict=True))) for c in exprs]
    # Given functions of time (a length l(t) pulled in) are parameters like any other.
    given = set().union(*(c.atoms(sp.core.function.AppliedUndef) for c in exprs))
    if given:
        stand_ins = {f: sp.Dummy(str(f.func)) for f in given}
        exprs = [c.subs(stand_ins) for c in exprs]
    parameters = sorted(set().union(*(c.free_symbols for c in exprs)) - set(plain), key=str)
    rng = np.random.default_rng(_SEED)
    values = {
        p: float(v) for p, v in zip(parameters, rng.uniform(0.7, 1.6, len(parameters)), strict=True)
    }
    exprs = [c.subs(values) for c in exprs]
    jac = sp.Matrix(exprs).jacobian(plain)
    f = sp.lambdify([plain], exprs, "numpy")
    fj = sp.lambdify([plain], jac, "numpy")

    def residual(x):
        return np.asarray(f(x), dtype=float).ravel()

    def jacobian(x):
        return np.asarray(fj(x), dtype=float).reshape(len(exprs), len(plain))

    ranks = []
    for _ in range(40):
        x0 = rng.uniform(-1.5, 1.5, len(plain))
        try:
            sol = least_squares(residual, x0, jac=jacobian, xtol=1e-15, ftol=1e-15, gtol=1e-15)
        except (ValueError, FloatingPointError, ZeroDivisionError):
            continue
        if not np.all(np.isfinite(sol.x)) or np.max(np.abs(sol.fun)) > 1e-9:
            continue
        s = np.linalg.svd(jacobian(sol.x), compute_uv=False)
        ranks.append(int(np.sum(s > 1e-7 * max(1.0, s[0]))))
        if len(ranks) == 5:
            break
    if not ranks:
        raise ConstraintError(
            "no configuration satisfies all the constraints "
            f"{', '.join(f'{c} = 0' for c in _as_expressions(constraints))}; "
            "are they consistent?"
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
