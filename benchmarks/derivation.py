"""Derive the n-link planar pendulum with lagrange_lib and with sympy's LagrangesMethod.

Run by hand from the project root with the project's environment:

    .venv/bin/python benchmarks/derivation.py [--max-n N] [--lm-max-n N] [--seed S]

For n = 2 … max-n (default 10) the equations of motion M q̈ = F of a chain of n
point masses on massless rods (angles from the downward vertical, y axis pointing
down, U = −Σ m_i g y_i) are derived twice:

* lagrange_lib: ``n_link_pendulum(n).equations_of_motion``, building the System
  included;
* sympy.physics.mechanics, written the way a sympy user would: dynamicsymbols, a
  ReferenceFrame, Points, Particles with their potential energy, ``Lagrangian``,
  ``LagrangesMethod.form_lagranges_equations()``, then ``mass_matrix`` and ``forcing``.

Before each timed derivation sympy's global cache and the lru_cache of
``lagrange_lib.equations.tidy`` are cleared, so neither method profits from earlier
work; both are also run once at n = 2, untimed, before the table, so that one-time
imports do not land on its first row. The table gives, per n, both wall times
(time.perf_counter) and their ratio (LagrangesMethod / lagrange_lib), the size
count_ops(M) + count_ops(F) of both results and its ratio, and a correctness check:
at 3 random states (masses and lengths in [0.5, 2], g = 9.81, angles in [−π, π],
velocities in [−2, 2]) both systems M q̈ = F are solved with numpy and the largest
difference of q̈ is shown ("ok" if below 1e-9). Sizes are counted, and numbers
evaluated via lambdify, on the expressions with the coordinates and their velocities
replaced by plain symbols; none of that is timed.

LagrangesMethod is skipped above --lm-max-n, and for every n after one whose
derivation took more than 120 s. The last line reports the ratios at n = 6 against
the targets "at least 5x faster and 5x smaller than LagrangesMethod". The script
exits with status 1 if any check found a mismatch.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
import sympy as sp
from sympy.core.cache import clear_cache
from sympy.physics.mechanics import (
    LagrangesMethod,
    Lagrangian,
    Particle,
    Point,
    ReferenceFrame,
    dynamicsymbols,
)

from lagrange_lib import t
from lagrange_lib.catalogue import n_link_pendulum
from lagrange_lib.equations import tidy

TOLERANCE = 1e-9
LM_SLOW = 120.0  # seconds for one n after which larger n are skipped for LagrangesMethod
STATES = 3
TARGET_N = 6
TARGET_RATIO = 5.0


def parameters(n: int):
    """The symbols lagrange_lib's catalogue uses: masses, lengths and g."""
    masses = sp.symbols(f"m1:{n + 1}", positive=True)
    lengths = sp.symbols(f"l1:{n + 1}", positive=True)
    return masses, lengths, sp.Symbol("g", positive=True)


def derive_ours(n: int):
    """(seconds, M, F, coordinates) from lagrange_lib, building the System included."""
    clear_cache()
    tidy.cache_clear()
    start = time.perf_counter()
    system = n_link_pendulum(n)
    M, F = system.equations_of_motion
    return time.perf_counter() - start, M, F, system.coordinates


def derive_lm(n: int):
    """(seconds, M, F, q) from sympy.physics.mechanics.LagrangesMethod."""
    clear_cache()
    tidy.cache_clear()
    start = time.perf_counter()
    masses, lengths, g = parameters(n)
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
    L = Lagrangian(N, *particles)
    method = LagrangesMethod(L, q)
    method.form_lagranges_equations()
    M, F = method.mass_matrix, method.forcing
    return time.perf_counter() - start, M, F, q


def plain(M: sp.Matrix, F: sp.Matrix, coords, time_symbol, x, u):
    """M and F with q̇_i → u_i and q_i → x_i (velocities first, so that q_i in q̇_i survives)."""
    velocities = {sp.Derivative(c, time_symbol): ui for c, ui in zip(coords, u, strict=True)}
    positions = dict(zip(coords, x, strict=True))
    return tuple(A.xreplace(velocities).xreplace(positions) for A in (M, F))


def size(M: sp.Matrix, F: sp.Matrix) -> int:
    return int(sum(sp.count_ops(e) for e in (*M, *F)))


def numeric(M: sp.Matrix, F: sp.Matrix, args):
    """A function of (params, x, u) returning q̈ from M q̈ = F."""
    fM = sp.lambdify(args, M, "numpy")
    fF = sp.lambdify(args, F, "numpy")

    def accelerations(*values):
        A = np.asarray(fM(*values), dtype=float)
        b = np.asarray(fF(*values), dtype=float).reshape(-1)
        return np.linalg.solve(A, b)

    return accelerations


