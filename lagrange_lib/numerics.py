"""From equations to numbers: generated right-hand sides, integration, trajectories.

This module knows nothing of :class:`~lagrange_lib.system.System`: it takes the equations
of motion M(q, t) q̈ = F(q, q̇, t) as sympy matrices on plain symbols (a :class:`ModelSpec`)
and turns them into Python code for ``scipy.integrate.solve_ivp``:

    y = [q_1 … q_n, q̇_1 … q̇_n],   rhs(t, y) = [q̇, q̈],   q̈ = M⁻¹ F.

Code is generated once per set of equations, in four steps that the JavaScript generator
(``lagrange_lib.javascript``) shares:

1. ``check_symbols``: every symbol is a coordinate, a velocity, a parameter or t;
2. ``canonical_symbols``: q, q̇ and the parameters renamed ``_q0…``, ``_v0…``, ``_p0…``;
3. ``model_functions``: which functions are written, each a name, its arguments and
   the expressions it returns (the accelerations solved symbolically for up to
   :data:`SOLVE_SYMBOLICALLY_UP_TO` coordinates, beyond them M and F for a linear solve;
   the energy function h, its scale (T, U), the power dh/dt of the forces);
4. ``common_subexpressions``: the shared subexpressions and results of one function,
   printed by a sympy code printer; the Python writer below puts a signature and a return
   around them (as ``lambdify`` does), the JavaScript writer its own.

The parameters stay arguments of an outer factory, so new parameter values only re-bind
(:meth:`ModelCode.bind`). Each model has a scalar path (``math`` on floats, for one state)
and a vectorised path (``numpy`` on arrays, for an ensemble of states at once). The
generated source is registered with ``linecache``, so a traceback shows its lines.
"""

from __future__ import annotations

import itertools
import linecache
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from sympy.printing.codeprinter import CodePrinter
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from .coordinates import t
from .errors import (
    LagrangeError,
    LagrangeTypeError,
    ParameterError,
    SingularMassMatrixError,
    StateError,
)

__all__ = [
    "ModelSpec",
    "ModelCode",
    "BoundModel",
    "PointsCode",
    "BoundPoints",
    "Trajectory",
    "generate",
    "generate_points",
    "simulate",
    "simulate_ensemble",
    "crossing",
    "bind_parameters",
    "SOLVE_SYMBOLICALLY_UP_TO",
    "DEFAULT_METHOD",
    "DEFAULT_RTOL",
    "DEFAULT_ATOL",
]

#: Up to this many coordinates the accelerations are solved symbolically.
SOLVE_SYMBOLICALLY_UP_TO = 3

#: Defaults that keep the double pendulum's energy drift below 1e-9 over 20 s.
DEFAULT_METHOD = "DOP853"
DEFAULT_RTOL = 1e-11
DEFAULT_ATOL = 1e-11

_counter = itertools.count()


# --- what is generated -------------------------------------------------------------------


@dataclass(frozen=True)
class ModelSpec:
    """M q̈ = F on plain symbols, and the quantities evaluated along a motion.

    ``q``, ``qdot``: the plain symbols of the coordinates and velocities; ``parameters``:
    the symbols that stay arguments; ``names``: the coordinates' names. ``solved``: q̈
    already solved (used for up to :data:`SOLVE_SYMBOLICALLY_UP_TO` coordinates).
    ``energy``: h(q, q̇, t); ``kinetic`` and ``potential``: T and U, whose ranges along a
    motion set its characteristic energy; ``power``: dh/dt on a motion,
    Σ Φ_α q̇_α − ∂L/∂t (``None`` when it vanishes identically). ``constraints``: the
    residuals of the constraints kept with multipliers, f(q, t) or a q̇ + a_t, whose largest
    size along a motion is its constraint drift (``None`` without constraints).
    """

    M: sp.Matrix
    F: sp.Matrix
    q: tuple
    qdot: tuple
    parameters: tuple
    names: tuple[str, ...]
    solved: sp.Matrix | None = None
    energy: sp.Expr | None = None
    kinetic: sp.Expr | None = None
    potential: sp.Expr | None = None
    power: sp.Expr | None = None
    constraints: tuple | None = None

    @property
    def n(self) -> int:
        """The number of coordinates."""
        return len(self.q)


@dataclass(frozen=True)
class Canonical:
    """The generated code's own names: ``_q0…`` for q, ``_v0…`` for q̇, ``_p0…`` for parameters."""

    q: tuple
    v: tuple
    p: tuple
    rename: dict

    def __call__(self, expr):
        """expr in the generated code's names."""
        return sp.sympify(expr).xreplace(self.rename)


