"""Generalized coordinates and the standard transformation relations  (§2-1, §2-6).

The ground floor of the library. A generalized coordinate q_α is a sympy function
of the time symbol ``t``; a transformation relation is a position vector
r(q, t) written in Cartesian components.

>>> from lagrange_lib import t, coordinates, polar
>>> r, phi = coordinates("r phi")
>>> polar(r, phi)
Matrix([
[r(t)*cos(phi(t))],
[r(t)*sin(phi(t))]])
"""

from __future__ import annotations

import re
from collections.abc import Iterable

import sympy as sp

from .errors import CoordinateError, LagrangeError, LagrangeTypeError, PositionError

#: The time symbol every coordinate depends on.
t = sp.Symbol("t", real=True)

__all__ = [
    "t",
    "coordinates",
    "check_coordinates",
    "dotted",
    "lines",
    "Lines",
    "tex_name",
    "total_time_derivative",
    "cross_z",
    "cartesian",
    "polar",
    "cylindrical",
    "spherical",
]


def as_sequence(obj, what: str) -> list:
    """obj as a list, or a LagrangeTypeError naming ``what`` (strings are not sequences here)."""
    if isinstance(obj, str | bytes) or obj is None:
        raise LagrangeTypeError(f"{what} must be a list, got {obj!r}.")
    if isinstance(obj, sp.MatrixBase):
        return list(obj)
    if isinstance(obj, sp.Basic) and not isinstance(obj, sp.Tuple):
        raise LagrangeTypeError(f"{what} must be a list, got the expression {obj}.")
    try:
        return list(obj)
    except TypeError:
        raise LagrangeTypeError(
            f"{what} must be a list, got {type(obj).__name__} {obj!r}."
        ) from None


def as_expression(obj, what: str) -> sp.Expr:
    """obj as a scalar sympy expression, or a library error naming ``what``.

    Strings are refused (the library never parses text), and so are None, booleans,
    relations, containers and undefined values (nan, zoo).
    """
    if isinstance(obj, str | bytes):
        raise LagrangeTypeError(f"{what} is the string {obj!r}; pass a sympy expression.")
    if obj is None or isinstance(obj, bool):
        raise LagrangeTypeError(f"{what} must be a sympy expression or a number, got {obj!r}.")
    if isinstance(obj, list | tuple | dict | set | sp.MatrixBase):
        raise LagrangeTypeError(f"{what} must be a scalar expression, got {type(obj).__name__}.")
    try:
        expr = sp.sympify(obj, strict=True)
    except Exception:  # sympify raises many kinds
        raise LagrangeTypeError(f"{what} {obj!r} is not a sympy expression or number.") from None
    if not isinstance(expr, sp.Expr):
        raise LagrangeTypeError(
            f"{what} must be a scalar expression, got {expr} ({type(expr).__name__})."
        )
    if expr.has(sp.nan, sp.zoo):
        raise LagrangeError(f"{what} {expr} is undefined (contains nan or zoo).")
    return expr


def coordinates(names: str | Iterable[str]) -> tuple[sp.Function, ...]:
    """Generalized coordinates q_α(t) named by ``names``  (§2-1).

    ``names`` is a space- or comma-separated string (``"q1 q2"``) or an iterable of
    names. The result is always a tuple, also for a single name, so that
    ``(phi,) = coordinates("phi")`` reads the same as the two-coordinate case.
    Coordinates are real functions of :data:`t`.
    """
    if isinstance(names, str):
        split = names.replace(",", " ").split()
    else:
        split = as_sequence(names, "coordinate names")
    if not split:
        raise CoordinateError("coordinates() needs at least one name, e.g. coordinates('q1 q2').")
    for name in split:
        if not isinstance(name, str) or not name.isidentifier():
            raise CoordinateError(
                f"coordinate name {name!r} is not a valid identifier; "
                "use names such as 'phi' or 'q1'."
            )
    if len(set(split)) != len(split):
        repeated = sorted({n for n in split if split.count(n) > 1})
        raise CoordinateError(f"coordinate names repeat: {', '.join(repeated)}; give each once.")
    return tuple(sp.Function(name, real=True)(t) for name in split)