def random_states(n: int, rng: np.random.Generator):
    for _ in range(STATES):
        params = [*rng.uniform(0.5, 2.0, n), *rng.uniform(0.5, 2.0, n), 9.81]
        yield params, rng.uniform(-np.pi, np.pi, n), rng.uniform(-2.0, 2.0, n)


def fmt(value, spec: str, width: int) -> str:
    return f"{'—' if value is None else format(value, spec):>{width}}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-n", type=int, default=10, help="largest n (default 10)")
    parser.add_argument(
        "--lm-max-n", type=int, default=10, help="largest n for LagrangesMethod (default 10)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the random states")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    run_start = time.perf_counter()
    derive_ours(2), derive_lm(2)  # untimed warm-up: one-time imports and set-up of both

    header = (
        f"{'n':>3}{'ours (s)':>11}{'LM (s)':>11}{'LM/ours':>9}"
        f"{'ops ours':>10}{'ops LM':>10}{'LM/ours':>9}{'max |Δq̈|':>11}  check"
    )
    print(header)
    print("-" * len(header))
    notes, results, mismatch = [], {}, False
    lm_limit = args.lm_max_n
    for n in range(2, args.max_n + 1):
        masses, lengths, _ = parameters(n)
        x = sp.symbols(f"x1:{n + 1}", real=True)
        u = sp.symbols(f"u1:{n + 1}", real=True)
        lam_args = ([*masses, *lengths, sp.Symbol("g", positive=True)], x, u)

        t_ours, M, F, coords = derive_ours(n)
        M_ours, F_ours = plain(M, F, coords, t, x, u)
        ops_ours = size(M_ours, F_ours)
        row = {"ours": t_ours, "ops_ours": ops_ours}

        if n <= lm_limit:
            t_lm, M, F, q = derive_lm(n)
            M_lm, F_lm = plain(M, F, q, dynamicsymbols._t, x, u)
            ops_lm = size(M_lm, F_lm)
            row.update(lm=t_lm, ops_lm=ops_lm)
            ours_qdd, lm_qdd = numeric(M_ours, F_ours, lam_args), numeric(M_lm, F_lm, lam_args)
            diff = max(
                float(np.max(np.abs(ours_qdd(*state) - lm_qdd(*state))))
                for state in random_states(n, rng)
            )
            row["diff"] = diff
            if not diff < TOLERANCE:
                mismatch = True
            if t_lm > LM_SLOW and n < args.max_n:
                lm_limit = n
                notes.append(
                    f"LagrangesMethod took {t_lm:.0f} s at n = {n} (> {LM_SLOW:.0f} s): "
                    f"skipped for n > {n}."
                )
        results[n] = row

        lm, ops_lm, diff = row.get("lm"), row.get("ops_lm"), row.get("diff")
        check = "—" if diff is None else ("ok" if diff < TOLERANCE else "MISMATCH")
        print(
            f"{n:>3}{fmt(t_ours, '.3f', 11)}{fmt(lm, '.3f', 11)}"
            f"{fmt(None if lm is None else lm / t_ours, '.1f', 9)}"
            f"{fmt(ops_ours, 'd', 10)}{fmt(ops_lm, 'd', 10)}"
            f"{fmt(None if ops_lm is None else ops_lm / ops_ours, '.1f', 9)}"
            f"{fmt(diff, '.1e', 11)}  {check}",
            flush=True,
        )

    if args.lm_max_n < args.max_n:
        notes.insert(0, f"LagrangesMethod skipped for n > {args.lm_max_n} (--lm-max-n).")
    for note in notes:
        print(note)

    row = results.get(TARGET_N, {})
    if "lm" in row:
        speed, smaller = row["lm"] / row["ours"], row["ops_lm"] / row["ops_ours"]
        met = speed >= TARGET_RATIO and smaller >= TARGET_RATIO
        print(
            f"n = {TARGET_N}: {speed:.1f}x faster, {smaller:.1f}x smaller than LagrangesMethod; "
            f"target (at least {TARGET_RATIO:.0f}x faster and {TARGET_RATIO:.0f}x smaller): "
            f"{'met' if met else 'NOT met'}"
        )
    else:
        print(f"n = {TARGET_N}: not compared (needs --max-n and --lm-max-n of at least {TARGET_N})")
    print(f"total run time {time.perf_counter() - run_start:.1f} s")
    if mismatch:
        print("MISMATCH: lagrange_lib and LagrangesMethod disagree (see the table).")
    return 1 if mismatch else 0


if __name__ == "__main__":
    sys.exit(main())
