"""JavaScript from the equations of motion: the generated module of a live view  (website).

The website cannot run Python, so a live view carries its equations as JavaScript generated
from the same M(q, t) q̈ = F(q, q̇, t) that :mod:`lagrange_lib.numerics` compiles for
``solve_ivp``. Both writers share numerics' four steps (``check_symbols``,
``canonical_symbols``, ``model_functions``, ``common_subexpressions``); only the last
printing differs, here sympy's JavaScript printer. So a live view and ``System.simulate``
integrate the same expressions, solved symbolically for up to
:data:`~lagrange_lib.numerics.SOLVE_SYMBOLICALLY_UP_TO` coordinates and, beyond, as M and F
for the runtime's linear solve.

The generated source is one JavaScript function expression, a factory of the parameters::

    function (lib, _p0, _p1, …) {
      "use strict";
      function rhs(t, y, out) { … }       // out = [q̇, q̈] (+ dh/dt when forces do work)
      function energy(t, y) { … }         // h
      function scale(t, y, out) { … }     // [T, U], for the drift's characteristic energy
      function points(t, q, out) { … }    // the drawn points, two numbers each
      return {rhs, energy, scale, points, constants: [sizes…, masses…], …};
    }

A slider calls the factory again with new numbers: nothing is generated or parsed in the
browser, and the page evaluates no text (the source is the body of a ``<script>`` element).
``lib`` is the runtime's small linear algebra (``lib.solve(M, F, n, out, offset)``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import sympy as sp
from sympy.printing.codeprinter import PrintMethodNotImplementedError
from sympy.printing.jscode import JavascriptCodePrinter

from .errors import ParameterError
from .numerics import (
    FunctionSpec,
    ModelSpec,
    canonical_symbols,
    check_symbols,
    common_subexpressions,
    model_functions,
)

__all__ = ["JavaScriptModel", "generate_javascript", "JavaScriptPrinter"]


class JavaScriptPrinter(JavascriptCodePrinter):
    """sympy's JavaScript printer, strict, with small integer powers written as products."""

    def __init__(self):
        super().__init__({"strict": True})

    def _print_Pow(self, expr):
        base, exp = expr.as_base_exp()
        if exp.is_Integer and 1 < abs(int(exp)) <= 3:
            inner = "(" + self._print(base) + ")"
            product = "*".join([inner] * abs(int(exp)))
            return product if exp > 0 else f"1/({product})"
        return super()._print_Pow(expr)

    def _print_ImaginaryUnit(self, expr):
        raise PrintMethodNotImplementedError("the imaginary unit I")

    def _print_ComplexInfinity(self, expr):
        raise PrintMethodNotImplementedError("an infinity (zoo)")


@dataclass(frozen=True)
class JavaScriptModel:
    """A generated JavaScript module and what the runtime needs to know about it.

    ``source``: the factory (see the module); ``n``: the coordinates; ``names``: their
    names; ``parameters``: the parameters' names, in the factory's order; ``has_work``: the
    rhs carries dh/dt as a last component (forces that work, an L depending on t);
    ``solved``: q̈ solved symbolically (else M, F and a linear solve); ``points``: the
    number of drawn points; ``sizes`` and ``masses``: how many constants the factory
    returns of each; ``constraints``: the number of constraint residuals.
    """

    source: str
    n: int
    names: tuple[str, ...]
    parameters: tuple[str, ...]
    has_work: bool
    solved: bool
    points: int
    sizes: int
    masses: int
    constraints: int

    def describe(self) -> dict:
        """The facts the runtime reads, as plain data."""
        return {
            "n": self.n,
            "names": list(self.names),
            "parameters": list(self.parameters),
            "hasWork": self.has_work,
            "solved": self.solved,
            "points": self.points,
            "sizes": self.sizes,
            "masses": self.masses,
            "constraints": self.constraints,
        }


def _unpack(names, array: str, start: int = 0) -> str:
    pairs = ", ".join(f"{name} = {array}[{start + i}]" for i, name in enumerate(names))
    return f"const {pairs};" if pairs else ""


def _body(assignments, lines) -> list[str]:
    return [f"const {s} = {e};" for s, e in assignments] + lines


