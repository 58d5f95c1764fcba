"""Numerics of lagrange_lib: right-hand sides, a trajectory, the explorer and an ensemble.

Run by hand from the project root with the project's environment:

    .venv/bin/python benchmarks/numerics.py [--repeat R] [--states K] [--changes C]
        [--members N] [--separate-budget S] [--no-kernel] [--seed S]

Everything below is measured in one run and printed side by side:

1. Per-call cost (µs; median of R = 7 timeit repeats, each of an autoranged number of
   calls ≥ 0.2 s, at one fixed state) of the double pendulum's dy/dt(t, y),
   y = [φ1, φ2, φ̇1, φ̇2], m1 = m2 = l1 = l2 = 1, g = 9.81 (angles from the downward
   vertical, y axis down, U = −Σ m g y):

   * lagrange_lib: ``double_pendulum().compile(params).rhs(0.0, y)``; for information also
     the generated function the way ``simulate`` calls it (on ``y.tolist()``, giving a list);
   * hand-written: the closed-form accelerations with ``math.sin``/``math.cos``, the state
     unpacked from ``y.tolist()``, dy/dt returned as a numpy array (what ``solve_ivp``
     makes of any return value); for information also the variant unpacking y itself;
   * sympy.physics.mechanics: ``LagrangesMethod(...).rhs()`` with q(t), q̇(t) replaced by
     plain symbols, ``sympy.lambdify((q, u, m1, m2, l1, l2, g), rhs, "numpy")``, called
     as ``f(y[:2], y[2:], *values).ravel()`` (ravel: solve_ivp needs a flat vector).

   Ratios are relative to the hand-written function. Target: lagrange_lib ≤ 2×.
2. The same for the 8-link pendulum (all masses and lengths 1): lagrange_lib's
   ``n_link_pendulum(8).compile(params).rhs`` against ``sympy.lambdify((q, u, params),
   (M, F), "numpy", cse=True)`` + ``numpy.linalg.solve(M, F)``, M and F the ``mass_matrix``
   and ``forcing`` of ``LagrangesMethod`` on the same chain, built as in
   benchmarks/derivation.py. Target: lagrange_lib faster than that baseline.
3. A 20 s double-pendulum trajectory from φ1 = φ2 = π/2 at rest with ``simulate``'s
   defaults: wall time (median of 3), nfev, energy drift, and the share of the time spent
   in the right-hand side (nfev × its cost from 1.). Target: drift < 1e-9.
4. One explorer refresh (slider change → integrate → redraw): the median over C = 10
   changes of φ1 of ``explore(...).last_refresh_seconds``, (a) here, with matplotlib's
   Agg backend and no IPython kernel, as specified, and (b) in a Jupyter kernel started
   for the purpose (inline backend, as in the book's notebooks; skipped with --no-kernel).
   Each refresh integrates, moves the artists and renders the figure to the PNG that the
   explorer's Image widget shows, in both settings. For information: the integration
   alone, and rendering the figure the way IPython's inline display would
   (``print_figure(fig, "png", bbox_inches="tight")``), which the explorer avoids.
   Target: median < 100 ms (judged for (a) and (b) separately).
5. An ensemble of N = 1000 double pendulums over 10 s (φ1, φ2 = π/2 + uniform offsets in
   [−0.01, 0.01], at rest; 201 output times): ``simulate_ensemble`` (its default
   rtol = atol = 1e-9) against N separate ``simulate`` calls (rtol = atol = 1e-11). If the
   first 100 separate calls project to more than --separate-budget seconds (default 120)
   for all N, only those 100 are run and their time is scaled up; the output says so.
   No target; the speed-up is reported.

Correctness checks, none of them timed. At K = 200 random states (masses and lengths in
[0.5, 2], g = 9.81, angles in [−π, π], velocities in [−3, 3]) the hand-written and the
LagrangesMethod accelerations must agree with lagrange_lib's to 1e-12 (double pendulum)
and 1e-9 (8 links: a linear solve whose conditioning grows with the chain), absolute, or
relative to |q̈| where |q̈| > 1. Every slider change must give exactly one refresh. The
ensemble must agree with the separate runs (see ENSEMBLE_TOLERANCE): at its default
tolerance over the first 2 s, and, integrated again at the separate runs' 1e-11, in the
final states at 10 s; for scale, separate runs at 1e-9 are compared with those at 1e-11
too. Set-up times (derivations, lambdify) are printed but are not part of any figure.
The script ends with a line per target (met / NOT met) and exits with status 1 if a
correctness check failed, 0 otherwise (a missed target is not a failure).
"""