class FunctionSpec(NamedTuple):
    """One generated function: its name, what it reads, its kind and its expressions.

    ``reads``: "state" (t and y = [q, q̇]) or "configuration" (t and q). ``kind``:
    "solved" (returns [q̇, q̈] from the solved accelerations), "linear" (the n² entries of M
    then the n of F, for a linear solve) or "values" (returns the expressions as they are).
    """

    name: str
    reads: str
    kind: str
    expressions: tuple


def check_symbols(expressions: Sequence, allowed: set) -> None:
    """Refuse undefined functions and symbols that are not coordinates or parameters."""
    exprs = [sp.sympify(e) for e in expressions]
    undefined = set().union(*(e.atoms(sp.core.function.AppliedUndef) for e in exprs))
    if undefined:
        raise ParameterError(
            "cannot compute with the undefined function(s) "
            f"{', '.join(sorted(map(str, undefined)))}; give them explicitly "
            "(e.g. a potential U = k*r**2/2 instead of U(r))."
        )
    stray = set().union(*(e.free_symbols for e in exprs)) - allowed - {t}
    if stray:
        raise ParameterError(
            f"symbol(s) {', '.join(sorted(map(str, stray)))} are not coordinates or parameters; "
            "give each a value among the parameters, or make it a coordinate."
        )


def canonical_symbols(q: Sequence, qdot: Sequence, parameters: Sequence) -> Canonical:
    """The renaming of q, q̇ and the parameters to the generated code's names."""
    qs = tuple(sp.Symbol(f"_q{i}", real=True) for i in range(len(q)))
    vs = tuple(sp.Symbol(f"_v{i}", real=True) for i in range(len(qdot)))
    ps = tuple(sp.Symbol(f"_p{i}", real=True) for i in range(len(parameters)))
    rename = dict(zip(q, qs, strict=True)) | dict(zip(qdot, vs, strict=True))
    rename |= dict(zip(parameters, ps, strict=True))
    return Canonical(qs, vs, ps, rename)


def model_functions(spec: ModelSpec) -> list[FunctionSpec]:
    """The functions a model is made of, in canonical symbols (shared by every backend)."""
    canon = canonical_symbols(spec.q, spec.qdot, spec.parameters)
    out = []
    if spec.solved is not None:
        out.append(FunctionSpec("rhs", "state", "solved", tuple(map(canon, spec.solved))))
    else:
        out.append(FunctionSpec("rhs", "state", "linear", tuple(map(canon, [*spec.M, *spec.F]))))
    for name, expr in (("energy", spec.energy), ("power", spec.power)):
        if expr is not None:
            out.append(FunctionSpec(name, "state", "values", (canon(expr),)))
    if spec.kinetic is not None and spec.potential is not None:
        scale = (canon(spec.kinetic), canon(spec.potential))
        out.append(FunctionSpec("scale", "state", "values", scale))
    if spec.constraints:
        residuals = tuple(map(canon, spec.constraints))
        out.append(FunctionSpec("constraints", "state", "values", residuals))
    return out


def common_subexpressions(expressions: Sequence, printer: CodePrinter):
    """([(name, code)] of the shared subexpressions, [code] of the results), printed."""
    replacements, reduced = sp.cse(
        list(expressions), symbols=sp.numbered_symbols("_x"), optimizations="basic"
    )
    assignments = [(printer.doprint(s), printer.doprint(e)) for s, e in replacements]
    return assignments, [printer.doprint(e) for e in reduced]


# --- the Python writer ----------------------------------------------------------------------


def _python_printer() -> PythonCodePrinter:
    return PythonCodePrinter({"fully_qualified_modules": True})


def _numpy_printer() -> NumPyPrinter:
    return NumPyPrinter({"fully_qualified_modules": True})


def _unpack(names: Sequence, source: str) -> str:
    """`a, b, = source`: one line that unpacks a sequence into the generated names."""
    return f"{', '.join(map(str, names))}, = {source}"


