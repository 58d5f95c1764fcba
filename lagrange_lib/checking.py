"""Self-check of a student's answer against what the library derives.

A student writes an answer as a sympy expression — a Lagrangian, a Lagrange equation, an
acceleration — in the system's own coordinates (functions of ``t``) and parameters, and
asks whether it is right. Nothing is parsed from text: strings are refused, so no answer
is ever evaluated as code.

The verdict is one of

* ``right``: the same expression as the library's, after expansion;
* ``equivalent``: different in form but the same physics — an equation multiplied through
  or rearranged (``Eq(lhs, rhs)``), a Lagrangian changed by a constant factor, an added
  constant or a total time derivative (it gives the same equations of motion);
* ``wrong``: with the place where it goes wrong — which terms (grouped by their
  accelerations, velocities and the rest) differ from the correct ones.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from ._simplify import is_zero
from .coordinates import as_expression, t
from .equations import lagrange_equations
from .errors import LagrangeError, LagrangeTypeError

__all__ = ["Verdict", "check_lagrangian", "check_equation", "check_acceleration"]


@dataclass
class Verdict:
    """The outcome of a check: ``status`` is "right", "equivalent" or "wrong"."""

    status: str
    message: str
    details: dict = field(default_factory=dict)

    def __bool__(self) -> bool:
        return self.status in ("right", "equivalent")

    def __str__(self) -> str:
        return f"{self.status}: {self.message}"

    def _repr_markdown_(self) -> str:
        mark = {"right": "✔", "equivalent": "✔", "wrong": "✘"}[self.status]
        return f"**{mark} {self.status}** — {self.message}"


def _answer(answer, what: str):
    if isinstance(answer, str):
        raise LagrangeTypeError(
            f"{what} is the string {answer!r}; write it with sympy, using the system's "
            "coordinates and parameters (e.g. m*l**2*phi.diff(t)**2/2 + m*g*l*sp.cos(phi))."
        )
    if isinstance(answer, sp.Equality):
        return answer.lhs - answer.rhs
    return as_expression(answer, what)


def _check_symbols(expr, system, what: str):
    known = set(system.parameters) | {t}
    stray = expr.free_symbols - known
    if stray:
        names = ", ".join(sorted(map(str, stray)))
        same_name = [s for s in stray if str(s) in {str(p) for p in system.parameters}]
        hint = (
            " (a symbol of the same name but other assumptions: take the system's own, "
            "e.g. {p.name: p for p in system.parameters})"
            if same_name
            else ""
        )
        raise LagrangeError(
            f"{what} uses {names}, which the system does not know{hint}; its parameters are "
            f"{', '.join(map(str, system.parameters)) or 'none'}."
        )
    funcs = {f for f in expr.atoms(sp.core.function.AppliedUndef) if f not in system.coordinates}
    allowed = set(system.potential.atoms(sp.core.function.AppliedUndef))
    stray_f = funcs - allowed
    if stray_f:
        raise LagrangeError(
            f"{what} uses {', '.join(sorted(map(str, stray_f)))}, which is not a coordinate of "
            f"the system ({', '.join(map(str, system.coordinates))})."
        )


def _random_values(system, expr, rng):
    """Numbers for every symbol, coordinate and derivative in expr (a generic point).

    The derivatives come as (derivative, number) pairs, highest order first, to be substituted
    in that order: a q⃛ in an answer gets its own number, instead of becoming the derivative
    of the number that replaced q̈ (which is 0).
    """
    derivatives = {}
    for c in system.coordinates:
        derivatives[c.diff(t, 2)] = rng.uniform(-1.5, 1.5)
        derivatives[c.diff(t)] = rng.uniform(-1.5, 1.5)
    higher = [
        d
        for d in sp.sympify(expr).atoms(sp.Derivative)
        if d.expr in system.coordinates and d.derivative_count > 2
    ]
    for d in sorted(higher, key=sp.default_sort_key):
        derivatives[d] = rng.uniform(-1.5, 1.5)
    subs = sorted(derivatives.items(), key=lambda item: -item[0].derivative_count)
    point = {c: rng.uniform(0.3, 1.2) for c in system.coordinates}
    params = {p: rng.uniform(0.6, 1.8) for p in system.parameters}
    return subs, point, params | {t: rng.uniform(0.1, 1.0)}


def _numeric(expr, system, rng):
    """expr at a generic point: unevaluated derivatives worked out first (chain rule)."""
    expr = sp.sympify(expr).doit()
    subs, point, params = _random_values(system, expr, rng)
    value = expr.subs(subs).subs(point).subs(params)
    return complex(sp.N(value))


def _is_zero(expr, system) -> bool:
    """The library's zero test, with a numeric fallback at generic states of the system."""
    expr = sp.expand(expr)
    if expr.atoms(sp.core.function.AppliedUndef) - set(system.coordinates):
        return is_zero(expr)  # an undefined potential: only a symbolic zero counts
    rng = np.random.default_rng(11)
    return is_zero(expr, lambda e: [_numeric(e, system, rng) for _ in range(4)])


def _ratio(a, b, system):
    """A constant c with a = c b, or None."""
    if _is_zero(b, system):
        return None
    c = sp.simplify(sp.cancel(a / b))
    if c.free_symbols - set(system.parameters) or c.has(*system.coordinates) or c == 0:
        return None
    return c if _is_zero(a - c * b, system) else None