from __future__ import annotations

import argparse
import ast
import contextlib
import io
import json
import math
import os
import statistics
import subprocess
import sys
import time
import timeit

os.environ["MPLBACKEND"] = "Agg"

import numpy as np
import sympy as sp
from IPython.core.pylabtools import print_figure
from sympy.physics.mechanics import (
    LagrangesMethod,
    Lagrangian,
    Particle,
    Point,
    ReferenceFrame,
    dynamicsymbols,
)

from lagrange_lib.catalogue import double_pendulum, n_link_pendulum
from lagrange_lib.numerics import simulate
from lagrange_lib.widgets import explore

G = 9.81
PARAMS2 = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": G}
LINKS = 8
TOL_2 = 1e-12
TOL_8 = 1e-9
#: Ensemble against separate runs. An integration at rtol = atol = 1e-9 is off by some
#: 1e-8 to 1e-7 after 2 s (the separate runs at 1e-9 against 1e-11 show it; the ensemble's
#: single RMS error norm over all 4N components could even let one member's local error
#: reach √(4N)·1e-9 ≈ 6e-8). At equal tolerances 1e-11, 10 s of this weakly chaotic motion
#: amplify 1e-11 by far less than 1e5. So 1e-6 sits well above the integration error in
#: both comparisons, and below what a real fault would give: a mixed-up member order or
#: state layout shows as errors at least the distance of the closest two initial states
#: (printed; about 1e-5 for 1000 members spread over 0.02 × 0.02 rad), mostly 1e-3 to 1.
ENSEMBLE_TOLERANCE = 1e-6
EARLY = 2.0
REFERENCE_MEMBERS = 100
TARGET_RHS2 = 2.0
TARGET_DRIFT = 1e-9
TARGET_REFRESH_MS = 100.0


# --- the reference implementations -----------------------------------------------------


def hand_rhs(m1, m2, l1, l2, g, *, tolist=True):
    """The closed-form double pendulum dy/dt, on Python floats, returned as a numpy array.

    φ̈1 = (−g(2m1 + m2) sin φ1 − m2 g sin(φ1 − 2φ2) − 2 sin Δ m2 (φ̇2² l2 + φ̇1² l1 cos Δ))
          / (2 l1 (m1 + m2 sin² Δ)),
    φ̈2 = 2 sin Δ (φ̇1² l1 (m1 + m2) + g (m1 + m2) cos φ1 + φ̇2² l2 m2 cos Δ)
          / (2 l2 (m1 + m2 sin² Δ)),   Δ = φ1 − φ2.
    ``tolist=False``: the state is unpacked from the numpy array itself (numpy scalars).
    """
    M = m1 + m2

    def accelerations(p1, p2, w1, w2):
        d = p1 - p2
        s, c = math.sin(d), math.cos(d)
        den = 2 * (m1 + m2 * s * s)
        a1 = (
            -g * (m1 + M) * math.sin(p1)
            - m2 * g * math.sin(p1 - 2 * p2)
            - 2 * s * m2 * (w2 * w2 * l2 + w1 * w1 * l1 * c)
        ) / (l1 * den)
        a2 = 2 * s * (w1 * w1 * l1 * M + g * M * math.cos(p1) + w2 * w2 * l2 * m2 * c) / (l2 * den)
        return a1, a2

    if tolist:

        def rhs(t, y):
            p1, p2, w1, w2 = y.tolist()
            return np.array([w1, w2, *accelerations(p1, p2, w1, w2)])

    else:

        def rhs(t, y):
            p1, p2, w1, w2 = y
            return np.array([w1, w2, *accelerations(p1, p2, w1, w2)])

    return rhs