def _python_function(fn: FunctionSpec, n: int, vectorised: bool, canon: Canonical) -> list[str]:
    """The lines of one generated Python function (inside the factory)."""
    printer = _numpy_printer() if vectorised else _python_printer()
    name = fn.name + ("_many" if vectorised else "")
    arg = "y" if fn.reads == "state" else "q"
    lines = [f"def {name}(t, {arg}):"]
    if n:
        lines.append(_unpack(canon.q, f"{arg}[:{n}]"))
    if fn.reads == "state" and n:
        lines.append(_unpack(canon.v, f"y[{n}:{2 * n}]"))
    assignments, results = common_subexpressions(fn.expressions, printer)
    lines += [f"{s} = {e}" for s, e in assignments]
    velocities = ", ".join(map(str, canon.v))
    if not vectorised:
        if fn.kind == "solved":
            lines.append(f"return [{velocities}, {', '.join(results)}]")
        elif fn.kind == "linear":
            rows = ", ".join("[" + ", ".join(results[i * n : (i + 1) * n]) + "]" for i in range(n))
            lines += [
                f"_M = numpy.array([{rows}])",
                f"_F = numpy.array([{', '.join(results[n * n :])}])",
                f"return [{velocities}, *numpy.linalg.solve(_M, _F).tolist()]",
            ]
        else:
            lines.append(f"return [{', '.join(results)}]")
        return lines
    # Vectorised: y (or q) has shape (2n, k) or (2n,), t a number or shape (k,).
    lines.append(f"_one = numpy.ones(numpy.shape({arg})[1:]) * numpy.ones(numpy.shape(t))")
    stacked = ", ".join(f"({r}) * _one" for r in results)
    if fn.kind == "solved":
        moving = ", ".join(f"{v} * _one" for v in canon.v)
        lines.append(f"return numpy.stack([{moving}, {stacked}])")
    elif fn.kind == "linear":
        m_entries = ", ".join(f"({r}) * _one" for r in results[: n * n])
        f_entries = ", ".join(f"({r}) * _one" for r in results[n * n :])
        lines += [
            f"_M = numpy.stack([{m_entries}], axis=-1).reshape(_one.shape + ({n}, {n}))",
            f"_F = numpy.stack([{f_entries}], axis=-1)",
            "_a = numpy.linalg.solve(_M, _F[..., None])[..., 0]",
            f"return numpy.concatenate([y[{n}:{2 * n}] * _one, numpy.moveaxis(_a, -1, 0)])",
        ]
    else:
        lines.append(f"return numpy.stack([{stacked}])")
    return lines


def _write_factory(functions: Sequence[tuple[FunctionSpec, bool]], n: int, canon: Canonical):
    """`def factory(_p0, …):` holding every function, returning them by name."""
    lines = [f"def factory({', '.join(map(str, canon.p))}):"]
    names = []
    for fn, vectorised in functions:
        body = _python_function(fn, n, vectorised, canon)
        lines.append("    " + body[0])
        lines += ["        " + line for line in body[1:]]
        names.append(fn.name + ("_many" if vectorised else ""))
    lines.append("    return {" + ", ".join(f"{k!r}: {k}" for k in names) + "}")
    return "\n".join(lines) + "\n"


def _compile_source(source: str, what: str) -> Callable:
    """exec the generated factory; its source is registered so tracebacks can show it."""
    filename = f"<lagrange_lib generated {what} {next(_counter)}>"
    linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)
    namespace: dict[str, Any] = {"math": math, "numpy": np}
    exec(compile(source, filename, "exec"), namespace)  # the source is generated from sympy
    return namespace["factory"]


# --- generated models -------------------------------------------------------------------------


@dataclass(frozen=True)
class ModelCode:
    """The generated code of one model, its parameters still symbolic (not bound).

    ``bind(values)`` gives a :class:`BoundModel` for numeric parameter values; ``source``
    is the generated Python (a factory of the parameters returning every function).
    """

    spec: ModelSpec = field(repr=False)
    source: str = field(repr=False)
    factory: Callable = field(repr=False)

    @property
    def n(self) -> int:
        """The number of coordinates."""
        return self.spec.n

    @property
    def coordinate_names(self) -> tuple[str, ...]:
        """The coordinates' names, in the order of the state."""
        return self.spec.names

    @property
    def parameters(self) -> tuple:
        """The parameter symbols, in the order ``bind`` takes their values."""
        return self.spec.parameters

    @property
    def solved(self) -> bool:
        """True when the accelerations were solved symbolically (no linear solve at run time)."""
        return self.spec.solved is not None

    @property
    def has_work(self) -> bool:
        """True when h changes along a motion (forces do work, or L depends on t)."""
        return self.spec.power is not None

    def bind(self, values: Sequence[float], points: BoundPoints | None = None) -> BoundModel:
        """The model with numbers for its parameters (in the order of ``parameters``)."""
        numbers = _values_in_order(self.parameters, values)
        return BoundModel(self, numbers, self.factory(*numbers), points)


def generate(spec: ModelSpec) -> ModelCode:
    """Generate the Python code of a model (see the module's docstring for the steps)."""
    exprs = [*spec.M, *spec.F]
    if spec.solved is not None:
        exprs.extend(spec.solved)
    observables = (spec.energy, spec.power, spec.kinetic, spec.potential)
    exprs.extend(e for e in observables if e is not None)
    exprs.extend(spec.constraints or ())
    check_symbols(exprs, set(spec.q) | set(spec.qdot) | set(spec.parameters))
    canon = canonical_symbols(spec.q, spec.qdot, spec.parameters)
    chosen = []
    for fn in model_functions(spec):
        if fn.name == "rhs":
            chosen.append((fn, False))
            if spec.power is not None:
                chosen.append((_with_power(fn, spec, canon), False))
        chosen.append((fn, True))
    source = _write_factory(chosen, spec.n, canon)
    return ModelCode(spec, source, _compile_source(source, "model"))


