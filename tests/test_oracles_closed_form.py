"""The library against closed forms, Newton's equations written by hand, and exact solutions."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from oracles import by_name, numeric_accelerations, random_state
from systems import (
    double_pendulum_on_driven_support,
    particle_in_turning_plane,
    pushed_central_force,
    turning_angle,
)

from lagrange_lib import (
    Particle,
    System,
    coordinates,
    cylindrical,
    generalized_forces,
    metric_tensor,
    polar,
    spherical,
    t,
)
from lagrange_lib import catalogue as cat

RNG = np.random.default_rng(11)


def _even_sine_power(e) -> bool:
    return isinstance(e, sp.Pow) and isinstance(e.base, sp.sin) and e.exp.is_even and e.exp > 0


def zero(expr) -> bool:
    """Zero after simplification; a matrix is zero when every entry is.

    The quick way first: expanded, with sin²ᵏu written as (1 − cos²u)ᵏ, most of these
    differences cancel term by term; sympy's simplify decides the others.
    """
    if isinstance(expr, sp.MatrixBase):
        return all(zero(e) for e in expr)
    e = sp.expand(expr)
    if e == 0:
        return True
    e = sp.expand(
        e.replace(_even_sine_power, lambda a: (1 - sp.cos(a.base.args[0]) ** 2) ** (a.exp // 2))
    )
    return e == 0 or sp.simplify(e) == 0


def params(system):
    return {str(p): p for p in system.parameters}


def d(q, n=1):
    return q.diff(t, n)


# --- the source's worked example, corrected (§2-7) ------------------------------------


def test_particle_in_spherical_coordinates_all_three_equations():
    s = cat.particle_in_spherical_coordinates()
    r, th, ph = s.coordinates
    m = params(s)["m"]
    U = s.potential
    expected = [
        m * d(r, 2) - m * r * d(th) ** 2 - m * r * sp.sin(th) ** 2 * d(ph) ** 2 + U.diff(r),
        m * r**2 * d(th, 2)
        + 2 * m * r * d(r) * d(th)
        - m * r**2 * sp.sin(th) * sp.cos(th) * d(ph) ** 2
        + U.diff(th),
        m * r**2 * sp.sin(th) ** 2 * d(ph, 2)
        + 2 * m * r * d(r) * d(ph) * sp.sin(th) ** 2
        + 2 * m * r**2 * d(th) * d(ph) * sp.sin(th) * sp.cos(th)
        + U.diff(ph),
    ]
    for ours, theirs in zip(s.equations, expected, strict=True):
        assert zero(ours - theirs)
    L = m / 2 * (d(r) ** 2 + (r * d(th)) ** 2 + (r * sp.sin(th) * d(ph)) ** 2) - U
    assert zero(s.lagrangian - L)


# --- metric tensor (§2-6) ----------------------------------------------------------------


def test_metric_tables_of_the_source():
    x, y, z, rho, phi, r, theta = sp.symbols("x y z rho phi r theta", positive=True)
    assert metric_tensor(sp.Matrix([x, y, z]), [x, y, z]) == sp.eye(3)
    assert metric_tensor(cylindrical(rho, phi, z), [rho, phi, z]) == sp.diag(1, rho**2, 1)
    assert metric_tensor(spherical(r, theta, phi), [r, theta, phi]) == sp.diag(
        1, r**2, r**2 * sp.sin(theta) ** 2
    )
    assert metric_tensor(polar(r, phi), [r, phi]) == sp.diag(1, r**2)


def test_metric_of_a_map_the_source_does_not_treat():
    # Parabolic coordinates x = στ, y = (τ² − σ²)/2: g = (σ² + τ²) 1.
    s, u = sp.symbols("sigma tau", positive=True)
    g = metric_tensor(sp.Matrix([s * u, (u**2 - s**2) / 2]), [s, u])
    assert zero(g[0, 0] - (s**2 + u**2)) and zero(g[1, 1] - (s**2 + u**2)) and g[0, 1] == 0


def test_metric_accepts_functions_of_t_and_gives_the_kinetic_energy():
    r, th, ph = coordinates("r theta phi")
    g = metric_tensor(spherical(r, th, ph), [r, th, ph])
    m = sp.Symbol("m", positive=True)
    s = System([Particle(m, spherical(r, th, ph))], [r, th, ph])
    qd = sp.Matrix([d(r), d(th), d(ph)])
    assert zero(s.kinetic_energy - m / 2 * (qd.T * g * qd)[0])
    assert zero(s.metric - m * g)


# --- generalized forces by virtual work (§2-2) -------------------------------------------


def test_conservative_forces_give_minus_grad_u():
    (phi,) = coordinates("phi")
    m, g, l, k = sp.symbols("m g l k", positive=True)
    x, y = sp.symbols("x y", real=True)
    U_cart = m * g * y + k * (x**2 + y**2) / 2
    F = sp.Matrix([-U_cart.diff(x), -U_cart.diff(y)])
    r = sp.Matrix([l * sp.cos(phi), l * sp.sin(phi)])
    F_on = F.subs({x: r[0], y: r[1]})
    (Phi,) = generalized_forces([F_on], [r], [phi])
    assert zero(Phi + U_cart.subs({x: r[0], y: r[1]}).diff(phi))


def test_drag_and_driving_force_on_a_pendulum():
    s = cat.damped_pendulum()
    (phi,) = s.coordinates
    p = params(s)
    assert zero(s.generalized_forces[0] + p["b"] * p["l"] ** 2 * d(phi))
    # A constant horizontal push F0 on the bob (y down): Φ = F0 l cos φ.
    F0 = sp.Symbol("F0")
    (Phi,) = generalized_forces([sp.Matrix([F0, 0])], s.positions, s.coordinates)
    assert zero(Phi - F0 * p["l"] * sp.cos(phi))
    m, l, g, b = p["m"], p["l"], p["g"], p["b"]
    (eq,) = s.equations
    assert zero(eq - (m * l**2 * d(phi, 2) + b * l**2 * d(phi) + m * g * l * sp.sin(phi)))


# --- Newton's equations written by hand ----------------------------------------------------


def test_simple_pendulum_is_newtons_tangential_equation():
    s = cat.simple_pendulum()
    (phi,) = s.coordinates
    p = params(s)
    assert zero(s.accelerations[d(phi, 2)] + p["g"] / p["l"] * sp.sin(phi))


def test_atwood_machine_with_the_mass_of_the_movable_pulley_against_newton():
    s = cat.atwood_machine(pulley_mass=True)
    y1, y2 = s.coordinates
    p = params(s)
    m1, m2, m3, M, g = p["m1"], p["m2"], p["m3"], p["M"], p["g"]
    a1, a2, TA, TB = sp.symbols("a1 a2 T_A T_B")
    aB, a3 = -a1, -2 * a1 - a2  # the ropes: y1 + yB, (y2 − yB) + (y3 − yB) constant
    newton = [
        sp.Eq(m1 * a1, m1 * g - TA),
        sp.Eq(M * aB, M * g - TA + 2 * TB),
        sp.Eq(m2 * a2, m2 * g - TB),
        sp.Eq(m3 * a3, m3 * g - TB),
    ]
    sol = sp.solve(newton, [a1, a2, TA, TB], dict=True)[0]
    acc = s.accelerations
    assert zero(acc[d(y1, 2)] - sol[a1])
    assert zero(acc[d(y2, 2)] - sol[a2])
    # Massless movable pulley, the textbook result:
    # ÿ1 = g (m1(m2+m3) − 4 m2 m3) / (m1(m2+m3) + 4 m2 m3).
    massless = cat.atwood_machine(pulley_mass=False)
    expected = g * (m1 * (m2 + m3) - 4 * m2 * m3) / (m1 * (m2 + m3) + 4 * m2 * m3)
    assert zero(massless.accelerations[d(y1, 2)] - expected)
    assert zero(acc[d(y1, 2)].subs(M, 0) - expected)


def test_particle_in_gravity_and_the_spring_are_newton():
    s = cat.particle_in_gravity()
    x, y, z = s.coordinates
    g = params(s)["g"]
    assert s.accelerations == {d(x, 2): 0, d(y, 2): 0, d(z, 2): -g}
    spring = cat.vertical_spring()
    (zz,) = spring.coordinates
    p = params(spring)
    expected = -p["g"] - p["k"] / p["m"] * (zz + p["l0"])
    assert zero(spring.accelerations[d(zz, 2)] - expected)


def test_driven_support_pendulum_is_newton_in_the_moving_frame():
    s = cat.driven_support_pendulum()
    (phi,) = s.coordinates
    p = params(s)
    g, l, a, w = p["g"], p["l"], p["a"], p["omega"]
    x_support = a * sp.cos(w * t)
    expected = -g / l * sp.sin(phi) - x_support.diff(t, 2) / l * sp.cos(phi)
    assert zero(s.accelerations[d(phi, 2)] - expected)
    assert not s.is_scleronomic
    assert "h" not in s.conserved_quantities


def test_particle_in_a_turning_plane_is_newton_with_coriolis_centrifugal_and_euler_forces():
    # Seen from axes turning at the rate ω = θ̇ about their normal, Newton's law gains
    # −2m ω×v (Coriolis), −m ω×(ω×r) (centrifugal) and −m ω̇×r (Euler); with ω along the
    # normal, ω×(a, b) = ω (−b, a). The springs pull with −(k_x x, k_y y).
    s = particle_in_turning_plane()
    x, y = s.coordinates
    p = params(s)
    m, kx, ky = p["m"], p["k_x"], p["k_y"]
    w = turning_angle().diff(t)
    dw = w.diff(t)
    newton_x = (-kx * x + 2 * m * w * d(y) + m * w**2 * x + m * dw * y) / m
    newton_y = (-ky * y - 2 * m * w * d(x) + m * w**2 * y - m * dw * x) / m
    acc = s.accelerations
    assert zero(acc[d(x, 2)] - newton_x), f"ẍ = {acc[d(x, 2)]}, Newton {newton_x}"
    assert zero(acc[d(y, 2)] - newton_y), f"ÿ = {acc[d(y, 2)]}, Newton {newton_y}"
    assert "h" not in s.conserved_quantities  # the turning rate changes: ∂L/∂t ≠ 0


def test_uniformly_turning_plane_conserves_the_jacobi_integral_not_the_energy():
    # At a constant rate Ω, L has no t: h = T₂ − T₀ + U = ½m v_B² − ½mΩ²(x² + y²) + U
    # is conserved, while E_c + U (measured in the fixed frame) is not.
    s = particle_in_turning_plane(uniform=True)
    x, y = s.coordinates
    p = params(s)
    m, W = p["m"], p["Omega"]
    h = m / 2 * (d(x) ** 2 + d(y) ** 2) - m * W**2 / 2 * (x**2 + y**2) + s.potential
    assert set(s.conserved_quantities) == {"h"}
    assert zero(s.conserved_quantities["h"] - h)
    T2, T1, T0 = s.kinetic_energy_parts
    assert zero(T1 - m * W * (x * d(y) - y * d(x)))
    assert zero(T0 - m * W**2 / 2 * (x**2 + y**2))
    dh = h.diff(t).subs(s.accelerations)
    assert zero(dh)
    # E_c + U does change: the turning springs work on the particle, at the rate
    # Ω (k_x − k_y) x y when it is at rest in the plane (at x = y = 1 here).
    kx, ky = p["k_x"], p["k_y"]
    dE = (s.kinetic_energy + s.potential).diff(t).subs(s.accelerations)
    assert zero(dE.subs({d(x): 0, d(y): 0}).subs({x: 1, y: 1}) - W * (kx - ky))


def test_double_pendulum_on_a_driven_support_is_newton_in_the_supports_frame():
    # In the frame of the support, which translates with acceleration S̈ = −ν² S, each mass
    # feels its weight, the rod tensions T1, T2 and the inertial force −m S̈. The masses'
    # accelerations relative to the support, written out: with e = (sin φ, cos φ) and
    # n = (cos φ, −sin φ), ρ̈1 = l1 (φ̈1 n1 − φ̇1² e1), ρ̈2 = ρ̈1 + l2 (φ̈2 n2 − φ̇2² e2).
    s = double_pendulum_on_driven_support()
    p = params(s)
    m1, m2, l1, l2, g = (p[k] for k in ("m1", "m2", "l1", "l2", "g"))
    a, b, nu = p["a"], p["b"], p["nu"]
    f1, f2, w1, w2, acc1, acc2, T1, T2, tau = sp.symbols("f1 f2 w1 w2 acc1 acc2 T1 T2 tau")
    e1, e2 = sp.Matrix([sp.sin(f1), sp.cos(f1)]), sp.Matrix([sp.sin(f2), sp.cos(f2)])
    n1, n2 = sp.Matrix([sp.cos(f1), -sp.sin(f1)]), sp.Matrix([sp.cos(f2), -sp.sin(f2)])
    rho1 = l1 * (acc1 * n1 - w1**2 * e1)
    rho2 = rho1 + l2 * (acc2 * n2 - w2**2 * e2)
    S_ddot = -(nu**2) * sp.Matrix([a * sp.cos(nu * tau), b * sp.sin(nu * tau)])
    down = sp.Matrix([0, g])
    newton = [
        *(m1 * rho1 - (-T1 * e1 + T2 * e2 + m1 * down - m1 * S_ddot)),
        *(m2 * rho2 - (-T2 * e2 + m2 * down - m2 * S_ddot)),
    ]
    A, rhs = sp.linear_eq_to_matrix(newton, [acc1, acc2, T1, T2])
    values = {"m1": 1.2, "m2": 0.7, "l1": 0.9, "l2": 1.3, "g": 9.81, "a": 0.3, "b": 0.2, "nu": 2.5}
    M, F = s.equations_of_motion
    for _ in range(5):
        q, v = random_state(RNG, 2)
        time = RNG.uniform(0, 10)
        ours = numeric_accelerations(M, F, s.coordinates, by_name(values, s.parameters), q, v, time)
        at = {f1: q[0], f2: q[1], w1: v[0], w2: v[1], tau: time}
        at |= {p[k]: val for k, val in values.items()}
        solution = np.linalg.solve(
            np.array(A.subs(at), dtype=float), np.array(rhs.subs(at), dtype=float).ravel()
        )
        assert np.allclose(ours, solution[:2], rtol=1e-10, atol=1e-10), (
            f"q̈ = {ours}, Newton {solution[:2]}"
        )


# --- closed forms: central force, two-body, hoop ---------------------------------------------


def test_central_force_in_polar_coordinates():
    s = cat.central_force()
    r, phi = s.coordinates
    m = params(s)["m"]
    U = s.potential
    er, ephi = s.equations
    assert zero(er - (m * d(r, 2) - m * r * d(phi) ** 2 + U.diff(r)))
    assert zero(ephi - (m * r**2 * d(phi, 2) + 2 * m * r * d(r) * d(phi)))
    assert s.cyclic_coordinates == (phi,)
    assert zero(s.conserved_quantities["p_phi"] - m * r**2 * d(phi))


def test_a_tangential_push_takes_p_phi_out_of_the_conserved_quantities():
    free = pushed_central_force(None)
    r, phi = free.coordinates
    p = params(free)
    m, k = p["m"], p["k"]
    assert free.cyclic_coordinates == (phi,)
    cq = free.conserved_quantities
    assert set(cq) == {"p_phi", "h"}
    assert zero(cq["p_phi"] - m * r**2 * d(phi))
    assert zero(cq["h"] - (m / 2 * (d(r) ** 2 + r**2 * d(phi) ** 2) - k / r))
    # F0 along e_φ: a torque F0 r on φ, which is still absent from L (so still cyclic) …
    pushed = pushed_central_force("tangential")
    F0 = params(pushed)["F0"]
    assert zero(pushed.generalized_forces[0]) and zero(pushed.generalized_forces[1] - F0 * r)
    assert pushed.cyclic_coordinates == (phi,)
    # … but whose momentum now changes, dp_φ/dt = F0 r; and the push does work, so no h.
    assert pushed.conserved_quantities == {}
    # F0 along e_r: no torque, so p_φ is conserved; the push works on r, so h is not.
    radial = pushed_central_force("radial")
    assert zero(radial.generalized_forces[0] - F0) and zero(radial.generalized_forces[1])
    assert set(radial.conserved_quantities) == {"p_phi"}
    assert zero(radial.conserved_quantities["p_phi"] - m * r**2 * d(phi))


def test_two_body_reduced_mass_and_cyclic_coordinates():
    s = cat.two_body()
    X, Y, r, phi = s.coordinates
    p = params(s)
    m1, m2 = p["m1"], p["m2"]
    mu = m1 * m2 / (m1 + m2)
    T = (m1 + m2) / 2 * (d(X) ** 2 + d(Y) ** 2) + mu / 2 * (d(r) ** 2 + r**2 * d(phi) ** 2)
    assert zero(s.kinetic_energy - T)
    assert set(s.cyclic_coordinates) == {X, Y, phi}
    cq = s.conserved_quantities
    assert zero(cq["p_X"] - (m1 + m2) * d(X))
    assert zero(cq["p_phi"] - mu * r**2 * d(phi))
    assert "h" in cq and zero(cq["h"] - (T + s.potential))


def test_bead_on_rotating_hoop_jacobi_integral_is_not_the_energy():
    s = cat.bead_on_rotating_hoop()
    (th,) = s.coordinates
    p = params(s)
    m, R, g, w = p["m"], p["R"], p["g"], p["omega"]
    (eq,) = s.equations
    assert zero(
        eq
        - (m * R**2 * d(th, 2) - m * R**2 * w**2 * sp.sin(th) * sp.cos(th) + m * g * R * sp.sin(th))
    )
    h = m * R**2 / 2 * d(th) ** 2 - m * R**2 * w**2 / 2 * sp.sin(th) ** 2 - m * g * R * sp.cos(th)
    assert zero(s.energy_function - h)
    assert zero(s.conserved_quantities["h"] - h)
    energy = s.kinetic_energy + s.potential
    assert zero(energy - h - m * R**2 * w**2 * sp.sin(th) ** 2)
    T2, T1, T0 = s.kinetic_energy_parts
    assert T1 == 0 and zero(T0 - m * R**2 * w**2 * sp.sin(th) ** 2 / 2)
    assert not s.is_scleronomic
    # h is conserved on every motion: dh/dt = 0 once the equation of motion holds.
    dh = s.energy_function.diff(t).subs(d(th, 2), s.accelerations[d(th, 2)])
    assert zero(dh)


def test_driven_support_has_a_velocity_linear_part_and_dh_dt_is_minus_dl_dt():
    s = cat.driven_support_pendulum()
    (phi,) = s.coordinates
    p = params(s)
    m, l, a, w = p["m"], p["l"], p["a"], p["omega"]
    # ṙ = (−a ω sin ωt + l cos φ φ̇, −l sin φ φ̇) for the pivot at x = a cos ωt:
    T2, T1, T0 = s.kinetic_energy_parts
    assert zero(T2 - m * l**2 * d(phi) ** 2 / 2)
    assert zero(T1 + m * a * w * l * sp.sin(w * t) * sp.cos(phi) * d(phi))
    assert zero(T0 - m * a**2 * w**2 * sp.sin(w * t) ** 2 / 2)
    dh = s.energy_function.diff(t).subs(d(phi, 2), s.accelerations[d(phi, 2)])
    # ∂L/∂t at fixed q, q̇:
    v, q = sp.symbols("v q")
    L_plain = s.lagrangian.subs(d(phi), v).subs(phi, q)
    dLdt = L_plain.diff(t).subs(q, phi).subs(v, d(phi))
    assert zero(dh + dLdt)


# --- first integrals and definitions, on every catalogue system -------------------------------

CATALOGUE = [
    cat.simple_pendulum,
    cat.double_pendulum,
    cat.damped_pendulum,
    cat.driven_support_pendulum,
    cat.pendulum_on_cart,
    cat.spherical_pendulum,
    cat.bead_on_rotating_hoop,
    cat.particle_in_gravity,
    cat.central_force,
    cat.vertical_spring,
    cat.two_body,
    cat.atwood_machine,
    cat.particle_on_cone,
]


@pytest.mark.parametrize("make", CATALOGUE, ids=lambda f: f.__name__)
def test_definitions_hold_on_every_catalogue_system(make):
    # Everything again from the positions r_i(q, t) with sympy alone: ṙ_i by sympy's d/dt
    # (the chain rule on coordinates that are functions of t), E_c = ½ Σ m ṙ², L = E_c − U,
    # Φ_α = Σ F_i · ∂r_i/∂q_α, and the residuals d/dt ∂L/∂q̇ − ∂L/∂q − Φ by sympy's diff.
    s = make()
    qd = [d(c) for c in s.coordinates]
    velocities = [r.diff(t) for r in s.positions]
    T = sum(m * (v.T * v)[0] for m, v in zip(s.masses, velocities, strict=True)) / 2
    L = T - s.potential
    forces = s.forces or [sp.zeros(s.dimension, 1)] * len(s.particles)
    Phi = [
        sum((F.T * r.diff(c))[0] for F, r in zip(forces, s.positions, strict=True))
        for c in s.coordinates
    ]
    assert zero(s.kinetic_energy - T)
    assert zero(s.lagrangian - L)
    assert all(zero(ours - theirs) for ours, theirs in zip(s.generalized_forces, Phi, strict=True))
    # M is the Hessian of E_c in the velocities; E_c splits into T₂ + T₁ + T₀ by degree.
    hessian = sp.Matrix([[T.diff(a).diff(b) for b in qd] for a in qd])
    assert zero(s.metric - hessian)
    at_rest = {v: 0 for v in qd}
    T2 = (sp.Matrix(qd).T * hessian * sp.Matrix(qd))[0] / 2
    T0 = T.subs(at_rest)
    parts = s.kinetic_energy_parts
    assert zero(parts[0] - T2) and zero(parts[1] - (T - T2 - T0)) and zero(parts[2] - T0)
    for ours, c, v, phi in zip(s.equations, s.coordinates, qd, Phi, strict=True):
        assert zero(sp.expand_trig(ours - (L.diff(v).diff(t) - L.diff(c) - phi)))
    # p = ∂L/∂q̇ and h = Σ p q̇ − L of the Lagrangian built here; h = E_c + U when scleronomic.
    for p, v in zip(s.momenta, qd, strict=True):
        assert zero(p - L.diff(v))
    h = sum(L.diff(v) * v for v in qd) - L
    assert zero(s.energy_function - h)
    if s.is_scleronomic:
        assert zero(h - (T + s.potential))


def test_conserved_quantities_of_the_spherical_pendulum_the_cone_and_a_damped_pendulum():
    s = cat.spherical_pendulum()
    th, ph = s.coordinates
    p = params(s)
    assert s.cyclic_coordinates == (ph,)
    cq = s.conserved_quantities
    assert set(cq) == {"p_phi", "h"}
    assert zero(cq["p_phi"] - p["m"] * p["l"] ** 2 * sp.sin(th) ** 2 * d(ph))
    # On the cone z = ρ cot α: p_φ = m ρ² φ̇ (the angular momentum about the axis, m (x ẏ − y ẋ))
    # and h = ½ m (ρ̇²/sin²α + ρ² φ̇²) + m g ρ cot α.
    cone = cat.particle_on_cone()
    rho, phi = cone.coordinates
    p = params(cone)
    m, g, alpha = p["m"], p["g"], p["alpha"]
    assert cone.cyclic_coordinates == (phi,)
    cq = cone.conserved_quantities
    assert set(cq) == {"p_phi", "h"}
    x, y = rho * sp.cos(phi), rho * sp.sin(phi)
    assert zero(cq["p_phi"] - m * (x * d(y) - y * d(x)))
    h = m / 2 * (d(rho) ** 2 / sp.sin(alpha) ** 2 + rho**2 * d(phi) ** 2) + m * g * rho / sp.tan(
        alpha
    )
    assert zero(cq["h"] - h)
    # Drag does work and φ appears in L: nothing is conserved.
    damped = cat.damped_pendulum()
    assert damped.cyclic_coordinates == () and damped.conserved_quantities == {}


# --- exact solutions make the residuals vanish -----------------------------------------------


def test_exact_solutions_satisfy_the_residuals():
    A, w0, r0, Om, th0 = sp.symbols("A omega_0 r_0 Omega theta_0", positive=True)

    def residuals_on(system, solution):
        subs = {}
        for c, f in solution.items():
            subs[d(c, 2)] = f.diff(t, 2)
            subs[d(c)] = f.diff(t)
        out = []
        for e in system.equations:
            out.append(e.subs(subs).subs(solution))
        return out

    # Free fall.
    s = cat.particle_in_gravity()
    x, y, z = s.coordinates
    g = params(s)["g"]
    v = sp.symbols("v1:4")
    sol = {x: 1 + v[0] * t, y: v[1] * t, z: 2 + v[2] * t - g * t**2 / 2}
    assert all(zero(e) for e in residuals_on(s, sol))
    # Spring about its shifted equilibrium.
    s = cat.vertical_spring()
    (zz,) = s.coordinates
    p = params(s)
    z_eq = -p["l0"] - p["m"] * p["g"] / p["k"]
    sol = {zz: z_eq + A * sp.cos(sp.sqrt(p["k"] / p["m"]) * t)}
    assert all(zero(e) for e in residuals_on(s, sol))
    # Circular Kepler orbit, U = −k/r, Ω² = k/(m r0³).
    k = sp.Symbol("k", positive=True)
    r, phi = coordinates("r phi")
    s = cat.central_force(potential=-k / r)
    r, phi = s.coordinates
    m = params(s)["m"]
    sol = {r: r0 + 0 * t, phi: sp.sqrt(k / (m * r0**3)) * t}
    assert all(zero(e) for e in residuals_on(s, sol))
    # Conical pendulum: θ = θ0, φ = Ω t with Ω² = g / (l cos θ0).
    s = cat.spherical_pendulum()
    th, ph = s.coordinates
    p = params(s)
    sol = {th: th0 + 0 * t, ph: sp.sqrt(p["g"] / (p["l"] * sp.cos(th0))) * t}
    assert all(zero(e) for e in residuals_on(s, sol))
    # Bead at rest relative to the hoop at cos θ = g/(R ω²).
    s = cat.bead_on_rotating_hoop()
    (th,) = s.coordinates
    p = params(s)
    sol = {th: sp.acos(p["g"] / (p["R"] * p["omega"] ** 2)) + 0 * t}
    assert all(zero(e) for e in residuals_on(s, sol))