def lagranges_method(n: int):
    """(LagrangesMethod, equations formed; q(t); parameter symbols), as benchmarks/derivation.py."""
    masses = sp.symbols(f"m1:{n + 1}", positive=True)
    lengths = sp.symbols(f"l1:{n + 1}", positive=True)
    g = sp.Symbol("g", positive=True)
    q = dynamicsymbols(f"q1:{n + 1}")
    N = ReferenceFrame("N")
    origin = Point("O")
    origin.set_vel(N, 0)
    previous, particles = origin, []
    for i, (m, l, qi) in enumerate(zip(masses, lengths, q, strict=True), start=1):
        point = previous.locatenew(f"P{i}", l * sp.sin(qi) * N.x + l * sp.cos(qi) * N.y)
        point.set_vel(N, point.pos_from(origin).dt(N))
        particle = Particle(f"Pa{i}", point, m)
        particle.potential_energy = -m * g * point.pos_from(origin).dot(N.y)
        particles.append(particle)
        previous = point
    method = LagrangesMethod(Lagrangian(N, *particles), q)
    method.form_lagranges_equations()
    return method, q, [*masses, *lengths, g]


def plain(exprs, q, x, u):
    """q̇_i → u_i, then q_i → x_i (velocities first, so that q_i inside q̇_i survives)."""
    velocities = {sp.Derivative(c, dynamicsymbols._t): ui for c, ui in zip(q, u, strict=True)}
    return exprs.xreplace(velocities).xreplace(dict(zip(q, x, strict=True)))


def chain_params(n: int, rng=None) -> dict:
    if rng is None:
        masses, lengths = np.ones(n), np.ones(n)
    else:
        masses, lengths = rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 2.0, n)
    out = {f"m{i}": float(masses[i - 1]) for i in range(1, n + 1)}
    out |= {f"l{i}": float(lengths[i - 1]) for i in range(1, n + 1)}
    return out | {"g": G}


def random_state(n: int, rng) -> np.ndarray:
    return np.concatenate([rng.uniform(-np.pi, np.pi, n), rng.uniform(-3.0, 3.0, n)])


def deviation(a, ref) -> float:
    """Largest |a − ref|, relative to |ref| where |ref| > 1."""
    a, ref = np.asarray(a, dtype=float), np.asarray(ref, dtype=float)
    return float(np.max(np.abs(a - ref) / np.maximum(1.0, np.abs(ref))))


def per_call_us(function, y, repeat: int) -> float:
    timer = timeit.Timer("f(0.0, y)", globals={"f": function, "y": y})
    number, _ = timer.autorange()  # at least 0.2 s per repeat
    return 1e6 * statistics.median(timer.repeat(repeat=repeat, number=number)) / number


# --- 1 and 2: right-hand sides -------------------------------------------------------------


