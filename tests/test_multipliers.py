"""Constraints kept with Lagrange multipliers: forces of constraint and non-holonomic systems.

The oracles are independent of the library's multiplier solve: Newton's second law written
by hand (the rod's tension, the normal force of a bead on a fixed and on a turning hoop, the
Atwood machine's six equations), sympy.physics.mechanics' ``LagrangesMethod`` with
``nonhol_coneqs`` (the knife edge, the rolling coin), and the coin's closed-form circle.
"""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
import sympy as sp
from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols

from lagrange_lib import Particle, System, coordinates, t
from lagrange_lib.errors import ConstraintError, LagrangeTypeError, StateError

m, g, l, R, a, omega = sp.symbols("m g l R a omega", positive=True)
rng = np.random.default_rng(2026)


def numeric(expr, values):
    """A number from an expression in q(t), q̇(t), q̈(t) and parameters."""
    values = {k: sp.Float(v) for k, v in values.items()}
    return complex(sp.sympify(expr).xreplace(values).evalf()).real


def state_values(coords, q, qdot, parameters):
    values = {c.diff(t): v for c, v in zip(coords, qdot, strict=True)}
    values |= {c: v for c, v in zip(coords, q, strict=True)}
    return values | parameters


# --- holonomic constraints: the forces the text never shows ---------------------------------


def rod_pendulum():
    r, phi = coordinates("r phi")
    position = sp.Matrix([r * sp.sin(phi), -r * sp.cos(phi)])
    system = System(Particle(m, position), (r, phi), m * g * position[1], constraints=[r - l])
    return system, r, phi


def test_rod_tension_is_minus_q_r_and_matches_newton():
    system, r, phi = rod_pendulum()
    (lam,) = system.multipliers
    acc = system.accelerations
    assert set(acc) == {r.diff(t, 2), phi.diff(t, 2), lam}
    Q_r, Q_phi = system.constraint_forces
    # Newton along the rod (pointing out): m (r̈ − r φ̇²) = −T + m g cos φ with r̈ = 0, r = l.
    tension = m * g * sp.cos(phi) + m * l * phi.diff(t) ** 2
    assert sp.simplify(Q_r.subs(r, l) + tension) == 0
    assert Q_phi == 0  # the rod pulls along itself: no torque about the pivot
    assert sp.simplify(acc[lam] - Q_r) == 0
    # Across the rod Newton gives m l φ̈ = −m g sin φ.
    assert sp.simplify(acc[phi.diff(t, 2)].subs(r, l) + g / l * sp.sin(phi)) == 0
    assert acc[r.diff(t, 2)] == 0


def test_equations_carry_the_multiplier_term():
    system, r, phi = rod_pendulum()
    (lam,) = system.multipliers
    free = System(system.particles, system.coordinates, system.potential)
    a, a_t = system.constraint_matrix
    assert a == sp.Matrix([[1, 0]]) and a_t == sp.Matrix([0])
    for with_lam, without, coeff in zip(system.equations, free.equations, a, strict=True):
        assert sp.expand(with_lam - (without - coeff * lam)) == 0


def test_the_tension_along_a_swing_by_simulation_and_newton():
    system, r, phi = rod_pendulum()
    values = {"m": 0.7, "g": 9.81, "l": 1.3}
    run = system.simulate(values, [1.3, 2.0, 0.0, 0.0], (0, 4), t_eval=np.linspace(0, 4, 81))
    assert run.constraint_drift < 1e-12
    Q_r = sp.lambdify(
        [phi, phi.diff(t)], system.constraint_forces[0].subs(r, 1.3).subs({m: 0.7, g: 9.81})
    )
    tension = -Q_r(run.q[1], run.qdot[1])
    # Newton with energy conservation: l φ̇² = 2 g (cos φ − cos φ₀), T = m g (3 cos φ − 2 cos φ₀).
    expected = 0.7 * 9.81 * (3 * np.cos(run.q[1]) - 2 * np.cos(2.0))
    assert np.allclose(tension, expected, rtol=0, atol=1e-8)