def _terms(expr, system) -> dict:
    """expr grouped by its accelerations, velocity monomials and the rest (readable labels)."""
    expr = sp.expand(expr)
    acc = [c.diff(t, 2) for c in system.coordinates]
    vel = [c.diff(t) for c in system.coordinates]
    groups: dict = {}
    for term in sp.Add.make_args(expr):
        tag = []
        for a in acc:
            if term.has(a):
                tag.append(f"{a.args[0].func}_ddot")
        for v in vel:
            power = sp.degree(term, v) if term.has(v) else 0
            if power:
                exponent = {1: "", 2: "²"}.get(power, f"^{power}")
                tag.append(f"{v.args[0].func}_dot{exponent}")
        label = " ".join(tag) if tag else "remaining"
        groups[label] = groups.get(label, 0) + term
    return groups


def _where(answer, correct, system) -> tuple[str, dict]:
    ours, theirs = _terms(correct, system), _terms(answer, system)
    differing = {}
    for label in sorted(set(ours) | set(theirs)):
        diff = sp.factor_terms(sp.expand(theirs.get(label, 0) - ours.get(label, 0)))
        if diff != 0 and not _is_zero(diff, system):
            differing[label] = diff
    if not differing:
        return "the terms agree one by one but not in total (check signs and factors).", {}
    # Say where, not what: the differences themselves would give the answer away. They
    # stay in the verdict's details for an instructor.
    labels = list(differing)
    where = ", ".join(f"the {label} terms" for label in labels)
    return f"look again at {where}: they differ from the correct ones.", differing


def check_equation(answer, system, coordinate) -> Verdict:
    """Is ``answer`` the Lagrange equation of ``coordinate``?  (§2-3, §2-5)

    ``answer`` is an expression equal to zero on the motion, or an ``Eq``. It is *right*
    if it equals the residual d/dt ∂L/∂q̇ − ∂L/∂q − Φ, *equivalent* if it is that residual
    times a non-zero constant (e.g. the equation divided by m, or rearranged as an Eq).
    """
    if coordinate not in system.coordinates:
        names = ", ".join(map(str, system.coordinates))
        raise LagrangeError(f"{coordinate} is not a coordinate of the system ({names}).")
    expr = _answer(answer, "the equation")
    _check_symbols(expr, system, "the equation")
    correct = system.equations[system.coordinates.index(coordinate)]
    if _is_zero(expr - correct, system):
        return Verdict("right", f"this is Lagrange's equation for {coordinate}.")
    c = _ratio(expr, correct, system)
    if c is not None:
        return Verdict(
            "equivalent",
            f"the same equation, multiplied by {c} (or rearranged).",
            {"factor": c},
        )
    where, details = _where(expr, correct, system)
    return Verdict("wrong", where, {"expected": correct, "differences": details})


def check_acceleration(answer, system, coordinate) -> Verdict:
    """Is ``answer`` the acceleration q̈ of ``coordinate`` (solved from all the equations)?"""
    if coordinate not in system.coordinates:
        names = ", ".join(map(str, system.coordinates))
        raise LagrangeError(f"{coordinate} is not a coordinate of the system ({names}).")
    expr = _answer(answer, "the acceleration")
    if isinstance(answer, sp.Equality):
        raise LagrangeError("give the acceleration itself (the right-hand side), not an Eq.")
    _check_symbols(expr, system, "the acceleration")
    if expr.has(*[c.diff(t, 2) for c in system.coordinates]):
        raise LagrangeError("an acceleration may not contain accelerations; solve for it first.")
    correct = system.accelerations[coordinate.diff(t, 2)]
    if _is_zero(expr - correct, system):
        if sp.expand(expr - correct) == 0:
            return Verdict("right", f"this is the acceleration of {coordinate}.")
        return Verdict("equivalent", "the same acceleration, written differently.")
    rng = np.random.default_rng(5)
    try:
        subs, point, params = _random_values(system, expr, rng)
        mine = complex(sp.N(expr.subs(subs).subs(point).subs(params)))
        ours = complex(sp.N(correct.subs(subs).subs(point).subs(params)))
        where = (
            f"at a sample state yours gives {mine.real:.4g}, the correct value is {ours.real:.4g}."
        )
    except (TypeError, ValueError):
        where = "it differs from the correct acceleration."
    return Verdict("wrong", where, {"expected": correct})


def check_lagrangian(answer, system) -> Verdict:
    """Is ``answer`` the system's Lagrangian L = E_c − U?  (§2-5)

    *Right* if it equals E_c − U; *equivalent* if it gives the same equations of motion
    (a constant factor, an added constant or total time derivative); otherwise *wrong*,
    with the terms — kinetic (velocity) or potential — that differ.
    """
    expr = _answer(answer, "the Lagrangian")
    if isinstance(answer, sp.Equality):
        raise LagrangeError("give the Lagrangian itself, not an Eq.")
    _check_symbols(expr, system, "the Lagrangian")
    correct = system.lagrangian
    if _is_zero(expr - correct, system):
        return Verdict("right", "this is L = E_c − U.")
    # Same equations of motion (up to one common constant factor)?
    theirs = lagrange_equations(expr, system.coordinates, system.generalized_forces)
    ours = lagrange_equations(correct, system.coordinates, system.generalized_forces)
    factors = [_ratio(a, b, system) for a, b in zip(theirs, ours, strict=True)]
    if all(f is not None for f in factors) and len({sp.simplify(f) for f in factors}) == 1:
        c = factors[0]
        if c == 1:
            return Verdict(
                "equivalent",
                "not E_c − U, but it differs by a constant or a total time derivative, so it "
                "gives the same equations of motion.",
            )
        return Verdict("equivalent", f"{c} times a valid Lagrangian: the same equations of motion.")
    where, details = _where(expr, correct, system)
    return Verdict("wrong", where, {"expected": correct, "differences": details})