def _with_power(rhs: FunctionSpec, spec: ModelSpec, canon: Canonical) -> FunctionSpec:
    """rhs extended by dh/dt, for integrating the work of the forces alongside the motion."""
    if rhs.kind == "solved":
        return FunctionSpec("rhs_work", "state", "solved", (*rhs.expressions, canon(spec.power)))
    # A linear rhs returns [q̇, q̈]; the power is appended by the caller (see simulate).
    return FunctionSpec("power_scalar", "state", "values", (canon(spec.power),))


def _values_in_order(parameters: Sequence, values: Sequence[float]) -> tuple[float, ...]:
    """One float for each of ``parameters``, in their order, or an error naming them."""
    numbers = tuple(float(v) for v in values)
    if len(numbers) != len(parameters):
        names = ", ".join(map(str, parameters)) or "none"
        raise ParameterError(
            f"the generated code takes {len(parameters)} parameter value(s), in the order "
            f"{names}; got {len(numbers)}."
        )
    return numbers


def _not_real(y, time) -> StateError:
    """The error for a state where the equations of motion have no real value."""
    return StateError(
        f"the equations of motion are not real at the state {y.tolist()} (t = {time}): a root, "
        "power or logarithm of a number outside its domain; keep the state where the potential "
        "and the positions are defined."
    )


class BoundModel:
    """Equations of motion with numbers in: ``rhs(t, y)`` for ``solve_ivp``.

    Parameters
    ----------
    code : ModelCode
        The generated code.
    values : tuple of float
        The parameter values, in the order of ``code.parameters``.
    functions : dict
        The generated functions bound to these values.
    points : BoundPoints, optional
        The particle positions, bound to the same values.

    Notes
    -----
    ``y = [q…, q̇…]`` is a flat float array of shape (2n,); ``rhs`` returns dy/dt of the same
    shape. ``rhs`` also accepts an array of shape (2n, k), k states at once, and returns
    that shape. ``energy(y, t)`` gives h, shape () or (k,); ``positions(y, t)`` the Cartesian
    positions of every particle, shape (N, dim), or (k, N, dim) for states (2n, k).
    """

    def __init__(self, code: ModelCode, values: tuple, functions: dict, points=None):
        self.code = code
        self.n = code.n
        self.coordinate_names = code.coordinate_names
        self.parameter_values = dict(zip(map(str, code.parameters), values, strict=True))
        #: The rate in 1/s at which constraints kept with multipliers are held, None without.
        self.stabilisation: float | None = None
        self.functions = functions
        self._points = points

    def rhs(self, time, y):
        """dy/dt = [q̇, q̈] at time ``time`` for the state y = [q, q̇] (flat, or shape (2n, k))."""
        y = np.asarray(y, dtype=float)
        if y.ndim == 1:
            try:
                rates = self.functions["rhs"](time, y.tolist())
            except np.linalg.LinAlgError:
                raise SingularMassMatrixError(
                    f"the mass matrix is singular at the state {y.tolist()}."
                ) from None
            except ZeroDivisionError:
                raise SingularMassMatrixError(
                    f"the mass matrix is singular at the state {y.tolist()} (division by zero)."
                ) from None
            except ValueError as error:  # math.sqrt, math.log, … outside their domain
                # (after LinAlgError, which is a ValueError too)
                if "math domain error" not in str(error):
                    raise
                raise _not_real(y, time) from None
            try:
                return np.array(rates, dtype=float)
            except TypeError:  # a complex rate: a fractional power of a negative number
                raise _not_real(y, time) from None
        try:
            return self.functions["rhs_many"](time, y)
        except np.linalg.LinAlgError:
            raise SingularMassMatrixError(
                "the mass matrix is singular at one of the states."
            ) from None

    def rhs_flat_ensemble(self, k: int) -> Callable:
        """rhs for k copies stacked in one flat vector of length 2n·k (layout (2n, k))."""
        shape = (2 * self.n, k)
        many = self.functions["rhs_many"]

        def rhs(time, y):
            return many(time, y.reshape(shape)).ravel()

        return rhs

    def _observable(self, name: str, y, time):
        y = np.asarray(y, dtype=float)
        return self.functions[f"{name}_many"](np.asarray(time, dtype=float), y)

    def energy(self, y, time=0.0):
        """The energy function h(q, q̇, t) at the state(s) y (shape (2n,) or (2n, m))."""
        if "energy_many" not in self.functions:
            raise LagrangeError("this model was compiled without an energy function.")
        return self._observable("energy", y, time)[0]

    def power(self, y, time=0.0):
        """dh/dt along a motion: Σ Φ_α q̇_α − ∂L/∂t (zero for a conservative, scleronomic system)."""
        if "power_many" not in self.functions:
            return np.zeros(np.shape(y)[1:]) * np.zeros(np.shape(time))
        return self._observable("power", y, time)[0]

    def constraint_residuals(self, y, time=0.0):
        """The constraints' residuals f(q, t) or a q̇ + a_t at the state(s) y, shape (m, …)."""
        if "constraints_many" not in self.functions:
            return np.zeros((0, *np.shape(y)[1:]))
        return self._observable("constraints", y, time)

    def energy_scale(self, y, time=0.0):
        """(T, U) at the state(s) y, used for the characteristic energy of a trajectory."""
        if "scale_many" not in self.functions:
            raise LagrangeError("this model was compiled without kinetic and potential energy.")
        return self._observable("scale", y, time)

    def positions(self, y, time=0.0):
        """Cartesian positions: shape (N, dim) for one state, (m, N, dim) for states (2n, m)."""
        if self._points is None:
            raise LagrangeError("this model was compiled without particle positions.")
        return self._points(np.asarray(y)[: self.n], time)  # which takes the numbers as floats

    def check_state(self, y) -> np.ndarray:
        """y as a flat float array of length 2n, or a clear error."""
        try:
            y = np.asarray(y, dtype=float)
        except (TypeError, ValueError):
            raise StateError(f"the state {y!r} is not a sequence of numbers.") from None
        if y.shape != (2 * self.n,):
            raise StateError(
                f"a state holds {2 * self.n} numbers (the coordinates "
                f"{', '.join(self.coordinate_names)} and their velocities); got shape {y.shape}."
            )
        bad = [i for i in range(y.size) if not np.isfinite(y[i])]
        if bad:
            labels = [*self.coordinate_names, *(f"{c}_dot" for c in self.coordinate_names)]
            raise StateError(
                f"the initial state is not finite in {', '.join(labels[i] for i in bad)}."
            )
        return y

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v:g}" for k, v in self.parameter_values.items())
        return f"BoundModel(coordinates ({', '.join(self.coordinate_names)}); {params})"