def bead_on_hoop(turning: bool):
    r, theta = coordinates("r theta")
    spin = omega * t if turning else 0
    position = r * sp.Matrix(
        [sp.sin(theta) * sp.cos(spin), sp.sin(theta) * sp.sin(spin), -sp.cos(theta)]
    )
    system = System(Particle(m, position), (r, theta), m * g * position[2], constraints=[r - R])
    return system, r, theta, position


@pytest.mark.parametrize("turning", [False, True], ids=["fixed hoop", "turning hoop"])
def test_normal_force_on_a_bead_matches_newton(turning):
    system, r, theta, position = bead_on_hoop(turning)
    acc = system.accelerations
    # Newton: the constraint force is m a − m g, a the acceleration of the actual motion.
    on_hoop = {r: R}
    motion = position.subs(on_hoop)
    accel = motion.diff(t, 2).subs(theta.diff(t, 2), acc[theta.diff(t, 2)].subs(on_hoop))
    reaction = m * accel - sp.Matrix([0, 0, -m * g])
    e_r = motion / R
    e_theta = motion.diff(theta) / R
    # Along the hoop the reaction vanishes (no friction): Newton's tangential equation.
    assert sp.simplify(reaction.dot(e_theta)) == 0
    # Its radial part is the generalized constraint force Q_r.
    Q_r = system.constraint_forces[0].subs(on_hoop)
    assert sp.simplify(reaction.dot(e_r) - Q_r) == 0
    if not turning:
        closed = -(m * g * sp.cos(theta) + m * R * theta.diff(t) ** 2)
    else:
        closed = -(
            m * g * sp.cos(theta)
            + m * R * theta.diff(t) ** 2
            + m * R * omega**2 * sp.sin(theta) ** 2
        )
    assert sp.simplify(Q_r - closed) == 0


def test_turning_hoop_constraint_does_work_so_h_balance_holds():
    system, r, theta, _ = bead_on_hoop(turning=True)
    values = {"m": 1.0, "g": 9.81, "R": 0.5, "omega": 5.0}
    run = system.simulate(values, [0.5, 0.3, 0.0, 0.0], (0, 10))
    assert run.energy_drift < 1e-9
    assert run.constraint_drift < 1e-10
    # The bead's θ follows the eliminated description θ̈ = sin θ (ω² cos θ − g/R).
    th = run.q[1]
    ref = System(
        Particle(m, system.positions[0].subs(r, R)), (theta,), m * g * (-R * sp.cos(theta))
    )
    ref_run = ref.simulate(values, [0.3, 0.0], (0, 10), t_eval=run.t)
    assert np.allclose(th, ref_run.q[0], rtol=0, atol=1e-8)


def atwood_with_ropes():
    c1, c2, M, m1, m2, m3 = sp.symbols("c1 c2 M m1 m2 m3", positive=True)
    y1, yB, y2, y3 = coordinates("y1 yB y2 y3")
    bodies = [(m1, -1, y1), (M, 1, yB), (m2, sp.Rational(1, 2), y2), (m3, sp.Rational(3, 2), y3)]
    particles = [Particle(mass, sp.Matrix([x, y])) for mass, x, y in bodies]
    U = -g * sp.Add(*[mass * y for mass, _, y in bodies])
    ropes = [y1 + yB - c1, (y2 - yB) + (y3 - yB) - c2]
    system = System(particles, (y1, yB, y2, y3), U, constraints=ropes)
    return system, (y1, yB, y2, y3), (M, m1, m2, m3)


def test_atwood_rope_tensions_match_six_newton_equations():
    system, (y1, yB, y2, y3), (M, m1, m2, m3) = atwood_with_ropes()
    T1, T2 = sp.symbols("T1 T2")
    a1, aB, a2, a3 = sp.symbols("a1 aB a2 a3")
    newton = [  # depths measured downward; each rope pulls up on what hangs from it
        m1 * a1 - (m1 * g - T1),
        M * aB - (M * g - T1 + 2 * T2),
        m2 * a2 - (m2 * g - T2),
        m3 * a3 - (m3 * g - T2),
        a1 + aB,
        a2 + a3 - 2 * aB,
    ]
    (solution,) = sp.solve(newton, [a1, aB, a2, a3, T1, T2], dict=True)
    acc = system.accelerations
    lam1, lam2 = system.multipliers
    for coord, symbol in zip((y1, yB, y2, y3), (a1, aB, a2, a3), strict=True):
        assert sp.simplify(acc[coord.diff(t, 2)] - solution[symbol]) == 0
    # λ multiplies ∂f/∂y: rope 1 pulls m1 up with T1 = −λ1, rope 2 pulls m2 up with T2 = −λ2.
    assert sp.simplify(acc[lam1] + solution[T1]) == 0
    assert sp.simplify(acc[lam2] + solution[T2]) == 0
    Q = system.constraint_forces
    assert sp.simplify(Q[1] - (-solution[T1] + 2 * solution[T2])) == 0


