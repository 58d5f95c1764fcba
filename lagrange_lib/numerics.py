"""From equations to numbers: generated right-hand sides, integration, trajectories.

This module knows nothing of :class:`~lagrange_lib.system.System`: it takes the equations
of motion M(q, t) q̈ = F(q, q̇, t) as sympy matrices on plain symbols and turns them
into Python code for ``scipy.integrate.solve_ivp``:

    y = [q_1 … q_n, q̇_1 … q̇_n],   rhs(t, y) = [q̇, q̈],   q̈ = M⁻¹ F.

Code is generated once per set of equations (the parameters stay symbolic in the
code, so new parameter values cost nothing), with the common subexpressions of M and
F computed once. For up to three coordinates the accelerations are solved symbolically
and generated directly; beyond, the code builds M and F and calls a linear solver.
Each model has a scalar path (``math`` on floats, for one state) and a vectorised
path (``numpy`` on arrays, for an ensemble of states at once).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from sympy.printing.numpy import NumPyPrinter
from sympy.printing.pycode import PythonCodePrinter

from .coordinates import t
from .errors import LagrangeError, ParameterError, SingularMassMatrixError, StateError

__all__ = ["CodeModel", "Model", "Trajectory", "generate", "simulate", "simulate_ensemble"]

_counter = itertools.count()

#: Up to this many coordinates the accelerations are solved symbolically.
SOLVE_SYMBOLICALLY_UP_TO = 3


# --- code generation ---------------------------------------------------------------


def _printers():
    python = PythonCodePrinter({"fully_qualified_modules": True})
    numpy = NumPyPrinter({"fully_qualified_modules": True})
    return python, numpy


def _body(exprs, printer, indent="        "):
    """Lines computing the common subexpressions, and the printed results."""
    replacements, reduced = sp.cse(
        list(exprs), symbols=sp.numbered_symbols("_x"), optimizations="basic"
    )
    lines = [f"{indent}{printer.doprint(s)} = {printer.doprint(e)}" for s, e in replacements]
    return lines, [printer.doprint(e) for e in reduced]


def _compile_source(source: str, name: str):
    namespace = {"math": math, "numpy": np}
    code = compile(source, f"<lagrange_lib generated {name} {next(_counter)}>", "exec")
    exec(code, namespace)  # noqa: S102 - the source is generated from sympy expressions
    return namespace


@dataclass
class CodeModel:
    """Generated code of one set of equations of motion, parameters still symbolic.

    ``bind(values)`` gives a :class:`Model` for numeric parameter values.
    """

    n: int
    coordinate_names: tuple
    parameters: tuple
    source: str
    solved: bool
    _factory: object = field(repr=False)
    has_work: bool = False

    def bind(self, values: Sequence[float]) -> Model:
        functions = self._factory(*[float(v) for v in values])
        return Model(self, tuple(float(v) for v in values), *functions)


def generate(
    M: sp.Matrix,
    F: sp.Matrix,
    q: Sequence[sp.Symbol],
    qdot: Sequence[sp.Symbol],
    parameters: Sequence[sp.Symbol],
    *,
    energy: sp.Expr | None = None,
    scale: tuple[sp.Expr, sp.Expr] | None = None,
    power: sp.Expr | None = None,
    positions: Sequence[sp.Matrix] = (),
    solved: sp.Matrix | None = None,
    names: Sequence[str] | None = None,
) -> CodeModel:
    """Generate the code of M q̈ = F (plain symbols q, q̇, t and ``parameters``).

    ``energy``: h(q, q̇, t) evaluated along trajectories; ``scale``: (T, U), whose
    ranges set the characteristic energy of the drift; ``power``: dh/dt on a motion
    (Σ Φ_α q̇_α − ∂L/∂t), integrated alongside so that the energy balance can be checked;
    ``positions``: r_i(q, t) for drawings; ``solved``: q̈ already solved, if at hand.
    """
    n = len(q)
    names = tuple(names or (str(s) for s in q))
    exprs = [*M, *F]
    if solved is not None:
        exprs.extend(solved)
    for extra in (energy, power, *(scale or ())):
        if extra is not None:
            exprs.append(extra)
    for r in positions:
        exprs.extend(r)
    undefined = set().union(*(sp.sympify(e).atoms(sp.core.function.AppliedUndef) for e in exprs))
    if undefined:
        raise ParameterError(
            "cannot compute with the undefined function(s) "
            f"{', '.join(sorted(map(str, undefined)))}; give them explicitly "
            "(e.g. a potential U = k*r**2/2 instead of U(r))."
        )
    allowed = set(q) | set(qdot) | set(parameters) | {t}
    stray = set().union(*(sp.sympify(e).free_symbols for e in exprs)) - allowed
    if stray:
        raise ParameterError(
            f"symbol(s) {', '.join(sorted(map(str, stray)))} are not coordinates or parameters."
        )

    qs = sp.symbols(f"_q0:{n}", real=True)
    vs = sp.symbols(f"_v0:{n}", real=True)
    ps = sp.symbols(f"_p0:{len(parameters)}", real=True)
    rename = dict(zip(q, qs, strict=True)) | dict(zip(qdot, vs, strict=True))
    rename |= dict(zip(parameters, ps, strict=True))

    def ren(e):
        return sp.sympify(e).xreplace(rename)

    python, numpy = _printers()
    unpack_q = ", ".join(map(str, qs)) + ("," if n == 1 else "")
    unpack_v = ", ".join(map(str, vs)) + ("," if n == 1 else "")
    head = [f"def factory({', '.join(map(str, ps))}{',' if len(ps) == 1 else ''}):"]
    src = list(head)

    use_solved = solved is not None
    # Scalar right-hand side.
    if use_solved:
        lines, outs = _body([ren(e) for e in solved], python)
        src += [
            "    def rhs(t, y):",
            f"        {unpack_q} = y[:{n}]",
            f"        {unpack_v} = y[{n}:]",
            *lines,
            f"        return [{', '.join(map(str, vs))}, {', '.join(outs)}]",
        ]
    else:
        lines, outs = _body([ren(e) for e in [*M, *F]], python)
        m_entries, f_entries = outs[: n * n], outs[n * n :]
        rows = ", ".join("[" + ", ".join(m_entries[i * n : (i + 1) * n]) + "]" for i in range(n))
        src += [
            "    def rhs(t, y):",
            f"        {unpack_q} = y[:{n}]",
            f"        {unpack_v} = y[{n}:]",
            *lines,
            f"        _M = numpy.array([{rows}])",
            f"        _F = numpy.array([{', '.join(f_entries)}])",
            f"        return [{', '.join(map(str, vs))}, *numpy.linalg.solve(_M, _F).tolist()]",
        ]
    # Vectorised right-hand side: y has shape (2n, k).
    if use_solved:
        lines, outs = _body([ren(e) for e in solved], numpy)
        src += [
            "    def rhs_many(t, y):",
            f"        {unpack_q} = y[:{n}]",
            f"        {unpack_v} = y[{n}:]",
            "        _one = numpy.ones(y.shape[1:])",
            *lines,
            f"        return numpy.stack([{', '.join(f'{v} * _one' for v in vs)}, "
            f"{', '.join(f'({o}) * _one' for o in outs)}])",
        ]
    else:
        lines, outs = _body([ren(e) for e in [*M, *F]], numpy)
        m_entries, f_entries = outs[: n * n], outs[n * n :]
        src += [
            "    def rhs_many(t, y):",
            f"        {unpack_q} = y[:{n}]",
            f"        {unpack_v} = y[{n}:]",
            "        _one = numpy.ones(y.shape[1:])",
            *lines,
            "        _M = numpy.stack(["
            + ", ".join(f"({e}) * _one" for e in m_entries)
            + "], axis=-1)",
            f"        _M = _M.reshape(_one.shape + ({n}, {n}))",
            "        _F = numpy.stack(["
            + ", ".join(f"({e}) * _one" for e in f_entries)
            + "], axis=-1)",
            "        _a = numpy.linalg.solve(_M, _F[..., None])[..., 0]",
            f"        return numpy.concatenate([y[{n}:], numpy.moveaxis(_a, -1, 0)])",
        ]
    # Vectorised scalar observables: energy, its scale, power; positions.
    for name, expr in (("energy", energy), ("power", power)):
        if expr is None:
            src += [f"    {name} = None"]
            continue
        lines, (out,) = _body([ren(expr)], numpy)
        src += [
            f"    def {name}(t, y):",
            f"        {unpack_q} = y[:{n}]",
            f"        {unpack_v} = y[{n}:]",
            *lines,
            f"        return ({out}) * numpy.ones(numpy.shape(y)[1:]) * numpy.ones(numpy.shape(t))",
        ]
    if scale is None:
        src += ["    scale = None"]
    else:
        lines, outs = _body([ren(e) for e in scale], numpy)
        src += [
            "    def scale(t, y):",
            f"        {unpack_q} = y[:{n}]",
            f"        {unpack_v} = y[{n}:]",
            "        _one = numpy.ones(numpy.shape(y)[1:]) * numpy.ones(numpy.shape(t))",
            *lines,
            f"        return numpy.stack([({outs[0]}) * _one, ({outs[1]}) * _one])",
        ]
    if positions:
        flat = [ren(c) for r in positions for c in r]
        dim = positions[0].shape[0]
        lines, outs = _body(flat, numpy)
        src += [
            "    def positions(t, q):",
            f"        {unpack_q} = q[:{n}]",
            "        _one = numpy.ones(numpy.shape(q)[1:]) * numpy.ones(numpy.shape(t))",
            *lines,
            "        _r = numpy.stack([" + ", ".join(f"({o}) * _one" for o in outs) + "], axis=-1)",
            f"        return _r.reshape(_one.shape + ({len(positions)}, {dim}))",
        ]
    else:
        src += ["    positions = None"]
    src += ["    return rhs, rhs_many, energy, power, scale, positions"]
    source = "\n".join(src) + "\n"
    namespace = _compile_source(source, "model")
    return CodeModel(
        n=n,
        coordinate_names=names,
        parameters=tuple(parameters),
        source=source,
        solved=use_solved,
        _factory=namespace["factory"],
        has_work=power is not None,
    )


# --- a compiled model ----------------------------------------------------------------


class Model:
    """Equations of motion with numbers in: ``rhs(t, y)`` for ``solve_ivp``.

    ``y = [q…, q̇…]`` is a flat float array of length 2n; ``rhs`` returns dy/dt as a flat
    float array. ``rhs`` also accepts an array of shape (2n, k) — k states at once — and
    returns the same shape. ``energy(y, t)`` gives the energy function h; ``positions(y, t)``
    the Cartesian positions of every particle, shape (N, dim) (or (k, N, dim)).
    """

    def __init__(self, code: CodeModel, values, rhs, rhs_many, energy, power, scale, positions):
        self.code = code
        self.n = code.n
        self.coordinate_names = code.coordinate_names
        self.parameter_values = dict(zip(map(str, code.parameters), values, strict=True))
        self._rhs, self._rhs_many = rhs, rhs_many
        self._energy, self._power, self._scale, self._positions = energy, power, scale, positions

    def rhs(self, time, y):
        """dy/dt = [q̇, q̈] at time ``time`` for the state y = [q, q̇] (flat, or shape (2n, k))."""
        y = np.asarray(y, dtype=float)
        if y.ndim == 1:
            try:
                return np.array(self._rhs(time, y.tolist()), dtype=float)
            except np.linalg.LinAlgError:
                raise SingularMassMatrixError(
                    f"the mass matrix is singular at the state {y.tolist()}."
                ) from None
            except ZeroDivisionError:
                raise SingularMassMatrixError(
                    f"the mass matrix is singular at the state {y.tolist()} (division by zero)."
                ) from None
        try:
            return self._rhs_many(time, y)
        except np.linalg.LinAlgError:
            raise SingularMassMatrixError(
                "the mass matrix is singular at one of the states."
            ) from None

    def rhs_flat_ensemble(self, k: int):
        """rhs for k copies stacked in one flat vector of length 2n·k (layout (2n, k))."""
        shape = (2 * self.n, k)
        many = self._rhs_many

        def rhs(time, y):
            return many(time, y.reshape(shape)).ravel()

        return rhs

    def energy(self, y, time=0.0):
        """The energy function h(q, q̇, t) at the state(s) y (shape (2n,) or (2n, m))."""
        if self._energy is None:
            raise LagrangeError("this model was compiled without an energy function.")
        y = np.asarray(y, dtype=float)
        return self._energy(np.asarray(time, dtype=float), y)

    def power(self, y, time=0.0):
        """dh/dt along a motion: Σ Φ_α q̇_α − ∂L/∂t (zero for a conservative, scleronomic system)."""
        if self._power is None:
            return np.zeros(np.shape(y)[1:]) * np.zeros(np.shape(time))
        return self._power(np.asarray(time, dtype=float), np.asarray(y, dtype=float))

    def energy_scale(self, y, time=0.0):
        """(T, U) at the state(s) y, used for the characteristic energy of a trajectory."""
        if self._scale is None:
            raise LagrangeError("this model was compiled without kinetic and potential energy.")
        return self._scale(np.asarray(time, dtype=float), np.asarray(y, dtype=float))

    def positions(self, y, time=0.0):
        """Cartesian positions: shape (N, dim) for one state, (m, N, dim) for states (2n, m)."""
        if self._positions is None:
            raise LagrangeError("this model was compiled without particle positions.")
        y = np.asarray(y, dtype=float)
        q = y[: self.n]
        out = self._positions(np.asarray(time, dtype=float), q)
        return out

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
        return f"Model(coordinates ({', '.join(self.coordinate_names)}); {params})"


# --- trajectories ----------------------------------------------------------------------


@dataclass
class Trajectory:
    """A computed motion: times, coordinates, velocities, energy and positions.

    ``q`` and ``qdot`` have shape (n, m) like ``solve_ivp``'s ``y``; ``positions`` has
    shape (m, N, dim). ``work`` is the change of h that the generalized forces (and an
    explicit time dependence of L) account for, ∫(Σ Φ_α q̇_α − ∂L/∂t) dt, so that
    ``energy − energy[0] − work`` is integration error alone. ``energy_drift`` is its
    largest size divided by a characteristic energy of the motion (the largest kinetic
    energy plus the range of the potential), not by h₀, which may be zero.
    """

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    energy: np.ndarray
    work: np.ndarray
    energy_drift: float
    characteristic_energy: float
    positions: np.ndarray
    coordinate_names: tuple
    nfev: int
    model: Model = field(repr=False)
    solution: object = field(repr=False)

    @property
    def y(self) -> np.ndarray:
        return np.vstack([self.q, self.qdot])

    def resample(self, times) -> Trajectory:
        """The same motion at other times (from the solver's dense output)."""
        times = np.asarray(times, dtype=float)
        if self.solution.sol is None:
            raise LagrangeError("this trajectory has no dense output to resample.")
        y = self.solution.sol(times)
        return _trajectory(
            self.model, times, y[: 2 * self.model.n], y[2 * self.model.n :], self.solution
        )


def _trajectory(model: Model, times, y, extra, solution) -> Trajectory:
    n = model.n
    energy = model.energy(y, times) if model._energy is not None else np.full(times.shape, np.nan)
    work = extra[0] if model.code.has_work and len(extra) else np.zeros_like(times)
    if model._scale is not None:
        T, U = model.energy_scale(y, times)
        scale = float(np.max(np.abs(T)) + (np.max(U) - np.min(U)))
    else:
        scale = 0.0
    if not scale > 0:
        scale = float(max(np.max(np.abs(energy)), 1.0)) if np.all(np.isfinite(energy)) else 1.0
    balance = energy - energy[0] - (work - work[0])
    drift = float(np.max(np.abs(balance)) / scale) if np.all(np.isfinite(balance)) else float("inf")
    positions = (
        model.positions(y, times) if model._positions is not None else np.empty((len(times), 0, 0))
    )
    return Trajectory(
        t=times,
        q=y[:n],
        qdot=y[n : 2 * n],
        energy=energy,
        work=work - (work[0] if len(work) else 0.0),
        energy_drift=drift,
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
    except (TypeError, ValueError):
        raise StateError(f"t_span must be two numbers (t0, t1), got {t_span!r}.") from None
    if not (np.isfinite(t0) and np.isfinite(t1)) or t1 == t0:
        raise StateError(f"t_span ({t0}, {t1}) must be two different finite times.")
    if t_eval is not None:
        t_eval = np.asarray(t_eval, dtype=float)
        lo, hi = min(t0, t1), max(t0, t1)
        if t_eval.ndim != 1 or np.any(t_eval < lo - 1e-12) or np.any(t_eval > hi + 1e-12):
            raise StateError("t_eval must be a 1-d array of times inside t_span.")
        t_eval = np.clip(t_eval, lo, hi)
    return (t0, t1), t_eval


#: Defaults that keep the double pendulum's energy drift below 1e-9 over 20 s.
DEFAULT_METHOD = "DOP853"
DEFAULT_RTOL = 1e-11
DEFAULT_ATOL = 1e-11


def simulate(
    model: Model,
    initial,
    t_span,
    t_eval=None,
    method: str = DEFAULT_METHOD,
    rtol: float = DEFAULT_RTOL,
    atol: float = DEFAULT_ATOL,
    **options,
) -> Trajectory:
    """Integrate the model from the flat state ``initial`` over ``t_span`` with ``solve_ivp``.

    Energy-conserving defaults (DOP853, rtol = atol = 1e-11). Extra keyword arguments go
    to ``solve_ivp``. Returns a :class:`Trajectory` (dense output kept for resampling).
    """
    y0 = model.check_state(initial)
    t_span, t_eval = _check_span(t_span, t_eval)
    n = model.n
    if model.code.has_work:
        base, power = model._rhs, model._power

        def rhs(time, y):
            state = y[: 2 * n]
            dy = base(time, state.tolist())
            return [*dy, float(power(time, state))]

        y0 = np.concatenate([y0, [0.0]])
    else:
        base = model._rhs

        def rhs(time, y):
            return base(time, y.tolist())

    try:
        sol = solve_ivp(
            rhs,
            t_span,
            y0,
            method=method,
            t_eval=t_eval,
            rtol=rtol,
            atol=atol,
            dense_output=True,
            **options,
        )
    except np.linalg.LinAlgError:
        raise SingularMassMatrixError(
            "the mass matrix became singular during the motion."
        ) from None
    if sol.status < 0:
        raise LagrangeError(f"the integration failed: {sol.message}")
    times = sol.t
    y = sol.y
    return _trajectory(model, times, y[: 2 * n], y[2 * n :], sol)


def simulate_ensemble(
    model: Model,
    initial,
    t_span,
    t_eval=None,
    method: str = DEFAULT_METHOD,
    rtol: float = 1e-9,
    atol: float = 1e-9,
    **options,
):
    """Integrate k initial states at once, as one vectorised system; ``initial`` has shape (k, 2n).

    Returns (t, Y) with Y of shape (k, 2n, m). One step size serves all members, so the
    tolerance applies to the whole ensemble.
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