# --- generated points -------------------------------------------------------------------------


@dataclass(frozen=True)
class PointsCode:
    """Generated code of a list of points r_k(q, t) (particle positions, drawn points) and sizes.

    ``bind(values)`` gives a :class:`BoundPoints`. ``sizes`` are scalar expressions of the
    parameters (radii of drawn circles), evaluated once per binding.
    """

    points: tuple = field(repr=False)
    sizes: tuple = field(repr=False)
    q: tuple = field(repr=False)
    parameters: tuple
    dimension: int
    source: str = field(repr=False)
    factory: Callable = field(repr=False)

    def bind(self, values: Sequence[float]) -> BoundPoints:
        """The points with numbers for the parameters (in the order of ``parameters``)."""
        numbers = _values_in_order(self.parameters, values)
        return BoundPoints(self, self.factory(*numbers))


def generate_points(
    points: Sequence[sp.Matrix],
    q: Sequence,
    parameters: Sequence,
    sizes: Sequence = (),
    *,
    dimension: int | None = None,
) -> PointsCode:
    """Generate the vectorised code of points r_k(q, t) (all of one dimension) and of sizes."""
    points = tuple(sp.Matrix(r) for r in points)
    sizes = tuple(sp.sympify(s) for s in sizes)
    dims = {r.shape[0] for r in points} | ({dimension} if dimension is not None else set())
    if len(dims) > 1:
        raise LagrangeError(f"points of different dimensions {sorted(dims)} cannot be stacked.")
    dimension = dims.pop() if dims else 0
    check_symbols([*(c for r in points for c in r), *sizes], set(q) | set(parameters))
    canon = canonical_symbols(q, (), parameters)
    functions = []
    if points:
        flat = tuple(canon(c) for r in points for c in r)
        functions.append((FunctionSpec("points", "configuration", "values", flat), True))
    if sizes:
        functions.append(
            (FunctionSpec("sizes", "configuration", "values", tuple(map(canon, sizes))), False)
        )
    source = _write_factory(functions, len(q), canon)
    factory = _compile_source(source, "points")
    return PointsCode(points, sizes, tuple(q), tuple(parameters), dimension, source, factory)


class BoundPoints:
    """Points with numbers in: ``bound(q, t)`` → array (P, dim), or (k, P, dim) for q (n, k)."""

    def __init__(self, code: PointsCode, functions: dict):
        self.code = code
        self._points = functions.get("points_many")
        n = len(code.q)
        self.sizes = (
            np.array(functions["sizes"](0.0, [0.0] * n), dtype=float)
            if "sizes" in functions
            else np.zeros(0)
        )

    def __call__(self, q, time=0.0) -> np.ndarray:
        """The points at configuration(s) q, shape (n,) or (n, k), and time(s)."""
        q = np.asarray(q, dtype=float)
        count, dim = len(self.code.points), self.code.dimension
        if self._points is None:
            return np.zeros((*q.shape[1:], 0, dim))
        flat = self._points(np.asarray(time, dtype=float), q)  # (count·dim, …)
        return np.moveaxis(flat, 0, -1).reshape(*flat.shape[1:], count, dim)