def _check_coordinate(q) -> None:
    """One coordinate: an undefined function of t alone, or an error saying how to make one."""
    if not isinstance(q, sp.Basic):
        raise LagrangeTypeError(
            f"coordinate {q!r} is a {type(q).__name__}, not a sympy function of t; "
            "make coordinates with coordinates('q1 q2')."
        )
    if isinstance(q, sp.core.function.AppliedUndef) and q.args == (t,):
        return
    if isinstance(q, sp.core.function.AppliedUndef):
        hint = f"write it as {q.func}(t), e.g. with coordinates('{q.func}')"
    elif isinstance(q, sp.Symbol):
        hint = f"make it with coordinates('{q}')"
    else:
        hint = "make coordinates with coordinates('q1 q2')"
    raise CoordinateError(f"coordinate {q} is not a function of t alone; {hint}.")


def check_coordinates(coords) -> tuple:
    """Validate a sequence of generalized coordinates and return it as a tuple.

    Each must be an undefined function of :data:`t` alone (as made by
    :func:`coordinates`), and none may repeat.
    """
    if isinstance(coords, sp.Basic) and not isinstance(coords, sp.Tuple):
        coords = (coords,)
    if isinstance(coords, str):
        raise LagrangeTypeError(
            f"coordinates must be sympy functions of t, not the string {coords!r}; "
            f"make them with coordinates({coords!r})."
        )
    coords = tuple(as_sequence(coords, "coordinates"))
    if not coords:
        raise CoordinateError("a system needs at least one generalized coordinate.")
    for q in coords:
        _check_coordinate(q)
    seen = set()
    for q in coords:
        if q in seen:
            raise CoordinateError(f"coordinate {q} appears twice; list each coordinate once.")
        seen.add(q)
    return coords


def as_position(position, *, what: str = "position") -> sp.Matrix:
    """A position (or force) vector as a column Matrix of 2 or 3 scalar expressions."""
    if isinstance(position, str | bytes) or position is None:
        raise LagrangeTypeError(
            f"{what} must be a sympy Matrix of Cartesian components, got {position!r}."
        )
    if isinstance(position, sp.MatrixBase):
        if 1 not in position.shape:
            raise PositionError(
                f"{what} must be a column of 2 or 3 components, got shape {position.shape}."
            )
        entries = list(position)
    else:
        entries = as_sequence(position, what)
    if len(entries) not in (2, 3):
        raise PositionError(f"{what} must have 2 or 3 Cartesian components, got {len(entries)}.")
    components = [as_expression(c, f"{what}: component {k}") for k, c in enumerate(entries)]
    return sp.Matrix(components)


def as_force(force, dimension: int, *, what: str = "force") -> sp.Matrix:
    """A Cartesian force vector of ``dimension`` components; the number 0 stands for none."""
    if not isinstance(force, bool) and isinstance(force, int | float | sp.Expr) and force == 0:
        return sp.zeros(dimension, 1)
    vector = as_position(force, what=what)
    if vector.shape[0] != dimension:
        raise PositionError(
            f"{what} has {vector.shape[0]} components; the positions have {dimension}."
        )
    return vector


def dotted(expr):
    r"""expr as the text writes it: q for q(t), q̇ for dq/dt and q̈ for d²q/dt².

    For display only (the symbols it puts in are new ones, named with LaTeX dots).

    >>> from lagrange_lib import coordinates, t
    >>> (phi,) = coordinates("phi")
    >>> import sympy as sp
    >>> print(sp.latex(dotted(phi.diff(t) ** 2 + phi.diff(t, 2))))
    \ddot{\varphi} + \dot{\varphi}^{2}
    """
    expr = sp.sympify(expr)
    functions = {f for f in expr.atoms(sp.core.function.AppliedUndef) if f.args == (t,)}
    replace = {}
    for f in functions:
        name = tex_name(str(f.func))
        replace[f.diff(t, 2)] = sp.Symbol(rf"\ddot{{{name}}}", real=True)
        replace[f.diff(t)] = sp.Symbol(rf"\dot{{{name}}}", real=True)
    out = expr.xreplace({k: v for k, v in replace.items() if expr.has(k)})
    return out.xreplace({f: sp.Symbol(tex_name(str(f.func)), real=True) for f in functions})