# --- non-holonomic systems against LagrangesMethod ---------------------------------------------


def knife_edge():
    x, y, th = coordinates("x y theta")
    blade = sp.Matrix([sp.cos(th), sp.sin(th)])
    contact = sp.Matrix([x, y])
    particles = [Particle(m / 2, contact + a * blade), Particle(m / 2, contact - a * blade)]
    slip = sp.sin(th) * x.diff(t) - sp.cos(th) * y.diff(t)
    L = m * (x.diff(t) ** 2 + y.diff(t) ** 2) / 2 + m * a**2 * th.diff(t) ** 2 / 2
    return System(particles, (x, y, th), constraints=[slip]), (x, y, th), L


def rolling_coin():
    """A vertical coin of radius R rolling without slipping: a ring of four masses m/4."""
    x, y, th, ph = coordinates("x y theta phi")
    centre = sp.Matrix([x, y, R])
    along = sp.Matrix([sp.cos(th), sp.sin(th), 0])
    up = sp.Matrix([0, 0, 1])
    rim = [
        centre + R * (sp.cos(ph + k * sp.pi / 2) * along + sp.sin(ph + k * sp.pi / 2) * up)
        for k in range(4)
    ]
    # The material point at the bottom of the rim is at rest: its velocity, found by
    # following a point of the rim (angle φ + s) and taking the one at s = −π/2 − φ.
    s = sp.Symbol("s")
    point = centre + R * (sp.cos(ph + s) * along + sp.sin(ph + s) * up)
    contact_velocity = point.diff(t).subs(s, -sp.pi / 2 - ph).applyfunc(sp.simplify)
    assert contact_velocity[2] == 0
    rolling = [contact_velocity[0], contact_velocity[1]]  # ẋ + R φ̇ cos θ, ẏ + R φ̇ sin θ
    system = System([Particle(m / 4, p) for p in rim], (x, y, th, ph), constraints=rolling)
    # A ring: I = m R² about its axle, m R²/2 about a diameter.
    L = m * (x.diff(t) ** 2 + y.diff(t) ** 2) / 2 + m * R**2 / 4 * th.diff(t) ** 2
    L += m * R**2 / 2 * ph.diff(t) ** 2
    return system, (x, y, th, ph), L


def lagranges_method(L, coords, constraints):
    """LagrangesMethod on the same Lagrangian and velocity constraints (dynamicsymbols)."""
    T = dynamicsymbols._t
    qs = [dynamicsymbols(str(c.func)) for c in coords]
    to_dyn = {c.diff(t): q.diff(T) for c, q in zip(coords, qs, strict=True)}
    to_dyn |= {c: q for c, q in zip(coords, qs, strict=True)} | {t: T}
    method = LagrangesMethod(
        sp.sympify(L).xreplace(to_dyn),
        qs,
        nonhol_coneqs=[sp.sympify(c).xreplace(to_dyn) for c in constraints],
    )
    method.form_lagranges_equations()
    return method, qs, to_dyn, T