# --- trajectories ------------------------------------------------------------------------------


@dataclass
class Trajectory:
    """A computed motion: times, coordinates, velocities, energy and positions.

    Attributes
    ----------
    t : ndarray, shape (m,)
        The times.
    q : ndarray, shape (n, m)
        The coordinates, like the first half of ``solve_ivp``'s ``y``.
    qdot : ndarray, shape (n, m)
        The velocities, the second half.
    energy : ndarray, shape (m,)
        The energy function h along the motion.
    work : ndarray, shape (m,)
        ∫(Σ Φ_α q̇_α − ∂L/∂t) dt from the start: the change of h the forces (and an
        explicit time dependence of L) account for, so that ``energy − energy[0] − work``
        is integration error alone.
    energy_drift : float
        The largest size of that error divided by ``characteristic_energy``.
    constraint_drift : float
        The largest size of the residual f(q, t), or a q̇ + a_t, of the constraints kept with
        multipliers along the motion (0 for a system without them).
    characteristic_energy : float
        The largest kinetic energy plus the range of the potential along the motion (not h₀,
        which may be zero).
    positions : ndarray, shape (m, N, dim)
        Cartesian positions of the N particles.
    """

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    energy: np.ndarray
    work: np.ndarray
    energy_drift: float
    constraint_drift: float
    characteristic_energy: float
    positions: np.ndarray
    coordinate_names: tuple
    nfev: int
    model: BoundModel = field(repr=False)
    solution: Any = field(repr=False)

    @property
    def y(self) -> np.ndarray:
        """The states [q; q̇], shape (2n, m)."""
        return np.vstack([self.q, self.qdot])

    def resample(self, times) -> Trajectory:
        """The same motion at other times (from the solver's dense output)."""
        times = np.asarray(times, dtype=float)
        if self.solution.sol is None:
            raise LagrangeError("this trajectory has no dense output to resample.")
        y = self.solution.sol(times)
        n = self.model.n
        return _trajectory(self.model, times, y[: 2 * n], y[2 * n :], self.solution)


def characteristic_energy(T: np.ndarray, U: np.ndarray) -> float:
    """E = max T + (max U − min U) along a motion: the scale of its energy drift."""
    return float(np.max(np.abs(T)) + (np.max(U) - np.min(U)))


def _trajectory(model: BoundModel, times, y, extra, solution) -> Trajectory:
    n = model.n
    has_energy = "energy_many" in model.functions
    energy = model.energy(y, times) if has_energy else np.full(times.shape, np.nan)
    work = extra[0] if model.code.has_work and len(extra) else np.zeros_like(times)
    scale = (
        characteristic_energy(*model.energy_scale(y, times))
        if "scale_many" in model.functions
        else 0.0
    )
    if not scale > 0:
        scale = float(max(np.max(np.abs(energy)), 1.0)) if np.all(np.isfinite(energy)) else 1.0
    balance = energy - energy[0] - (work - work[0])
    drift = float(np.max(np.abs(balance)) / scale) if np.all(np.isfinite(balance)) else float("inf")
    positions = (
        model.positions(y, times) if model._points is not None else np.empty((len(times), 0, 0))
    )
    residuals = model.constraint_residuals(y, times)
    constraint_drift = float(np.max(np.abs(residuals))) if residuals.size else 0.0
    return Trajectory(
        t=times,
        q=y[:n],
        qdot=y[n : 2 * n],
        energy=energy,
        work=work - (work[0] if len(work) else 0.0),
        energy_drift=drift,
        constraint_drift=constraint_drift,
        characteristic_energy=scale,
        positions=positions,
        coordinate_names=model.coordinate_names,
        nfev=int(solution.nfev),
        model=model,
        solution=solution,
    )


def _check_span(t_span, t_eval):
    try:
        t0, t1 = (float(v) for v in t_span)
    except (TypeError, ValueError, OverflowError):
        raise StateError(f"t_span must be two numbers (t0, t1), got {t_span!r}.") from None
    if not (np.isfinite(t0) and np.isfinite(t1)) or t1 == t0:
        raise StateError(f"t_span ({t0}, {t1}) must be two different finite times.")
    if t_eval is not None:
        wrong = StateError("t_eval must be a 1-d array of times inside t_span.")
        try:
            t_eval = np.asarray(t_eval, dtype=float)
        except (TypeError, ValueError):
            raise wrong from None
        lo, hi = min(t0, t1), max(t0, t1)
        if t_eval.ndim != 1 or not np.all(np.isfinite(t_eval)):
            raise wrong
        if np.any(t_eval < lo - 1e-12) or np.any(t_eval > hi + 1e-12):
            raise wrong
        t_eval = np.clip(t_eval, lo, hi)
    return (t0, t1), t_eval