def _function(fn: FunctionSpec, n: int, canon, printer, power=None) -> list[str]:
    """The lines of one generated function."""
    reads = "y" if fn.reads == "state" else "q"
    head = [_unpack(canon.q, reads)]
    if fn.reads == "state":
        head.append(_unpack(canon.v, "y", n))
    head = [h for h in head if h]
    expressions = list(fn.expressions) + ([power] if power is not None else [])
    assignments, results = common_subexpressions(expressions, printer)
    tail = results[len(fn.expressions) :]
    results = results[: len(fn.expressions)]
    if fn.kind == "solved":
        lines = [f"out[{i}] = {v};" for i, v in enumerate(canon.v)]
        lines += [f"out[{n + i}] = {r};" for i, r in enumerate(results)]
        lines += [f"out[{2 * n}] = {r};" for r in tail]
        return [f"function {fn.name}(t, y, out) {{", *head, *_body(assignments, lines), "}"]
    if fn.kind == "linear":
        # M and F are filled in arrays made once, beside the function (no allocation per call).
        lines = [f"out[{i}] = {v};" for i, v in enumerate(canon.v)]
        lines += [f"_M[{i}] = {r};" for i, r in enumerate(results[: n * n])]
        lines += [f"_F[{i}] = {r};" for i, r in enumerate(results[n * n :])]
        lines.append(f"lib.solve(_M, _F, {n}, out, {n});")
        lines += [f"out[{2 * n}] = {r};" for r in tail]
        return [
            f"const _M = new Float64Array({n * n}), _F = new Float64Array({n});",
            f"function {fn.name}(t, y, out) {{",
            *head,
            *_body(assignments, lines),
            "}",
        ]
    if len(results) == 1 and fn.name in ("energy", "power"):
        return [
            f"function {fn.name}(t, y) {{",
            *head,
            *_body(assignments, [f"return {results[0]};"]),
            "}",
        ]
    lines = [f"out[{i}] = {r};" for i, r in enumerate(results)]
    return [f"function {fn.name}(t, {reads}, out) {{", *head, *_body(assignments, lines), "}"]


def generate_javascript(
    spec: ModelSpec,
    points: Sequence[sp.MatrixBase] = (),
    sizes: Sequence = (),
    masses: Sequence = (),
) -> JavaScriptModel:
    """The JavaScript module of a model: its rhs, h, (T, U), dh/dt, the drawn points.

    Parameters
    ----------
    spec : ModelSpec
        The equations of motion on plain symbols (``System.model_spec``).
    points : sequence of 2-vectors
        The points a live view draws, in the plane of the drawing, as expressions of the
        plain coordinates, t and the parameters.
    sizes, masses : sequences of expressions
        Constants of the parameters: radii of drawn circles, the particles' masses.

    Raises
    ------
    lagrange_lib.errors.ParameterError
        For an expression JavaScript cannot compute (an undefined function, a symbol that
        is neither coordinate nor parameter, a function without a JavaScript counterpart,
        a complex number), naming it and the fix.
    """
    points = tuple(sp.Matrix(p) for p in points)
    if any(p.shape != (2, 1) for p in points):
        raise ParameterError("a live view draws points of the plane: give 2-component vectors.")
    observables = (spec.energy, spec.power, spec.kinetic, spec.potential)
    every = [*spec.M, *spec.F, *(spec.solved if spec.solved is not None else ())]
    every += [e for e in observables if e is not None] + list(spec.constraints or ())
    check_symbols(every, set(spec.q) | set(spec.qdot) | set(spec.parameters))
    check_symbols(
        [c for p in points for c in p] + [*sizes, *masses], set(spec.q) | set(spec.parameters)
    )
    canon = canonical_symbols(spec.q, spec.qdot, spec.parameters)
    printer = JavaScriptPrinter()
    n = spec.n
    power = canon(spec.power) if spec.power is not None else None
    lines: list[str] = []
    names: list[str] = []
    try:
        for fn in model_functions(spec):
            if fn.name == "power":
                continue  # integrated with the rhs, as its last component
            lines += _function(fn, n, canon, printer, power if fn.name == "rhs" else None)
            names.append(fn.name)
        if points:
            flat = tuple(canon(c) for p in points for c in p)
            lines += _function(
                FunctionSpec("points", "configuration", "values", flat), n, canon, printer
            )
            names.append("points")
        printed = [printer.doprint(canon(sp.sympify(c))) for c in (*sizes, *masses)]
    except PrintMethodNotImplementedError as error:
        what = str(error).split(":", 1)[-1].split("\n", 1)[0].strip()
        raise ParameterError(
            f"JavaScript has no counterpart of {what}; write the system with elementary "
            "functions (powers, roots, exp, log, trigonometric and hyperbolic functions)."
        ) from None
    params = ", ".join(["lib", *map(str, canon.p)])
    exported = ", ".join(f"{k}: {k}" for k in names)
    source = "\n".join(
        [
            f"function ({params}) {{",
            '"use strict";',
            *lines,
            f"return {{{exported}, constants: [{', '.join(printed)}]}};",
            "}",
        ]
    )
    return JavaScriptModel(
        source=source,
        n=n,
        names=tuple(spec.names),
        parameters=tuple(str(p) for p in spec.parameters),
        has_work=spec.power is not None,
        solved=spec.solved is not None,
        points=len(points),
        sizes=len(sizes),
        masses=len(masses),
        constraints=len(spec.constraints or ()),
    )