@pytest.mark.parametrize("which", ["knife edge", "rolling coin"])
def test_accelerations_and_multipliers_agree_with_lagranges_method(which):
    system, coords, L = knife_edge() if which == "knife edge" else rolling_coin()
    assert sp.simplify(system.lagrangian - L) == 0
    method, qs, to_dyn, T = lagranges_method(L, coords, system.constraints)
    n, k = len(coords), len(system.constraints)
    # LagrangesMethod's [M | −(−aᵀ)] (q̈, λ) = forcing, and the constraints' own time
    # derivative (taken by sympy, not by the library) for the rows that fix λ.
    rates = sp.Matrix([sp.sympify(c).xreplace(to_dyn).diff(T) for c in system.constraints])
    qdd = [q.diff(T, 2) for q in qs]
    top = method.mass_matrix
    bottom = rates.jacobian(qdd).row_join(sp.zeros(k, k))
    full_matrix = top.col_join(bottom)
    full_forcing = method.forcing.col_join(-rates.xreplace({d: 0 for d in qdd}))
    ours = system.accelerations
    parameters = {m: 1.7, a: 0.3, R: 0.4}
    for _ in range(5):
        q = rng.uniform(-2, 2, n)
        qdot = rng.uniform(-2, 2, n)
        # Put the velocities on the constraint: the last k are solved from the first n − k.
        A, A_t = system.constraint_matrix
        values = state_values(coords, q, np.zeros(n), parameters)
        A_num = np.array(A.xreplace(values).evalf(), dtype=float)
        free = qdot.copy()
        rest = np.linalg.solve(A_num[:, :k], -A_num[:, k:] @ free[k:])
        free[:k] = rest
        values = state_values(coords, q, free, parameters)
        dyn = {qq.diff(T): v for qq, v in zip(qs, free, strict=True)}
        dyn |= {qq: v for qq, v in zip(qs, q, strict=True)} | parameters
        matrix = np.array([[numeric(e, dyn) for e in row] for row in full_matrix.tolist()])
        forcing = np.array([numeric(e, dyn) for e in full_forcing])
        theirs = np.linalg.solve(matrix, forcing)  # [q̈…, λ…]
        for i, c in enumerate(coords):
            assert np.isclose(
                numeric(ours[c.diff(t, 2)], values), theirs[i], rtol=1e-10, atol=1e-10
            )
        for j, lam in enumerate(system.multipliers):
            assert np.isclose(numeric(ours[lam], values), theirs[n + j], rtol=1e-10, atol=1e-10)


def test_knife_edge_keeps_its_heading_rate_and_circle():
    system, (x, y, th), _ = knife_edge()
    assert set(system.conserved_quantities) == {f"p_{th.func}", "h"}
    th0, w, v = 0.4, 0.8, 1.5
    start = [0.0, 0.0, th0, v * np.cos(th0), v * np.sin(th0), w]
    times = np.linspace(0, 100, 2001)
    run = system.simulate({"m": 2.0, "a": 0.15}, start, (0, 100), t_eval=times)
    assert run.constraint_drift < 1e-9
    assert run.energy_drift < 1e-9
    circle_x = v / w * (np.sin(th0 + w * times) - np.sin(th0))
    circle_y = -v / w * (np.cos(th0 + w * times) - np.cos(th0))
    assert np.max(np.hypot(run.q[0] - circle_x, run.q[1] - circle_y)) < 1e-8


def test_stabilisation_keeps_the_knife_edge_on_its_constraint():
    """Baumgarte's damping holds the drift far below the undamped integration's."""
    system, _, _ = knife_edge()
    start = [0.0, 0.0, 0.4, 1.5 * np.cos(0.4), 1.5 * np.sin(0.4), 0.8]
    loose = {"rtol": 1e-9, "atol": 1e-9}
    damped = system.simulate({"m": 2.0, "a": 0.15}, start, (0, 100), **loose)
    bare = system.simulate({"m": 2.0, "a": 0.15}, start, (0, 100), stabilisation=0, **loose)
    assert damped.constraint_drift < 1e-9 < bare.constraint_drift
    assert damped.constraint_drift < bare.constraint_drift / 20