def rhs_tables(args, rng, report, setup):
    system2 = double_pendulum()
    start = time.perf_counter()
    model2 = system2.compile(PARAMS2)
    setup.append(f"lagrange_lib double pendulum: derived, code generated {_since(start)}")

    start = time.perf_counter()
    lm2, q2, syms2 = lagranges_method(2)
    x2, u2 = sp.symbols("x1:3", real=True), sp.symbols("u1:3", real=True)
    f_lm2 = sp.lambdify((x2, u2, *syms2), plain(lm2.rhs(), q2, x2, u2), "numpy")
    setup.append(f"LagrangesMethod double pendulum: derived, rhs(), lambdified {_since(start)}")

    def lm2_rhs(values):
        vals = [values[str(p)] for p in syms2]

        def rhs(t, y):
            return f_lm2(y[:2], y[2:], *vals).ravel()

        return rhs

    start = time.perf_counter()
    system8 = n_link_pendulum(LINKS)
    params8 = chain_params(LINKS)
    model8 = system8.compile(params8)
    setup.append(f"lagrange_lib {LINKS}-link pendulum: derived, code generated {_since(start)}")
    start = time.perf_counter()
    lm8, q8, syms8 = lagranges_method(LINKS)
    x8 = sp.symbols(f"x1:{LINKS + 1}", real=True)
    u8 = sp.symbols(f"u1:{LINKS + 1}", real=True)
    M8, F8 = plain(lm8.mass_matrix, q8, x8, u8), plain(lm8.forcing, q8, x8, u8)
    derived = _since(start)
    start = time.perf_counter()
    f_lm8 = sp.lambdify((x8, u8, syms8), (M8, F8), "numpy", cse=True)
    setup.append(
        f"LagrangesMethod {LINKS}-link pendulum: derived {derived}, "
        f"lambdified (cse=True) {_since(start)}"
    )

    def lm8_rhs(values):
        vals = [values[str(p)] for p in syms8]

        def rhs(t, y):
            M, F = f_lm8(y[:LINKS], y[LINKS:], vals)
            return np.concatenate([y[LINKS:], np.linalg.solve(M, F).ravel()])

        return rhs

    # Agreement at random parameters and states.
    worst = dict.fromkeys(("hand", "hand_np", "lm2", "lm8"), 0.0)
    for _ in range(args.states):
        values = chain_params(2, rng)
        p = [values[k] for k in ("m1", "m2", "l1", "l2", "g")]
        y = random_state(2, rng)
        expected = system2.compile(values).rhs(0.0, y)
        for key, f in (
            ("hand", hand_rhs(*p)),
            ("hand_np", hand_rhs(*p, tolist=False)),
            ("lm2", lm2_rhs(values)),
        ):
            worst[key] = max(worst[key], deviation(f(0.0, y), expected))
        values8 = chain_params(LINKS, rng)
        y8 = random_state(LINKS, rng)
        expected8 = system8.compile(values8).rhs(0.0, y8)
        worst["lm8"] = max(worst["lm8"], deviation(lm8_rhs(values8)(0.0, y8), expected8))
    tolerance = {"hand": TOL_2, "hand_np": TOL_2, "lm2": TOL_2, "lm8": TOL_8}
    ok = {key: worst[key] <= tolerance[key] for key in worst}

    gen2, gen8 = model2.functions["rhs"], model8.functions["rhs"]
    p2 = [PARAMS2[k] for k in ("m1", "m2", "l1", "l2", "g")]
    rows2 = [
        ("lagrange_lib model.rhs(0.0, y)", model2.rhs, None),
        ("  (info) generated code as simulate calls it", lambda t, y: gen2(t, y.tolist()), ""),
        ("hand-written: y.tolist(), returns ndarray", hand_rhs(*p2), "hand"),
        ("  (info) hand-written: unpacks ndarray y", hand_rhs(*p2, tolist=False), "hand_np"),
        ("LagrangesMethod.rhs() lambdified", lm2_rhs(PARAMS2), "lm2"),
    ]
    rows8 = [
        ("lagrange_lib model.rhs(0.0, y)", model8.rhs, None),
        ("  (info) generated code as simulate calls it", lambda t, y: gen8(t, y.tolist()), ""),
        ("LM: lambdify (M, F), cse=True; linalg.solve", lm8_rhs(params8), "lm8"),
    ]
    y2 = np.array([0.3, -0.7, 1.1, -0.4])
    y8 = random_state(LINKS, np.random.default_rng(1))
    times2 = [per_call_us(f, y2, args.repeat) for _, f, _ in rows2]
    times8 = [per_call_us(f, y8, args.repeat) for _, f, _ in rows8]

    header = f"{'right-hand side':<47}{'µs/call':>9}{'ratio':>8}{'max dev':>11}  check"
    for title, rows, times, base in (
        ("1. double pendulum; ratio to the hand-written function", rows2, times2, times2[2]),
        (f"2. {LINKS}-link pendulum; ratio to lagrange_lib", rows8, times8, times8[0]),
    ):
        print(title)
        print(header)
        print("-" * len(header))
        for (label, _, key), us in zip(rows, times, strict=True):
            if key is None or key == "":
                dev, check = ("reference" if key is None else "same code"), ""
            else:
                dev, check = f"{worst[key]:.1e}", ("ok" if ok[key] else "MISMATCH")
            print(f"{label:<47}{us:>9.2f}{us / base:>8.2f}{dev:>11}  {check}")
        print()
    print(
        f"   (max dev: against lagrange_lib at {args.states} random states; tolerance "
        f"{TOL_2:.0e} for 2 links, {TOL_8:.0e} for {LINKS})"
    )
    print()
    ratio2 = times2[0] / times2[2]
    speed8 = times8[2] / times8[0]
    report.append(
        (
            f"double-pendulum rhs: lagrange_lib / hand-written = {ratio2:.2f}x "
            f"(target <= {TARGET_RHS2:.0f}x)",
            ratio2 <= TARGET_RHS2,
        )
    )
    report.append(
        (
            f"{LINKS}-link rhs: (LagrangesMethod lambdify + solve) / lagrange_lib = {speed8:.2f}x "
            "(target > 1x)",
            speed8 > 1.0,
        )
    )
    return all(ok.values()), system2, times2[1]