def total_time_derivative(expr, q, qdot, qddot):
    r"""d f/dt = Σ_α (∂f/∂q_α q̇_α + ∂f/∂q̇_α q̈_α) + ∂f/∂t: the chain rule on plain symbols.

    For an expression f(q, q̇, t) written with plain symbols standing for the coordinates,
    their velocities and their accelerations: the derivative along a motion, with nothing
    evaluated as a function of t (sympy's ``diff(t)`` does this by itself for coordinates
    that are functions of t).

    Parameters
    ----------
    expr : sympy expression or Matrix
        f(q, q̇, t).
    q, qdot, qddot : sequence of sympy.Symbol
        The symbols standing for q_α, q̇_α and q̈_α, in the same order and of one length.

    Returns
    -------
    sympy expression or Matrix
        df/dt, in the same symbols.

    Raises
    ------
    lagrange_lib.errors.LagrangeError
        If the three sequences differ in length.
    lagrange_lib.errors.LagrangeTypeError
        If one of them is not a sequence.

    Examples
    --------
    >>> import sympy as sp
    >>> q, v, a = sp.symbols("q v a")
    >>> total_time_derivative(v**2 / 2 + t * q, [q], [v], [a])
    a*v + q + t*v
    """
    q, qdot, qddot = (
        as_sequence(seq, name) for seq, name in ((q, "q"), (qdot, "qdot"), (qddot, "qddot"))
    )
    if not len(q) == len(qdot) == len(qddot):
        raise LagrangeError(
            f"give one velocity and one acceleration per coordinate: q has {len(q)} symbols, "
            f"qdot {len(qdot)} and qddot {len(qddot)}."
        )
    total = sp.diff(expr, t)
    for a, v, acc in zip(q, qdot, qddot, strict=True):
        total += sp.diff(expr, a) * v + sp.diff(expr, v) * acc
    return total


def cross_z(a, b):
    """(a × b)_z = a_x b_y − a_y b_x: the z component of the cross product of two plane vectors.

    The torque of a force b applied at a, or the angular momentum of a momentum b at a,
    about the origin of the plane.

    Parameters
    ----------
    a, b : sequence of two sympy expressions or numbers
        Plane vectors (x, y), such as a 2 x 1 Matrix.

    Returns
    -------
    sympy expression or number

    Raises
    ------
    lagrange_lib.errors.PositionError
        If a vector does not have two components.

    Examples
    --------
    >>> import sympy as sp
    >>> x, y, Fx, Fy = sp.symbols("x y F_x F_y")
    >>> cross_z([x, y], [Fx, Fy])
    -F_x*y + F_y*x
    """
    vectors = [as_sequence(v, name) for v, name in ((a, "a"), (b, "b"))]
    for v, name in zip(vectors, "ab", strict=True):
        if len(v) != 2:
            raise PositionError(
                f"cross_z takes plane vectors: {name} has {len(v)} components, not 2."
            )
    (ax, ay), (bx, by) = vectors
    return ax * by - ay * bx


def tex_name(name: str) -> str:
    r"""LaTeX for a coordinate name, as sympy writes it: 'phi1' → '\varphi_{1}', 'x' → 'x'.

    The book writes the angle φ as ``\varphi`` throughout; sympy's ``\phi`` is the other glyph.

    >>> tex_name("phi1"), tex_name("theta"), tex_name("x")
    ('\\varphi_{1}', '\\theta', 'x')
    """
    return re.sub(r"\\phi(?![a-zA-Z])", r"\\varphi", sp.latex(sp.Symbol(name)))


def cartesian(x, y, z=None) -> sp.Matrix:
    """r = x i + y j (+ z k): the identity map, g_ij = δ_ij  (§2-6)."""
    return sp.Matrix([x, y] if z is None else [x, y, z])


def polar(r, phi) -> sp.Matrix:
    """r = (r cos φ, r sin φ): plane polar coordinates, ds² = dr² + r² dφ²."""
    return sp.Matrix([r * sp.cos(phi), r * sp.sin(phi)])


def cylindrical(rho, phi, z) -> sp.Matrix:
    """r = (ρ cos φ, ρ sin φ, z): ds² = dρ² + ρ² dφ² + dz²  (§2-6)."""
    return sp.Matrix([rho * sp.cos(phi), rho * sp.sin(phi), z])


def spherical(r, theta, phi) -> sp.Matrix:
    """r = r e_r with e_r = (sin θ cos φ, sin θ sin φ, cos θ)  (§2-6).

    ds² = dr² + r² dθ² + r² sin²θ dφ².
    """
    return sp.Matrix(
        [
            r * sp.sin(theta) * sp.cos(phi),
            r * sp.sin(theta) * sp.sin(phi),
            r * sp.cos(theta),
        ]
    )


#: How wide a displayed line may be, in characters of sympy's pretty printer (about 10 CSS px
#: each in MathJax's output): a line of this width fits the book's text column on a desktop.
LINE_WIDTH = 52