def test_rolling_coin_runs_on_its_closed_form_circle():
    system, (x, y, th, ph), _ = rolling_coin()
    radius, th0, spin, turn = 0.4, 0.3, 2.5, 0.7
    v = -radius * spin  # the centre's speed along (cos θ, sin θ)
    start = [0.0, 0.0, th0, 0.0, v * np.cos(th0), v * np.sin(th0), turn, spin]
    times = np.linspace(0, 30, 601)
    run = system.simulate({"m": 1.0, "R": radius}, start, (0, 30), t_eval=times)
    assert run.constraint_drift < 1e-9 and run.energy_drift < 1e-9
    assert np.allclose(run.qdot[2], turn, atol=1e-9) and np.allclose(run.qdot[3], spin, atol=1e-9)
    circle_x = v / turn * (np.sin(th0 + turn * times) - np.sin(th0))
    circle_y = -v / turn * (np.cos(th0 + turn * times) - np.cos(th0))
    assert np.max(np.hypot(run.q[0] - circle_x, run.q[1] - circle_y)) < 1e-8
    # The contact force keeps the coin on the circle: m v θ̇ toward the centre, none along.
    acc = system.accelerations
    lam = system.multipliers
    values = state_values((x, y, th, ph), run.q[:, 200], run.qdot[:, 200], {m: 1.0, R: radius})
    force = np.array([numeric(acc[lam[0]], values), numeric(acc[lam[1]], values)])
    heading = np.array([np.cos(run.q[2, 200]), np.sin(run.q[2, 200])])
    assert np.isclose(force @ heading, 0, atol=1e-10)
    assert np.isclose(np.linalg.norm(force), 1.0 * abs(v) * turn, rtol=1e-10)


# --- bad input ---------------------------------------------------------------------------------


def test_a_redundant_or_contradictory_set_is_refused():
    r, phi = coordinates("r phi")
    position = sp.Matrix([r * sp.sin(phi), -r * sp.cos(phi)])
    for extra in (2 * (r - l), r - 2 * l):
        with pytest.raises(ConstraintError, match=r"constraint 1.*not independent.*drop it"):
            System(Particle(m, position), (r, phi), constraints=[r - l, extra])


def test_a_constraint_not_linear_in_the_velocities_is_refused():
    x, y = coordinates("x y")
    with pytest.raises(ConstraintError, match=r"not linear in the velocities.*Pfaffian"):
        System(
            Particle(m, sp.Matrix([x, y])),
            (x, y),
            constraints=[x.diff(t) ** 2 + y.diff(t) ** 2 - 1],
        )
    with pytest.raises(ConstraintError, match="acceleration"):
        System(Particle(m, sp.Matrix([x, y])), (x, y), constraints=[x.diff(t, 2)])
    with pytest.raises(ConstraintError, match="none of the coordinates"):
        System(Particle(m, sp.Matrix([x, y])), (x, y), constraints=[l - 1])
    with pytest.raises(LagrangeTypeError, match="string"):
        System(Particle(m, sp.Matrix([x, y])), (x, y), constraints=["x - 1"])
    z = sp.Function("z")(t)
    with pytest.raises(ConstraintError, match=r"z.*not among the coordinates"):
        System(Particle(m, sp.Matrix([x, y])), (x, y), constraints=[x - z])


def test_a_start_off_the_constraint_is_refused():
    system, r, phi = rod_pendulum()
    values = {"m": 1, "g": 9.81, "l": 1}
    with pytest.raises(StateError, match=r"off constraint 0.*residual is 0\.2.*start on"):
        system.simulate(values, [1.2, 0.5, 0, 0], (0, 1))
    with pytest.raises(StateError, match=r"off constraint 0.*rate.*0\.3.*velocities along"):
        system.simulate(values, [1.0, 0.5, 0.3, 0], (0, 1))
    skate, _, _ = knife_edge()
    with pytest.raises(StateError, match="off constraint 0"):
        skate.simulate({"m": 1, "a": 0.1}, [0, 0, 0, 0, 1, 0], (0, 1))
    with pytest.raises(StateError, match="stabilisation"):
        system.simulate(values, [1.0, 0.5, 0, 0], (0, 1), stabilisation=-1)


# --- what the checks of constraints and starts say ------------------------------------------------


def bead_in_space(constraints):
    x, y, z = coordinates("x y z")
    return System(Particle(m, sp.Matrix([x, y, z])), (x, y, z), constraints=constraints(x, y, z))