def _integrand(model: BoundModel) -> tuple[Callable, bool]:
    """(rhs for solve_ivp, whether it carries the work of the forces as a last component)."""
    functions, n = model.functions, model.n
    if not model.code.has_work:
        base = functions["rhs"]
        return (lambda time, y: base(time, y.tolist())), False
    if "rhs_work" in functions:
        combined = functions["rhs_work"]
        return (lambda time, y: combined(time, y.tolist())), True
    base, power = functions["rhs"], functions["power_scalar"]

    def rhs(time, y):
        state = y[: 2 * n].tolist()
        return [*base(time, state), *power(time, state)]

    return rhs, True


def simulate(
    model: BoundModel,
    initial,
    t_span,
    t_eval=None,
    method: str = DEFAULT_METHOD,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    **options,
) -> Trajectory:
    """Integrate the model from the flat state ``initial`` over ``t_span`` with ``solve_ivp``.

    Parameters
    ----------
    model : BoundModel
        A compiled model (``System.compile``).
    initial : array_like, shape (2n,)
        The state [q…, q̇…] at ``t_span[0]``.
    t_span : (float, float)
        Start and end time.
    t_eval : array_like, shape (m,), optional
        Times at which to report the motion (default: the solver's own steps).
    method, rtol, atol
        As for ``solve_ivp``; the defaults (DOP853, 1e-11) conserve energy to ~1e-10.
    **options
        Passed on to ``solve_ivp``.

    Returns
    -------
    Trajectory
        The motion, with its energy balance; dense output is kept for ``resample``.

    Raises
    ------
    lagrange_lib.errors.StateError
        For a start that is not 2n finite numbers, a malformed span or ``t_eval``, or a
        motion that leaves the states where the equations of motion are real.
    lagrange_lib.errors.SingularMassMatrixError
        If the mass matrix becomes singular on the way.
    lagrange_lib.errors.LagrangeError
        If the integrator fails (a motion that blows up).
    """
    y0 = model.check_state(initial)
    t_span, t_eval = _check_span(t_span, t_eval)
    rhs, with_work = _integrand(model)
    if with_work:
        y0 = np.concatenate([y0, [0.0]])
    try:
        sol = solve_ivp(
            rhs, t_span, y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol,
            dense_output=True, **options,
        )  # fmt: skip
    except np.linalg.LinAlgError:
        raise SingularMassMatrixError(
            "the mass matrix became singular during the motion."
        ) from None
    except ZeroDivisionError:  # the accelerations solved symbolically divide by det M
        raise SingularMassMatrixError(
            "the mass matrix became singular during the motion (division by zero)."
        ) from None
    except (ValueError, TypeError) as error:
        # math.sqrt, math.log … outside their domain, or a complex rate (a fractional power
        # of a negative number) that solve_ivp cannot take as a float
        if "math domain error" not in str(error) and "complex" not in str(error):
            raise
        raise StateError(
            "the motion left the states where the equations of motion are real (a root, power "
            "or logarithm of a number outside its domain); keep it where the potential and the "
            "positions are defined, or stop it there with an event."
        ) from None
    if sol.status < 0:
        raise LagrangeError(f"the integration failed: {sol.message}")
    n = model.n
    return _trajectory(model, sol.t, sol.y[: 2 * n], sol.y[2 * n :], sol)


class _Crossing:
    """The event y_k(t) = level, as ``solve_ivp`` reads one (see :func:`crossing`)."""

    terminal = False

    def __init__(self, index: int, level: float, direction: int):
        self.index, self.level, self.direction = index, level, direction

    def __call__(self, time, y) -> float:
        return y[self.index] - self.level

    def __repr__(self) -> str:
        sense = {1: ", upwards", -1: ", downwards", 0: ""}[self.direction]
        return f"crossing(y[{self.index}] = {self.level}{sense})"