def _width(expr) -> int:
    """The width of an expression as sympy's 2-D pretty printer lays it out, in characters."""
    return max((len(row) for row in sp.pretty(expr, use_unicode=True).splitlines()), default=0)


def _broken(expr, width: int) -> list[str]:
    r"""LaTeX for expr in pieces of at most ``width``: a long sum is cut between its terms.

    A sum is cut into runs of terms; a product with one long sum as a factor keeps the other
    factors in front and cuts the sum inside ``\bigl( … \bigr)`` (which, unlike ``\left(``,
    may open on one line and close on another). Anything else stays whole.
    """
    expr = sp.sympify(expr)
    if _width(expr) <= width:
        return [sp.latex(expr)]
    if isinstance(expr, sp.Mul):
        sums = [f for f in expr.args if isinstance(f, sp.Add)]
        if sums:
            inner = max(sums, key=_width)
            rest = sp.Mul(*[f for f in expr.args if f is not inner])
            front = "" if rest == 1 else ("-" if rest == -1 else sp.latex(rest) + r"\,")
            pieces = _broken(inner, width - _width(rest))
            pieces[0] = front + r"\bigl(" + pieces[0]
            pieces[-1] += r"\bigr)"
            return pieces
    if not isinstance(expr, sp.Add):
        return [sp.latex(expr)]
    runs: list[list] = [[]]
    used = 0
    for term in sp.Add.make_args(expr):  # in sympy's printing order
        size = _width(term) + 3
        if runs[-1] and used + size > width:
            runs.append([])
            used = 0
        runs[-1].append(term)
        used += size
    out = []
    for i, run in enumerate(runs):
        text = sp.latex(sp.Add(*run, evaluate=False)) if len(run) > 1 else sp.latex(run[0])
        if i and not text.startswith("-"):
            text = "+ " + text
        out.append(text)
    return out


class Lines:
    r"""Equations shown one per line, each long one cut between its terms (see :func:`lines`)."""

    def __init__(self, rows: list, width: int):
        self.rows, self.width = rows, width

    def latex_rows(self) -> list[str]:
        """The rows of the ``aligned`` block, each ``lhs &= rhs`` or ``& expr``."""
        out = []
        for row in self.rows:
            if isinstance(row, sp.Equality):
                lhs, rhs = row.lhs, row.rhs
                if rhs == 0 and _width(lhs) > self.width:
                    pieces = _broken(lhs, self.width)
                    out.append("& " + pieces[0])
                    out += [r"&\quad " + p for p in pieces[1:]]
                    out[-1] += " = 0"
                    continue
                pieces = _broken(rhs, self.width - _width(lhs))
                out.append(sp.latex(lhs) + " &= " + pieces[0])
                out += [r"&\qquad " + p for p in pieces[1:]]
            else:
                pieces = _broken(row, self.width)
                out.append("& " + pieces[0])
                out += [r"&\quad " + p for p in pieces[1:]]
        return out

    def _repr_latex_(self) -> str:
        body = r" \\ ".join(self.latex_rows())
        return rf"$\displaystyle \begin{{aligned}} {body} \end{{aligned}}$"

    def __repr__(self) -> str:
        return "\n".join(sp.sstr(row) for row in self.rows)


def lines(*rows, width: int = LINE_WIDTH) -> Lines:
    r"""Show equations one per line, aligned at their ``=``, long ones cut between terms.

    ``rows`` are sympy equations or expressions, or lists, tuples and dicts of them (a dict
    ``{q: value}`` shows ``q = value``); each becomes a line of an ``aligned`` block, and a
    line wider than ``width`` characters (of sympy's pretty printer) is continued on the next.
    For display only: the page's text column holds what a tuple or a long sum would overflow.

    >>> import sympy as sp
    >>> x, y = sp.symbols("x y")
    >>> shown = lines(sp.Eq(x, 1), {y: 2})
    >>> print(shown.latex_rows())
    ['x &= 1', 'y &= 2']
    >>> for row in lines(sum(sp.symbols("a:6")), width=12).latex_rows():
    ...     print(row)
    & a_{0} + a_{1}
    &\quad + a_{2} + a_{3}
    &\quad + a_{4} + a_{5}
    """
    flat: list = []

    def add(row):
        if isinstance(row, dict):
            flat.extend(sp.Eq(k, v, evaluate=False) for k, v in row.items())
        elif isinstance(row, list | tuple):
            for item in row:
                add(item)
        else:
            flat.append(row if isinstance(row, sp.Basic) else sp.sympify(row))

    add(rows)
    return Lines(flat, width)