def test_a_redundant_constraint_is_named_with_its_row_and_the_ones_before_it():
    # Rows by hand: x − l gives (1, 0, 0), 2(x − l) gives (2, 0, 0), twice the first; z gives
    # (0, 0, 1). The second constraint is the one that adds nothing, whatever follows it.
    sets = [lambda x, y, z: [x - l, 2 * (x - l)], lambda x, y, z: [x - l, 2 * (x - l), z]]
    for constraints in sets:
        with pytest.raises(ConstraintError) as refused:
            bead_in_space(constraints)
        message = str(refused.value)
        assert message.startswith("constraint 1, -2*l + 2*x(t) = 0, is not independent of the ")
        assert "of the ones before it: its row a = [2, 0, 0] is a combination" in message


def test_a_constraint_that_holds_everywhere_is_named_as_adding_nothing_to_the_coordinates():
    # sin²x + cos²x − 1 is zero for every x: its row a = ∂f/∂(x, y, z) is (0, 0, 0), so it
    # restricts no coordinate, and it is the first constraint, before z = 0.
    with pytest.raises(ConstraintError) as refused:
        bead_in_space(lambda x, y, z: [sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1, z])
    message = str(refused.value)
    assert message.startswith("constraint 0, sin(x(t))**2 + cos(x(t))**2 - 1 = 0, is not ")
    assert "independent of the coordinates: its row a = [0, 0, 0] is a combination" in message


def test_the_cartesian_double_pendulum_keeps_its_two_rods_by_multipliers():
    # Rows by hand: ∂/∂(x1, y1, x2, y2) of x1² + y1² − l1² and (x2 − x1)² + (y2 − y1)² − l2².
    # The second has (x2 − x1, y2 − y1) where the first has zeros: they are dependent only
    # where the second bob sits on the first, which its rod forbids. The set is accepted.
    l1, l2 = sp.symbols("l1 l2", positive=True)
    x1, y1, x2, y2 = coordinates("x1 y1 x2 y2")
    rods = [x1**2 + y1**2 - l1**2, (x2 - x1) ** 2 + (y2 - y1) ** 2 - l2**2]
    bobs = [Particle(m, sp.Matrix([x1, y1])), Particle(m, sp.Matrix([x2, y2]))]
    system = System(bobs, (x1, y1, x2, y2), m * g * (y1 + y2), constraints=rods)
    a, a_t = system.constraint_matrix
    dx, dy = x2 - x1, y2 - y1
    assert a == sp.Matrix([[2 * x1, 2 * y1, 0, 0], [-2 * dx, -2 * dy, 2 * dx, 2 * dy]])
    assert a_t == sp.zeros(2, 1) and len(system.multipliers) == 2


def test_the_rank_check_does_not_depend_on_the_units_of_the_constraints():
    # A circle and a plane, or two planes, independent, written with a factor 10⁻¹² or 10²⁰
    # (an integer beyond the machine's 64 bits); and a plane repeated with it, redundant.
    for scale in (sp.Float("1e-12"), sp.Integer(10) ** 20):
        bead_in_space(lambda x, y, z, s=scale: [s * (x**2 + y**2 - l**2), s * z])
        bead_in_space(lambda x, y, z, s=scale: [s * (x - l), s * y])
        with pytest.raises(ConstraintError, match=r"constraint 1, .* not independent of the ones"):
            bead_in_space(lambda x, y, z, s=scale: [s * (x - l), 2 * s * (x - l)])


def test_the_rank_check_does_not_depend_on_the_units_of_each_constraint():
    # 10²⁰ (x − l) = 0 and y = 0: rows (10²⁰, 0, 0) and (0, 1, 0), independent whatever the
    # factor of the first; read against the largest singular value, y's row looked like
    # rounding. The same pair with the small factor second, and a repeat, still refused.
    for scale in (sp.Integer(10) ** 20, sp.Float("1e-12")):
        assert len(bead_in_space(lambda x, y, z, s=scale: [s * (x - l), y]).multipliers) == 2
        assert len(bead_in_space(lambda x, y, z, s=scale: [y, s * (x - l)]).multipliers) == 2
        with pytest.raises(ConstraintError, match=r"constraint 1, .* not independent of the ones"):
            bead_in_space(lambda x, y, z, s=scale: [s * (x - l), x - l])