def _since(start: float) -> str:
    return f"in {time.perf_counter() - start:.2f} s"


# --- 3: a trajectory ---------------------------------------------------------------------


def trajectory_section(system2, rhs_us: float, report) -> bool:
    y0 = [math.pi / 2, math.pi / 2, 0.0, 0.0]
    walls, run = [], None
    for _ in range(3):
        start = time.perf_counter()
        run = system2.simulate(PARAMS2, y0, (0.0, 20.0))
        walls.append(time.perf_counter() - start)
    wall = statistics.median(walls)
    in_rhs = run.nfev * rhs_us * 1e-6
    print("3. double pendulum, 20 s from φ1 = φ2 = π/2 at rest, simulate's defaults")
    print(f"   (DOP853, rtol = atol = 1e-11, dense output; {len(run.t)} output points)")
    print(
        f"   wall {1000 * wall:.1f} ms (median of 3)   nfev {run.nfev}   "
        f"{1e6 * wall / run.nfev:.2f} µs per evaluation, everything included"
    )
    print(
        f"   of which in the generated rhs ≈ nfev × {rhs_us:.2f} µs = {1000 * in_rhs:.1f} ms "
        f"({100 * in_rhs / wall:.0f} %)"
    )
    print(f"   energy drift {run.energy_drift:.2e}")
    print()
    report.append(
        (
            f"energy drift over 20 s = {run.energy_drift:.2e} "
            f"(target < {TARGET_DRIFT:.0e}; {run.energy_drift / TARGET_DRIFT:.3f} of it)",
            run.energy_drift < TARGET_DRIFT,
        )
    )
    return bool(np.isfinite(run.energy_drift)) and run.nfev > 0


# --- 4: the explorer ----------------------------------------------------------------------


