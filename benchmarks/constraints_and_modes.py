"""Multipliers and normal modes: lagrange_lib against sympy's LagrangesMethod, side by side.

Run by hand from the project root with the project's environment:

    .venv/bin/python benchmarks/constraints_and_modes.py [--max-n N] [--seed S]

Two tables, both timed with time.perf_counter after sympy's cache and the lru_cache of
``lagrange_lib._simplify.tidy`` are cleared (and after one untimed warm-up of each method):

1. **Non-holonomic systems**, the knife edge (a skate of two masses m/2 at ±a along the blade)
   and the vertical rolling coin (a ring of radius R, four masses m/4): q̈ and the multipliers
   λ as expressions of the state.
   * lagrange_lib: ``System(..., constraints=[...])`` built, then ``accelerations`` (q̈ and λ).
   * LagrangesMethod, written the way a sympy user would from the same particles: a
     ReferenceFrame, Points, Particles, ``Lagrangian``, ``LagrangesMethod`` with
     ``nonhol_coneqs``, ``form_lagranges_equations``, then ``rhs()`` (q̇, q̈ and λ together).
   The column "LM, L by hand" times LagrangesMethod given the Lagrangian already written
   out (its cheapest path, less work than ours: no particles), with its ratio to ours.
   Size is count_ops of q̈ and λ together. Check: both agree at 5 random states on the
   constraints to 1e-9.

2. **Normal modes of the n-link pendulum** (n = 2 … max-n) about the hanging equilibrium,
   from nothing to the frequencies, masses and lengths random in [0.5, 2], g = 9.81.
   * lagrange_lib: ``n_link_pendulum(n).normal_modes(values, zeros)``.
   * LagrangesMethod: frames, points and particles, ``form_lagranges_equations``,
     ``linearize(A_and_B=True)`` at q = q̇ = 0, numbers substituted into A, the frequencies
     |Im| of its eigenvalues.
   Check: the frequencies agree to 1e-9 relative. LagrangesMethod is skipped for the n after
   one that took more than 120 s.

The last lines report the ratios against the target "at least 5x faster" for the knife edge,
the coin and n = 8 (or the largest n run). The script exits with status 1 on a mismatch.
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
    Point,
    ReferenceFrame,
    dynamicsymbols,
)
from sympy.physics.mechanics import Particle as MechanicsParticle

from lagrange_lib import Particle, System, coordinates, t
from lagrange_lib._simplify import tidy
from lagrange_lib.catalogue import n_link_pendulum

TOLERANCE = 1e-9
LM_SLOW = 120.0
TARGET = 5.0
m, a, R = sp.symbols("m a R", positive=True)


def fresh():
    clear_cache()
    tidy.cache_clear()


# --- the two non-holonomic systems, each written twice ----------------------------------------


def knife_edge_ours():
    x, y, th = coordinates("x y theta")
    blade = sp.Matrix([sp.cos(th), sp.sin(th)])
    contact = sp.Matrix([x, y])
    particles = [Particle(m / 2, contact + a * blade), Particle(m / 2, contact - a * blade)]
    slip = sp.sin(th) * x.diff(t) - sp.cos(th) * y.diff(t)
    system = System(particles, (x, y, th), constraints=[slip])
    return system, system.accelerations


def knife_edge_lm():
    x, y, th = dynamicsymbols("x y theta")
    N = ReferenceFrame("N")
    blade = N.orientnew("B", "Axis", [th, N.z])
    origin = Point("O")
    origin.set_vel(N, 0)
    contact = origin.locatenew("C", x * N.x + y * N.y)
    particles = []
    for k, side in enumerate((1, -1)):
        point = contact.locatenew(f"P{k}", side * a * blade.x)
        point.set_vel(N, point.pos_from(origin).dt(N))
        particles.append(MechanicsParticle(f"p{k}", point, m / 2))
    slip = sp.sin(th) * x.diff() - sp.cos(th) * y.diff()
    method = LagrangesMethod(Lagrangian(N, *particles), [x, y, th], nonhol_coneqs=[slip])
    method.form_lagranges_equations()
    return method, method.rhs()


def knife_edge_lm_by_hand():
    """LagrangesMethod given the Lagrangian written by hand: its cheapest path."""
    x, y, th = dynamicsymbols("x y theta")
    L = m * (x.diff() ** 2 + y.diff() ** 2) / 2 + m * a**2 * th.diff() ** 2 / 2
    slip = sp.sin(th) * x.diff() - sp.cos(th) * y.diff()
    method = LagrangesMethod(L, [x, y, th], nonhol_coneqs=[slip])
    method.form_lagranges_equations()
    return method, method.rhs()


def coin_ours():
    x, y, th, ph = coordinates("x y theta phi")
    centre = sp.Matrix([x, y, R])
    along = sp.Matrix([sp.cos(th), sp.sin(th), 0])
    up = sp.Matrix([0, 0, 1])
    rim = [
        centre + R * (sp.cos(ph + k * sp.pi / 2) * along + sp.sin(ph + k * sp.pi / 2) * up)
        for k in range(4)
    ]
    rolling = [x.diff(t) + R * sp.cos(th) * ph.diff(t), y.diff(t) + R * sp.sin(th) * ph.diff(t)]
    system = System([Particle(m / 4, p) for p in rim], (x, y, th, ph), constraints=rolling)
    return system, system.accelerations


def coin_lm():
    x, y, th, ph = dynamicsymbols("x y theta phi")
    N = ReferenceFrame("N")
    heading = N.orientnew("H", "Axis", [th, N.z])
    origin = Point("O")
    origin.set_vel(N, 0)
    centre = origin.locatenew("C", x * N.x + y * N.y + R * N.z)
    particles = []
    for k in range(4):
        angle = ph + k * sp.pi / 2
        point = centre.locatenew(f"P{k}", R * sp.cos(angle) * heading.x + R * sp.sin(angle) * N.z)
        point.set_vel(N, point.pos_from(origin).dt(N))
        particles.append(MechanicsParticle(f"p{k}", point, m / 4))
    rolling = [x.diff() + R * sp.cos(th) * ph.diff(), y.diff() + R * sp.sin(th) * ph.diff()]
    method = LagrangesMethod(Lagrangian(N, *particles), [x, y, th, ph], nonhol_coneqs=rolling)
    method.form_lagranges_equations()
    return method, method.rhs()


def coin_lm_by_hand():
    """LagrangesMethod given the Lagrangian of the ring written by hand."""
    x, y, th, ph = dynamicsymbols("x y theta phi")
    L = m * (x.diff() ** 2 + y.diff() ** 2) / 2 + m * R**2 / 4 * th.diff() ** 2
    L += m * R**2 / 2 * ph.diff() ** 2
    rolling = [x.diff() + R * sp.cos(th) * ph.diff(), y.diff() + R * sp.sin(th) * ph.diff()]
    method = LagrangesMethod(L, [x, y, th, ph], nonhol_coneqs=rolling)
    method.form_lagranges_equations()
    return method, method.rhs()


def timed(build):
    fresh()
    start = time.perf_counter()
    out = build()
    return time.perf_counter() - start, out


def compare_nonholonomic(name, ours, lm, by_hand, rng) -> tuple[dict, bool]:
    t_ours, (system, acc) = timed(ours)
    t_lm, (method, rhs) = timed(lm)
    t_hand, _ = timed(by_hand)
    n, k = system.dof, len(system.constraints)
    ours_exprs = [acc[c.diff(t, 2)] for c in system.coordinates] + [
        acc[lam] for lam in system.multipliers
    ]
    lm_exprs = list(rhs[n:])
    # Numbers: both on plain symbols (q, u) with the parameters fixed.
    q = sp.symbols(f"q0:{n}", real=True)
    u = sp.symbols(f"u0:{n}", real=True)
    ours_plain = _plain(ours_exprs, system.coordinates, t, q, u)
    lm_plain = _plain(lm_exprs, method.q, dynamicsymbols._t, q, u)
    values = {m: 1.3, a: 0.4, R: 0.6}
    f_ours = sp.lambdify([q, u], [e.subs(values) for e in ours_plain], "numpy")
    f_lm = sp.lambdify([q, u], [e.subs(values) for e in lm_plain], "numpy")
    A, _ = system.constraint_matrix
    A_plain = sp.lambdify(
        [q], [e.subs(values) for e in _plain(list(A), system.coordinates, t, q, u)]
    )
    worst = 0.0
    for _ in range(5):
        qs = rng.uniform(-2, 2, n)
        us = rng.uniform(-2, 2, n)
        rows = np.array(A_plain(qs), dtype=float).reshape(k, n)
        us[:k] = np.linalg.solve(rows[:, :k], -rows[:, k:] @ us[k:])
        worst = max(worst, float(np.max(np.abs(np.subtract(f_ours(qs, us), f_lm(qs, us))))))
    size_ours = sum(sp.count_ops(e) for e in ours_plain)
    size_lm = sum(sp.count_ops(e) for e in lm_plain)
    row = {"name": name, "ours": t_ours, "lm": t_lm, "hand": t_hand}
    row |= {"ops_ours": size_ours, "ops_lm": size_lm}
    row["diff"] = worst
    return row, worst < TOLERANCE


def _plain(exprs, coords, time_symbol, q, u):
    velocities = {c.diff(time_symbol): ui for c, ui in zip(coords, u, strict=True)}
    positions = dict(zip(coords, q, strict=True))
    return [sp.sympify(e).xreplace(velocities).xreplace(positions) for e in exprs]


# --- normal modes of the n-link chain ----------------------------------------------------------


def modes_ours(n: int, masses, lengths):
    system = n_link_pendulum(n)
    values = {"g": 9.81}
    values |= {f"m{i + 1}": v for i, v in enumerate(masses)}
    values |= {f"l{i + 1}": v for i, v in enumerate(lengths)}
    names = {str(p) for p in system.parameters}
    modes = system.normal_modes({k: v for k, v in values.items() if k in names}, np.zeros(n))
    return modes.frequencies


def modes_lm(n: int, masses, lengths):
    q = dynamicsymbols(f"q1:{n + 1}")
    ms = sp.symbols(f"m1:{n + 1}", positive=True)
    ls = sp.symbols(f"l1:{n + 1}", positive=True)
    g = sp.Symbol("g", positive=True)
    N = ReferenceFrame("N")
    origin = Point("O")
    origin.set_vel(N, 0)
    previous, particles = origin, []
    for i in range(n):
        point = previous.locatenew(f"P{i}", ls[i] * sp.sin(q[i]) * N.x + ls[i] * sp.cos(q[i]) * N.y)
        point.set_vel(N, point.pos_from(origin).dt(N))
        particle = MechanicsParticle(f"p{i}", point, ms[i])
        particle.potential_energy = -ms[i] * g * point.pos_from(origin).dot(N.y)
        particles.append(particle)
        previous = point
    method = LagrangesMethod(Lagrangian(N, *particles), q)
    method.form_lagranges_equations()
    qd = [c.diff() for c in q]
    op = {c: 0 for c in q} | {c: 0 for c in qd}
    A, _, _ = method.linearize(q_ind=q, qd_ind=qd, op_point=op, A_and_B=True)
    numbers = {g: 9.81} | dict(zip(ms, masses, strict=True)) | dict(zip(ls, lengths, strict=True))
    eig = np.linalg.eigvals(np.array(A.subs(numbers).evalf(), dtype=float))
    return np.sort(np.abs(eig.imag))[::2]


def fmt(value, spec: str, width: int) -> str:
    return f"{'—' if value is None else format(value, spec):>{width}}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-n", type=int, default=8, help="largest chain (default 8)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random values")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    run_start = time.perf_counter()
    ok = True
    # Untimed warm-up of every code path.
    knife_edge_ours(), knife_edge_lm(), modes_ours(2, [1, 1], [1, 1]), modes_lm(2, [1, 1], [1, 1])

    header = (
        f"{'system':<14}{'ours (s)':>10}{'LM (s)':>10}{'LM/ours':>9}{'LM, L by hand':>15}"
        f"{'ops ours':>10}{'ops LM':>9}{'max |Δ|':>10}  check"
    )
    print("q̈ and λ of the non-holonomic systems")
    print(header)
    print("-" * len(header))
    ratios = {}
    for name, ours, lm, by_hand in (
        ("knife edge", knife_edge_ours, knife_edge_lm, knife_edge_lm_by_hand),
        ("rolling coin", coin_ours, coin_lm, coin_lm_by_hand),
    ):
        row, good = compare_nonholonomic(name, ours, lm, by_hand, rng)
        ok = ok and good
        ratios[name] = row["lm"] / row["ours"]
        print(
            f"{name:<14}{row['ours']:>10.3f}{row['lm']:>10.3f}{ratios[name]:>9.1f}"
            f"{row['hand']:>9.3f} s{row['hand'] / row['ours']:>4.1f}x"
            f"{row['ops_ours']:>10d}{row['ops_lm']:>9d}{row['diff']:>10.1e}  "
            f"{'ok' if good else 'MISMATCH'}",
            flush=True,
        )

    print()
    print("normal modes of the n-link pendulum, from nothing to the frequencies")
    header = f"{'n':>3}{'ours (s)':>10}{'LM (s)':>10}{'LM/ours':>9}{'max rel Δω':>12}  check"
    print(header)
    print("-" * len(header))
    lm_on, last = True, None
    for n in range(2, args.max_n + 1):
        masses, lengths = rng.uniform(0.5, 2, n), rng.uniform(0.5, 2, n)
        fresh()
        start = time.perf_counter()
        ours = modes_ours(n, masses, lengths)
        t_ours = time.perf_counter() - start
        t_lm = diff = None
        if lm_on:
            fresh()
            start = time.perf_counter()
            theirs = modes_lm(n, masses, lengths)
            t_lm = time.perf_counter() - start
            diff = float(np.max(np.abs(ours - theirs) / theirs))
            ok = ok and diff < TOLERANCE
            lm_on = t_lm < LM_SLOW
            last = n
            ratios[f"modes n = {n}"] = t_lm / t_ours
        check = "—" if diff is None else ("ok" if diff < TOLERANCE else "MISMATCH")
        print(
            f"{n:>3}{t_ours:>10.3f}{fmt(t_lm, '.3f', 10)}"
            f"{fmt(None if t_lm is None else t_lm / t_ours, '.1f', 9)}"
            f"{fmt(diff, '.1e', 12)}  {check}",
            flush=True,
        )

    print()
    for key in ("knife edge", "rolling coin", f"modes n = {last}"):
        if key in ratios:
            verdict = "met" if ratios[key] >= TARGET else "NOT met"
            print(
                f"{key}: {ratios[key]:.1f}x faster than LagrangesMethod "
                f"(target at least {TARGET:.0f}x): {verdict}"
            )
    print(f"total run time {time.perf_counter() - run_start:.1f} s")
    if not ok:
        print("MISMATCH: lagrange_lib and LagrangesMethod disagree (see the tables).")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