def test_constraints_whose_rows_are_not_real_everywhere_are_accepted_on_every_build():
    # A bead on the upper half of the unit circle, y = √(1 − x²), in the plane z = 0; and one on
    # a hemisphere of radius l, z = √(l² − x² − y²), in the plane x = 0. Their rows a hold
    # x/√(1 − x²) or x/√(l² − x² − y²), not real beyond the rim, but wherever they are real
    # the second row (0, 0, 1) or (1, 0, 0) is independent of the first, which has a 1 in
    # another place. Each set is accepted, every time it is built, and without a warning.
    sets = [
        lambda x, y, z: [y - sp.sqrt(1 - x**2), z],
        lambda x, y, z: [z - sp.sqrt(l**2 - x**2 - y**2), x],
    ]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for constraints in sets:
            for _ in range(20):
                assert len(bead_in_space(constraints).multipliers) == 2


def test_a_bead_on_a_small_numeric_hemisphere_is_accepted_and_a_repeat_of_it_refused():
    # z = √(R² − x² − y²) with R a number has rows only where x² + y² < R²: for R = 1, 3/5 or
    # 1/5 that is little or none of the box (0.3, 1.3)² the check draws from first. With the plane
    # x = y the set is independent, (x, y, ·)/z and (1, −1, 0); the hemisphere written twice
    # is not, wherever its row is real.
    for radius in (1, sp.Rational(3, 5), sp.Rational(1, 5)):

        def cap(x, y, z, radius=radius):
            return z - sp.sqrt(radius**2 - x**2 - y**2)

        assert len(bead_in_space(lambda x, y, z, c=cap: [c(x, y, z), x - y]).multipliers) == 2
        with pytest.raises(ConstraintError, match=r"constraint 1, .* not independent of the ones"):
            bead_in_space(lambda x, y, z, c=cap: [c(x, y, z), 3 * c(x, y, z)])

    # A radius l/√10 that is a parameter: only the coordinates' box is halved, not l's, or
    # the cap would stay out of reach and the repeat go unjudged.
    def small_cap(x, y, z):
        return z - sp.sqrt(l**2 / 10 - x**2 - y**2)

    with pytest.raises(ConstraintError, match=r"constraint 1, .* not independent of the ones"):
        bead_in_space(lambda x, y, z: [small_cap(x, y, z), 3 * small_cap(x, y, z)])
    # Rows real only for x > 5, beyond every box drawn: not judged, so not wrongly refused.
    far = bead_in_space(lambda x, y, z: [sp.sqrt(x - 5) - 1, z])
    assert len(far.multipliers) == 2


def test_a_stabilisation_that_is_not_a_number_is_refused_showing_it():
    system, _, _ = rod_pendulum()
    with pytest.raises(StateError, match=r"stabilisation must be a rate in 1/s, got 'fast'\."):
        system.simulate({"m": 1, "g": 9.81, "l": 1}, [1.0, 0.5, 0, 0], (0, 1), stabilisation="fast")


def test_the_refusal_of_a_start_says_whether_the_position_or_the_velocity_is_off():
    system, _, _ = rod_pendulum()
    values = {"m": 1, "g": 9.81, "l": 1}
    residual = (
        r"off constraint 0 \(-l \+ r\(t\) = 0\): its residual is 0\.2 at t = 0\.0; start on the "
        r"constraint \(for a holonomic one, with velocities along it\)\.$"
    )
    with pytest.raises(StateError, match=residual):
        system.simulate(values, [1.2, 0.5, 0, 0], (0, 1))
    rate = (
        r"off constraint 0 \(-l \+ r\(t\) = 0\): its rate a q̇ \+ a_t is 0\.3 at t = 0\.0; "
        r"give velocities along the constraint\.$"
    )
    with pytest.raises(StateError, match=rate):
        system.simulate(values, [1.0, 0.5, 0.3, 0], (0, 1))


def bead_on_a_wire():
    """A bead on the horizontal wire y = 0 of the plane: the residual is y, its rate ẏ."""
    x, y = coordinates("x y")
    return System(Particle(m, sp.Matrix([x, y])), (x, y), m * g * y, constraints=[y])


