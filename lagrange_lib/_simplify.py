"""Targeted simplification: the two cheap identities the library relies on, and one zero test.

No blanket ``simplify`` is applied to what the library derives. :func:`tidy` applies
sin²a + cos²a = 1 and cos a cos b + sin a sin b = cos(a − b) to the small pieces a mass
matrix is built from; :func:`collect_parameters` factors the parameter coefficient of each
term shape; :func:`is_zero` is the library's one test of "this expression vanishes".
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from functools import lru_cache

import sympy as sp
from sympy.simplify.fu import TR10i

from .coordinates import t

__all__ = ["tidy", "collect_parameters", "is_zero", "SIMPLIFY_UP_TO"]

#: Expressions with fewer operations than this are given to ``sympy.simplify`` when the
#: cheap rules have not already reduced them to zero; larger ones are not (too slow).
SIMPLIFY_UP_TO = 200


def _pythagoras(expr: sp.Expr) -> sp.Expr:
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
def tidy(expr: sp.Expr) -> sp.Expr:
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


def collect_parameters(expr: sp.Expr, variables: Iterable[sp.Symbol]) -> sp.Expr:
    """Σ_k c_k(parameters) f_k(q, t) with each coefficient c_k factored.

    Terms with the same dependence f_k on the ``variables`` and on t are gathered and their
    parameter coefficients factored, so that m₁²m₂/(m₁+m₂)² + m₁m₂²/(m₁+m₂)² becomes
    m₁m₂/(m₁+m₂) and l₁²m₁ + l₁²m₂ becomes l₁²(m₁+m₂).
    """
    expr = sp.expand(expr)
    if expr == 0:
        return expr
    groups: dict = {}
    for term in sp.Add.make_args(expr):
        coeff, shape = term.as_independent(*variables, t, as_Add=False)
        groups[shape] = groups.get(shape, 0) + coeff
    return sp.Add(*[_factor(c) * shape for shape, c in groups.items()])


def _factor(coeff: sp.Expr) -> sp.Expr:
    """The coefficient factored: its common content first (cheap), a full factor if none."""
    if not coeff.is_Add:
        return coeff
    common = sp.factor_terms(coeff)
    return common if not common.is_Add else sp.factor(coeff)


def is_zero(expr: sp.Expr, values: Callable[[sp.Expr], Iterable[complex]] | None = None) -> bool:
    """Is ``expr`` zero? The library's one test: symbolic, and numeric only when asked.

    Zero when it is 0 after the cheap rules of :func:`tidy`, or after ``sympy.simplify``
    for an expression of fewer than :data:`SIMPLIFY_UP_TO` operations. ``values``, when
    given, evaluates an expression at a few generic points (numbers for every symbol and
    function in it): an expression not yet known to vanish is then declared zero when every
    value is below 1e-9 (for expressions too large to simplify).
    """
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    if expr.is_zero is False:  # the assumptions already know (a positive mass, m a², …)
        return False
    reduced = tidy(expr)
    if reduced == 0:
        return True
    if sp.count_ops(reduced) < SIMPLIFY_UP_TO and sp.simplify(reduced) == 0:
        return True
    if values is None:
        return False
    try:
        return all(abs(v) < 1e-9 for v in values(reduced))
    except (TypeError, ValueError):
        return False