def crossing(index: int, level: float = 0.0, direction: int = 0) -> _Crossing:
    """The event y_k(t) = level: when one component of the state passes a value.

    For ``simulate(..., events=...)`` (and ``System.simulate``, which passes it on to
    ``solve_ivp``). The state is y = [q_1 … q_n, q̇_1 … q̇_n], so ``index`` k < n watches the
    coordinate q_(k+1) and n + k its velocity: ``crossing(0)`` is the coordinate's passage
    through zero, ``crossing(n, direction=-1)`` its turning point at a maximum (q̇ passing
    from + to −). The solver finds each time by root finding on its dense output, to the
    integration's accuracy; they are in ``trajectory.solution.t_events`` and the states there
    in ``trajectory.solution.y_events``, one array per event in the order given.

    Parameters
    ----------
    index : int
        Which component of y, from 0.
    level : float, optional
        The value it crosses (default 0).
    direction : {0, 1, -1}, optional
        +1 keeps the upward crossings only, −1 the downward ones, 0 both (the default).

    Returns
    -------
    callable
        ``event(t, y) = y[index] − level``, with the ``direction`` attribute ``solve_ivp``
        reads; it does not stop the integration.

    Raises
    ------
    lagrange_lib.errors.LagrangeTypeError
        If ``index`` is not an integer.
    lagrange_lib.errors.StateError
        If ``index`` is negative, ``level`` is not a finite number or ``direction`` is not
        0, 1 or −1.

    Notes
    -----
    A start exactly on the level (a release at rest, watched on its velocity) is reported as
    a crossing at the first time, as ``solve_ivp`` does for any event.

    Examples
    --------
    >>> from lagrange_lib.catalogue import simple_pendulum
    >>> p = simple_pendulum()
    >>> run = p.simulate({"m": 1, "l": 1, "g": 9.81}, [0.1, 0.0], (0, 3), events=crossing(0))
    >>> [round(float(s), 4) for s in run.solution.t_events[0][:2]]  # a quarter period, 3 quarters
    [0.5018, 1.5055]
    """
    if isinstance(index, bool) or not isinstance(index, int | np.integer):
        raise LagrangeTypeError(
            f"crossing: index must be an integer (which component of the state), got {index!r}."
        )
    if index < 0:
        raise StateError(f"crossing: index must be 0 or more, got {index}.")
    try:
        level = float(level)
    except (TypeError, ValueError):
        raise StateError(f"crossing: level must be a number, got {level!r}.") from None
    if not math.isfinite(level):
        raise StateError(f"crossing: level must be finite, got {level}.")
    if direction not in (0, 1, -1):
        raise StateError(f"crossing: direction must be 0, 1 or -1, got {direction!r}.")
    return _Crossing(int(index), level, int(direction))


def simulate_ensemble(
    model: BoundModel,
    initial,
    t_span,
    t_eval=None,
    method: str = DEFAULT_METHOD,
    rtol: float = 1e-9,
    atol: float = 1e-9,
    **options,
) -> tuple[np.ndarray, np.ndarray]:
    """Integrate k initial states at once, as one vectorised system.

    Parameters
    ----------
    model : BoundModel
        A compiled model.
    initial : array_like, shape (k, 2n)
        One initial state per member.
    t_span, t_eval, method, rtol, atol, **options
        As for :func:`simulate`. One step size serves all members, so the tolerance
        applies to the whole ensemble.

    Returns
    -------
    t : ndarray, shape (m,)
    Y : ndarray, shape (k, 2n, m)
    """
    Y0 = np.asarray(initial, dtype=float)
    n = model.n
    if Y0.ndim != 2 or Y0.shape[1] != 2 * n:
        raise StateError(f"an ensemble of initial states has shape (k, {2 * n}); got {Y0.shape}.")
    if not np.all(np.isfinite(Y0)):
        raise StateError("an ensemble's initial states must all be finite.")
    k = Y0.shape[0]
    t_span, t_eval = _check_span(t_span, t_eval)
    rhs = model.rhs_flat_ensemble(k)
    sol = solve_ivp(
        rhs, t_span, Y0.T.ravel(), method=method, t_eval=t_eval, rtol=rtol, atol=atol, **options
    )
    if sol.status < 0:
        raise LagrangeError(f"the integration failed: {sol.message}")
    Y = sol.y.reshape(2 * n, k, -1).transpose(1, 0, 2)
    return sol.t, Y


def bind_parameters(parameters: Sequence[sp.Symbol], values: Mapping | None) -> list[float]:
    """Numeric values in the order of ``parameters``, from a dict keyed by symbol or name."""
    if values is None:
        values = {}
    if not isinstance(values, Mapping):
        raise ParameterError(f"parameters must be a dict of numbers keyed by name, got {values!r}.")
    given = {}
    for key, value in values.items():
        name = key if isinstance(key, str) else str(key)
        if name in given:
            raise ParameterError(f"parameter {name} is given twice.")
        given[name] = value
    known = [str(p) for p in parameters]
    unknown = sorted(set(given) - set(known))
    if unknown:
        raise ParameterError(
            f"unknown parameter(s) {', '.join(unknown)}; the parameters are "
            f"{', '.join(known) or 'none'}."
        )
    out = []
    for name in known:
        if name not in given:
            raise ParameterError(
                f"parameter {name} has no numeric value; pass it, e.g. {{'{name}': 1.0}}."
            )
        try:
            v = float(given[name])
        except (TypeError, ValueError, OverflowError):
            raise ParameterError(f"parameter {name} = {given[name]!r} is not a number.") from None
        if not math.isfinite(v):
            raise ParameterError(f"parameter {name} = {v} is not finite.")
        out.append(v)
    return out