KERNEL_CODE = """
import json, statistics, time
import matplotlib
from IPython.core.pylabtools import print_figure
from lagrange_lib.catalogue import double_pendulum
from lagrange_lib.widgets import explore
ex = explore(double_pendulum(), {params!r}, {{"phi1": 1.0, "phi2": 0.5}})
seconds, counted = [], True
for i in range({changes}):
    before = ex.refreshes
    ex.sliders["phi1"].value = 1.0 + 0.05 * (i + 1)
    counted = counted and ex.refreshes == before + 1
    seconds.append(ex.last_refresh_seconds)
png = []
for _ in range(5):
    start = time.perf_counter()
    print_figure(ex._figure, "png", bbox_inches="tight")
    png.append(time.perf_counter() - start)
RESULT = json.dumps({{
    "backend": matplotlib.get_backend(), "canvas": type(ex._figure.canvas).__name__,
    "seconds": seconds, "counted": counted, "png": statistics.median(png),
}})
"""


def in_kernel(changes: int):
    """The explorer's refreshes in a fresh Jupyter kernel: a dict, or the reason it failed."""
    try:
        from jupyter_client.manager import start_new_kernel
    except ImportError as exc:
        return f"no jupyter_client ({exc})"
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}  # the kernel's own backend
    km = kc = None
    try:
        km, kc = start_new_kernel(
            kernel_name="python3", env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        reply = kc.execute_interactive(
            KERNEL_CODE.format(params=PARAMS2, changes=changes),
            timeout=300,
            output_hook=lambda msg: None,
            user_expressions={"result": "RESULT"},
        )
        content = reply["content"]
        if content["status"] != "ok":
            return f"the kernel raised {content.get('ename')}: {content.get('evalue')}"
        text = content["user_expressions"]["result"]["data"]["text/plain"]
        return json.loads(ast.literal_eval(text))
    except Exception as exc:  # a benchmark's optional part: report, do not crash
        return f"{type(exc).__name__}: {exc}"
    finally:
        if kc is not None:
            kc.stop_channels()
        if km is not None:
            km.shutdown_kernel(now=True)


def explorer_section(system2, changes: int, kernel: bool, report) -> bool:
    with contextlib.redirect_stdout(io.StringIO()):  # without a kernel, display() prints
        start = time.perf_counter()
        ex = explore(system2, PARAMS2, {"phi1": 1.0, "phi2": 0.5})
        t_build = time.perf_counter() - start
        seconds, counted = [], True
        for i in range(changes):
            before = ex.refreshes
            ex.sliders["phi1"].value = 1.0 + 0.05 * (i + 1)
            counted &= ex.refreshes == before + 1
            seconds.append(ex.last_refresh_seconds)
        samples = np.linspace(*ex.t_span, ex.samples)
        integrate, png, run = [], [], None
        for _ in range(5):
            start = time.perf_counter()
            run = simulate(
                ex.model, ex.initial, ex.t_span, t_eval=samples, rtol=ex.rtol, atol=ex.atol
            )
            integrate.append(time.perf_counter() - start)
            start = time.perf_counter()
            print_figure(ex._figure, "png", bbox_inches="tight")
            png.append(time.perf_counter() - start)
    canvas = type(ex._figure.canvas).__name__
    print(
        f"4. explorer refresh, {changes} changes of φ1 (t_span {ex.t_span}, "
        f"{ex.samples} samples, rtol = atol = {ex.rtol:g})"
    )
    print(f"{'':3}{'where':<44}{'median ms':>10}{'min':>7}{'max':>7}  one refresh per change")
    rows = [("(a) here: Agg backend, no kernel", seconds, counted)]
    kernel_result = in_kernel(changes) if kernel else "skipped (--no-kernel)"
    if isinstance(kernel_result, dict):
        rows.append(
            (
                "(b) Jupyter kernel, inline backend",
                kernel_result["seconds"],
                kernel_result["counted"],
            )
        )
        counted &= kernel_result["counted"]
    for label, values, ok in rows:
        ms = [1000 * v for v in values]
        print(
            f"{'':3}{label:<44}{statistics.median(ms):>10.1f}{min(ms):>7.1f}{max(ms):>7.1f}  "
            f"{'ok' if ok else 'NO'}"
        )
    if not isinstance(kernel_result, dict):
        print(f"   (b) Jupyter kernel: {kernel_result}")
    print(f"   (a) per change, ms: {' '.join(f'{1000 * v:.0f}' for v in seconds)}")
    if isinstance(kernel_result, dict):
        per_change = " ".join(f"{1000 * v:.0f}" for v in kernel_result["seconds"])
        print(f"   (b) per change, ms: {per_change}")
        print(f"   (b) figure canvas {kernel_result['canvas']}, backend {kernel_result['backend']}")
        print(
            f"   (b) PNG as displayed there (print_figure, median of 5) "
            f"{1000 * kernel_result['png']:.1f} ms"
        )
    print(f"   (a) figure canvas {canvas}")
    print(f"   (a) explorer built, first refresh included, in {t_build:.2f} s")
    print(
        f"   (a) parts, median of 5: integration {1000 * statistics.median(integrate):.1f} ms "
        f"({run.nfev} evaluations); PNG as IPython displays it "
        f"{1000 * statistics.median(png):.1f} ms (not part of (a))"
    )
    print()
    for label, values, _ in rows:
        median_ms = 1000 * statistics.median(values)
        report.append(
            (
                f"explorer refresh median, {label[4:]} = {median_ms:.1f} ms "
                f"(target < {TARGET_REFRESH_MS:.0f} ms; {median_ms / TARGET_REFRESH_MS:.2f} of it)",
                median_ms < TARGET_REFRESH_MS,
            )
        )
    return counted


# --- 5: an ensemble -----------------------------------------------------------------------


def ensemble_section(system2, members: int, budget: float, rng, report) -> bool:
    Y0 = np.zeros((members, 4))
    Y0[:, :2] = math.pi / 2 + rng.uniform(-0.01, 0.01, (members, 2))
    t_eval = np.linspace(0.0, 10.0, 201)
    span = (0.0, 10.0)
    start = time.perf_counter()
    t, Y = system2.simulate_ensemble(PARAMS2, Y0, span, t_eval=t_eval)
    t_ensemble = time.perf_counter() - start
    start = time.perf_counter()
    _, Y11 = system2.simulate_ensemble(PARAMS2, Y0, span, t_eval=t_eval, rtol=1e-11, atol=1e-11)
    t_ensemble11 = time.perf_counter() - start

    runs, start, scaled = [], time.perf_counter(), False
    for i in range(members):
        if i == 100 and (time.perf_counter() - start) * members / 100 > budget:
            scaled = True
            break
        runs.append(system2.simulate(PARAMS2, Y0[i], span, t_eval=t_eval).y)
    done = len(runs)
    t_done = time.perf_counter() - start
    t_separate = t_done * members / done
    separate = np.stack(runs)  # (done, 4, m)
    reference = np.stack(
        [
            system2.simulate(PARAMS2, Y0[i], span, t_eval=t_eval, rtol=1e-9, atol=1e-9).y
            for i in range(min(REFERENCE_MEMBERS, done))
        ]
    )
    early = t <= EARLY + 1e-12

    def gaps(A):
        d = np.abs(A - separate[: len(A)])
        return float(np.max(d[..., early])), float(np.max(d[..., -1]))

    comparisons = [
        ("ensemble 1e-9 vs separate 1e-11", done, gaps(Y[:done]), 0),
        ("ensemble 1e-11 vs separate 1e-11", done, gaps(Y11[:done]), 1),
        ("(scale) separate 1e-9 vs separate 1e-11", len(reference), gaps(reference), None),
    ]
    ok = bool(np.allclose(t, t_eval))
    angles = Y0[:, :2]
    distance = np.sqrt(((angles[:, None, :] - angles[None, :, :]) ** 2).sum(axis=-1))
    closest = float(np.min(distance[np.triu_indices(members, 1)]))
    print(f"5. ensemble of {members} double pendulums over 10 s ({len(t_eval)} output times)")
    print(f"{'':3}{'method':<54}{'wall (s)':>9}{'ratio':>8}")
    label = f"{members} x simulate (rtol = atol = 1e-11)"
    if scaled:
        label += f": {done} run, time x {members / done:g}"
    for name, wall in (
        ("simulate_ensemble (its default rtol = atol = 1e-9)", t_ensemble),
        (label, t_separate),
        ("  (info) simulate_ensemble, rtol = atol = 1e-11", t_ensemble11),
    ):
        print(f"{'':3}{name:<54}{wall:>9.2f}{wall / t_ensemble:>8.1f}")
    if scaled:
        print(
            f"   ({done} separate calls took {t_done:.1f} s; all {members} would exceed "
            f"--separate-budget {budget:g} s, so their time is scaled by {members / done:g})"
        )
    print(
        f"{'':3}{'max |Δ| over members and state components':<44}{'members':>8}"
        f"{'t <= 2 s':>10}{'t = 10 s':>10}  check (to {ENSEMBLE_TOLERANCE:.0e})"
    )
    for name, count, values, checked in comparisons:
        if checked is None:
            verdict = "none: scale of a 1e-9 integration"
        else:
            good = values[checked] <= ENSEMBLE_TOLERANCE
            ok &= good
            verdict = (
                f"{'ok' if good else 'MISMATCH'} at {'t <= 2 s' if checked == 0 else 't = 10 s'}"
            )
        print(f"{'':3}{name:<44}{count:>8}{values[0]:>10.1e}{values[1]:>10.1e}  {verdict}")
    print(
        f"   (closest two initial states {closest:.1e} apart: a mixed-up member order would "
        f"show above the tolerance{'' if closest > ENSEMBLE_TOLERANCE else ' - NOT here'})"
    )
    print()
    report.append(
        (
            f"ensemble: simulate_ensemble {t_separate / t_ensemble:.0f}x faster than {members} "
            f"separate simulate calls{' (scaled from ' + str(done) + ')' if scaled else ''}; "
            "no target",
            None,
        )
    )
    return ok


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="timeit repeats (default 7)")
    parser.add_argument(
        "--states", type=int, default=200, help="random states of the rhs checks (default 200)"
    )
    parser.add_argument("--changes", type=int, default=10, help="slider changes (default 10)")
    parser.add_argument("--members", type=int, default=1000, help="ensemble size (default 1000)")
    parser.add_argument(
        "--separate-budget",
        type=float,
        default=120.0,
        help="seconds allowed for the separate runs before scaling from 100 (default 120)",
    )
    parser.add_argument(
        "--no-kernel", action="store_true", help="skip the explorer in a Jupyter kernel"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the random states")
    args = parser.parse_args()
    if args.members < 100:
        parser.error("--members must be at least 100")
    rng = np.random.default_rng(args.seed)
    run_start = time.perf_counter()
    report, setup = [], []

    ok_rhs, system2, rhs_us = rhs_tables(args, rng, report, setup)
    ok_traj = trajectory_section(system2, rhs_us, report)
    ok_explorer = explorer_section(system2, args.changes, not args.no_kernel, report)
    ok_ensemble = ensemble_section(system2, args.members, args.separate_budget, rng, report)

    print("set-up, not timed above:")
    for line in setup:
        print(f"   {line}")
    print()
    for text, met in report:
        status = "info" if met is None else ("met" if met else "NOT met")
        print(f"{status:>8}: {text}")
    checks = {
        "rhs agreement": ok_rhs,
        "trajectory": ok_traj,
        "one refresh per slider change": ok_explorer,
        "ensemble agreement": ok_ensemble,
    }
    failed = [name for name, ok in checks.items() if not ok]
    print(f"total run time {time.perf_counter() - run_start:.1f} s")
    if failed:
        print(f"CHECK FAILED: {', '.join(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