def test_a_start_is_allowed_rounding_errors_in_proportion_to_its_size():
    # Off by at most 1e-8 times the largest component of the state (or 1e-8, for a state
    # smaller than 1) counts as rounding and is accepted; more is refused.
    wire = bead_on_a_wire()
    values = {"m": 1.0, "g": 9.81}
    for x0, off in ((0.5, 1e-8), (100.0, 1e-7), (100.0, 1e-6)):
        for start in ([x0, off, 0.0, 0.0], [x0, 0.0, 0.0, off]):
            run = wire.simulate(values, start, (0, 0.1), stabilisation=0)
            assert np.isclose(run.q[1, -1], start[1] + start[3] * 0.1, rtol=0, atol=1e-12)
    for x0, off in ((0.5, 1.5e-8), (0.0, 1.5e-8), (100.0, 1.5e-6)):
        with pytest.raises(StateError, match=rf"its residual is {off:.3g} at t = 0\.0"):
            wire.simulate(values, [x0, off, 0.0, 0.0], (0, 0.1))
        with pytest.raises(StateError, match=rf"its rate a q̇ \+ a_t is {off:.3g} at t = 0\.0"):
            wire.simulate(values, [x0, 0.0, 0.0, off], (0, 0.1))


def test_a_start_on_a_turning_rod_is_checked_at_the_starting_time():
    # A bead on a rod turning at ω about the origin, x sin ωt − y cos ωt = 0, without gravity.
    # Along the rod ρ̈ = ω² ρ, so ρ(t) = ρ₀ cosh ω(t − t₀) + (ρ̇₀/ω) sinh ω(t − t₀).
    x, y = coordinates("x y")
    rod = x * sp.sin(omega * t) - y * sp.cos(omega * t)
    system = System(Particle(m, sp.Matrix([x, y])), (x, y), constraints=[rod])
    w, t0, rho0, rho_dot0 = 2.0, 0.5, 0.8, 0.3
    c, s = np.cos(w * t0), np.sin(w * t0)
    start = [rho0 * c, rho0 * s, rho_dot0 * c - rho0 * w * s, rho_dot0 * s + rho0 * w * c]
    times = np.linspace(t0, t0 + 1, 11)
    run = system.simulate({"m": 1.0, "omega": w}, start, (t0, t0 + 1), t_eval=times)
    rho = rho0 * np.cosh(w * (times - t0)) + rho_dot0 / w * np.sinh(w * (times - t0))
    assert np.allclose(np.hypot(run.q[0], run.q[1]), rho, rtol=1e-8)
    # The same position is off the rod at t = 0, when the rod lies along x: the residual is −y.
    off = re.escape(f"its residual is {-start[1]:.3g} at t = 0.0;")
    with pytest.raises(StateError, match=rf"off constraint 0 .*{off}"):
        system.simulate({"m": 1.0, "omega": w}, start, (0.0, 1.0))


def test_a_start_where_the_constraints_have_no_value_is_refused_showing_it():
    # y = √(1 − x²), the upper half of the unit circle, has no value at x = 1.5.
    x, y = coordinates("x y")
    system = System(Particle(m, sp.Matrix([x, y])), (x, y), constraints=[y - sp.sqrt(1 - x**2)])
    where = re.escape(
        "the constraints cannot be evaluated at the initial state [1.5, 0.0, 0.0, 0.0]."
    )
    with pytest.raises(StateError, match=where):
        system.simulate({"m": 1.0}, [1.5, 0.0, 0.0, 0.0], (0, 1))


def test_a_constrained_motion_is_drawn_and_animated_with_the_systems_parameters():
    from lagrange_lib.plotting import _frames, animate

    system, r, phi = rod_pendulum()
    values = {"m": 1.0, "g": 9.81, "l": 1.0}
    run = system.simulate(values, [1.0, 0.5, 0.0, 0.0], (0, 1), stabilisation=2.0)
    assert run.model.parameter_values == values and run.model.stabilisation == 2.0
    anim = animate(run, system, frames=3)
    frames = _frames(anim)  # drawn with the system's parameters, not the integrator's rate
    assert len(frames) == 3 and all(f.startswith("data:image/png") for f in frames)
