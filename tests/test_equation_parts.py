"""The pure functions System is a view over, each against the generic operator on L.

kinetic_energy_parts + christoffel_forcing must give the same M q̈ = F as
lagrange_equations on L = E_c − U (with E_c written out by hand from the velocities), for
scleronomic and rheonomic systems of one, two and three coordinates; the energy function
from the parts must equal Σ p q̇ − L; the variation must be the first-order shift at fixed t.
"""

from __future__ import annotations

import pytest
import sympy as sp

from lagrange_lib import (
    LagrangeError,
    christoffel_forcing,
    coordinates,
    energy_function,
    energy_function_from_parts,
    generalized_forces,
    kinetic_energy_parts,
    lagrange_equations,
    linear_in_accelerations,
    t,
    variation,
)
from lagrange_lib import catalogue as cat


def zero(expr) -> bool:
    if isinstance(expr, sp.MatrixBase):
        return all(zero(e) for e in expr)
    return sp.simplify(sp.expand(expr)) == 0


def by_hand_kinetic(masses, positions):
    """E_c = ½ Σ m ṙ², with sympy's own derivative of each r_i(q(t), t)."""
    return sum(m * (r.diff(t).T * r.diff(t))[0] / 2 for m, r in zip(masses, positions, strict=True))


def rotating_frame_particle():
    """A particle in a plane turning at the rate w, described by its coordinates in that plane."""
    m, w, k = sp.symbols("m omega k", positive=True)
    x, y = coordinates("x y")
    c, s = sp.cos(w * t), sp.sin(w * t)
    r = sp.Matrix([c * x - s * y, s * x + c * y])
    return [m], [r], (x, y), k * (x**2 + y**2) / 2


def double_pendulum_on_a_shaken_support():
    m1, m2, l1, l2, g, a, w = sp.symbols("m1 m2 l1 l2 g a omega", positive=True)
    p1, p2 = coordinates("phi1 phi2")
    pivot = sp.Matrix([a * sp.cos(w * t), 0])
    r1 = pivot + sp.Matrix([l1 * sp.sin(p1), l1 * sp.cos(p1)])
    r2 = r1 + sp.Matrix([l2 * sp.sin(p2), l2 * sp.cos(p2)])
    return [m1, m2], [r1, r2], (p1, p2), -g * (m1 * r1[1] + m2 * r2[1])


def spherical_particle():
    m, k = sp.symbols("m k", positive=True)
    r, th, ph = coordinates("r theta phi")
    pos = sp.Matrix([r * sp.sin(th) * sp.cos(ph), r * sp.sin(th) * sp.sin(ph), r * sp.cos(th)])
    return [m], [pos], (r, th, ph), k * r**2 / 2 + m * r * sp.cos(th)


CASES = {
    "rotating frame": rotating_frame_particle,
    "shaken double pendulum": double_pendulum_on_a_shaken_support,
    "spherical": spherical_particle,
}


@pytest.mark.parametrize("case", CASES)
def test_parts_give_the_kinetic_energy(case):
    masses, positions, coords, _ = CASES[case]()
    M, b, T0 = kinetic_energy_parts(masses, positions, coords)
    v = sp.Matrix([c.diff(t) for c in coords])
    assert zero((v.T * M * v)[0] / 2 + (b.T * v)[0] + T0 - by_hand_kinetic(masses, positions))
    assert M.is_symmetric() and not M.has(*v)
    assert not b.has(*v) and not sp.sympify(T0).has(*v)


@pytest.mark.parametrize("case", CASES)
def test_christoffel_forcing_is_lagranges_equations(case):
    masses, positions, coords, U = CASES[case]()
    M, b, T0 = kinetic_energy_parts(masses, positions, coords)
    phi = [sp.Function(f"Q{i}")(*coords, t) for i in range(len(coords))]  # arbitrary forces
    F = christoffel_forcing(M, b, T0, U, phi, coords)
    L = by_hand_kinetic(masses, positions) - U
    M_ref, F_ref = linear_in_accelerations(lagrange_equations(L, coords, phi), coords)
    assert zero(M - M_ref)
    assert zero(F - F_ref)


def test_the_gyroscopic_term_has_its_sign():
    # In the turning plane the Coriolis force on a particle is −2m ω × v: for the x
    # coordinate F_x ⊃ +2 m ω ẏ, for y F_y ⊃ −2 m ω ẋ (Newton in the rotating frame).
    masses, positions, coords, U = rotating_frame_particle()
    x, y = coords
    m, w = masses[0], sp.Symbol("omega", positive=True)
    M, b, T0 = kinetic_energy_parts(masses, positions, coords)
    F = christoffel_forcing(M, b, T0, U, None, coords)
    k = sp.Symbol("k", positive=True)
    newton_x = 2 * m * w * y.diff(t) + m * w**2 * x - k * x
    newton_y = -2 * m * w * x.diff(t) + m * w**2 * y - k * y
    assert zero(F[0] - newton_x) and zero(F[1] - newton_y)


@pytest.mark.parametrize("case", CASES)
def test_energy_from_the_parts_is_the_jacobi_integral(case):
    masses, positions, coords, U = CASES[case]()
    M, _, T0 = kinetic_energy_parts(masses, positions, coords)
    L = by_hand_kinetic(masses, positions) - U
    assert zero(energy_function_from_parts(M, T0, U, coords) - energy_function(L, coords))


def test_a_velocity_dependent_potential_is_sent_to_the_generic_operator():
    masses, positions, coords, _ = spherical_particle()
    M, b, T0 = kinetic_energy_parts(masses, positions, coords)
    with pytest.raises(LagrangeError, match="lagrange_equations"):
        christoffel_forcing(M, b, T0, coords[0].diff(t) * coords[1], None, coords)


def test_the_variation_is_the_first_order_shift_at_fixed_time():
    s = cat.double_pendulum()
    deltas = sp.symbols("d1 d2")
    eps = sp.Symbol("epsilon")
    for r in s.positions:
        shifted = r.xreplace({c: c + eps * d for c, d in zip(s.coordinates, deltas, strict=True)})
        by_hand = shifted.diff(eps).subs(eps, 0)
        assert zero(variation(r, s.coordinates, deltas) - by_hand)
    # Virtual work: Σ F·δr = Σ Φ δq for any forces.
    forces = [sp.Matrix(sp.symbols(f"Fx{i} Fy{i}")) for i in (1, 2)]
    phi = generalized_forces(forces, s.positions, s.coordinates)
    work = sum(
        (f.T * variation(r, s.coordinates, deltas))[0]
        for f, r in zip(forces, s.positions, strict=True)
    )
    assert zero(work - sum(p * d for p, d in zip(phi, deltas, strict=True)))
    with pytest.raises(LagrangeError, match="one virtual displacement per coordinate"):
        variation(s.positions[0], s.coordinates, deltas[:1])
    with pytest.raises(LagrangeError, match="velocities"):
        variation(s.coordinates[0].diff(t), s.coordinates, deltas)
