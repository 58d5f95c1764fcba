"""Behaviour of lagrange_lib.equations that the mutation run showed no other test checked.

The expected values are worked by hand (the virtual work of a constant force on a particle in
polar coordinates, the pendulum's M q̈ = F), and each refused input must be named in the message.
"""

from __future__ import annotations

import pytest
import sympy as sp

from lagrange_lib import (
    LagrangeError,
    LagrangeTypeError,
    PositionError,
    coordinates,
    energy_function,
    generalized_forces,
    linear_in_accelerations,
    polar,
    solve_accelerations,
    t,
    variation,
)

m, l, g = sp.symbols("m l g", positive=True)
Fx, Fy, F0 = sp.symbols("F_x F_y F_0", real=True)


def zero(expr) -> bool:
    if isinstance(expr, sp.MatrixBase | list | tuple):
        return all(zero(e) for e in expr)
    return sp.simplify(sp.expand(expr)) == 0


# --- linear_in_accelerations: M q̈ − F, and what it refuses ------------------------------


def test_the_pendulum_equation_splits_into_its_mass_and_forcing_by_hand():
    (phi,) = coordinates("phi")
    equation = m * l**2 * phi.diff(t, 2) + m * g * l * sp.sin(phi)
    M, F = linear_in_accelerations([equation], [phi])
    assert zero(M - sp.Matrix([[m * l**2]]))
    assert zero(F - sp.Matrix([-m * g * l * sp.sin(phi)]))


def test_equations_that_are_not_linear_in_the_accelerations_are_refused_saying_so():
    x, y = coordinates("x y")
    equations = [x.diff(t, 2) ** 2 + x, y.diff(t, 2) + y]
    with pytest.raises(LagrangeError, match=r"not linear in the accelerations"):
        linear_in_accelerations(equations, [x, y])
    with pytest.raises(LagrangeError, match=r"not linear in the accelerations"):
        solve_accelerations([sp.sin(x.diff(t, 2)), y.diff(t, 2)], [x, y])


def test_an_equation_that_is_not_an_expression_is_refused_as_an_equation():
    (x,) = coordinates("x")
    with pytest.raises(LagrangeTypeError, match=r"^equation is the string 'x'"):
        linear_in_accelerations(["x"], [x])
    with pytest.raises(LagrangeTypeError, match=r"^equation must be a sympy expression.*None"):
        solve_accelerations([None], [x])


def test_equations_not_given_as_a_list_are_refused_naming_the_argument():
    (x,) = coordinates("x")
    lone = x.diff(t, 2) + x
    with pytest.raises(LagrangeTypeError, match=r"^equations must be a list, got the expression"):
        linear_in_accelerations(lone, [x])
    with pytest.raises(LagrangeTypeError, match=r"^equations must be a list, got None"):
        solve_accelerations(None, [x])


# --- generalized_forces: one particle may be given as bare vectors ------------------------


def virtual_work_in_polar(r, phi):
    """Φ_r = F·e_r and Φ_φ = r F·e_φ for a constant force F = (F_x, F_y), worked by hand."""
    return [
        Fx * sp.cos(phi) + Fy * sp.sin(phi),
        r * (-Fx * sp.sin(phi) + Fy * sp.cos(phi)),
    ]


@pytest.mark.parametrize("as_functions", [True, False], ids=["functions of t", "symbols"])
def test_a_single_particle_may_be_given_as_bare_vectors(as_functions):
    if as_functions:
        r, phi = coordinates("r phi")
    else:
        r, phi = sp.symbols("r phi", real=True)
    force, position = sp.Matrix([Fx, Fy]), polar(r, phi)
    expected = virtual_work_in_polar(r, phi)
    for forces, positions in [
        (force, position),
        (force, [position]),
        ([force], position),
    ]:
        phi_found = generalized_forces(forces, positions, [r, phi])
        assert len(phi_found) == 2
        assert zero([a - b for a, b in zip(phi_found, expected, strict=True)])


def test_each_particle_adds_its_virtual_work_and_a_zero_force_adds_none():
    r, phi = coordinates("r phi")
    first = polar(r, phi)
    second = polar(2 * r, phi)  # a second particle twice as far out on the same ray
    found = generalized_forces([sp.Matrix([Fx, Fy]), 0], [first, second], [r, phi])
    assert zero([a - b for a, b in zip(found, virtual_work_in_polar(r, phi), strict=True)])
    # The push F0 e_φ on the outer particle: δW = F0 · 2r δφ.
    e_phi = sp.Matrix([-sp.sin(phi), sp.cos(phi)])
    found = generalized_forces([0, F0 * e_phi], [first, second], [r, phi])
    assert zero(found[0]) and zero(found[1] - 2 * r * F0)


def test_a_malformed_position_is_refused_naming_its_particle():
    r, phi = coordinates("r phi")
    good = polar(r, phi)
    with pytest.raises(PositionError, match=r"^position of particle 1 must have 2 or 3"):
        generalized_forces([0, 0], [good, [r]], [r, phi])
    with pytest.raises(LagrangeTypeError, match=r"^position of particle 0 must be a sympy Matrix"):
        generalized_forces([0], [None], [r, phi])


def test_forces_or_positions_not_given_as_lists_are_refused_naming_the_argument():
    r, phi = coordinates("r phi")
    with pytest.raises(LagrangeTypeError, match=r"^positions must be a list, got 'r'"):
        generalized_forces([0], "r", [r, phi])
    with pytest.raises(LagrangeTypeError, match=r"^forces must be a list, got None"):
        generalized_forces(None, [polar(r, phi)], [r, phi])


# --- variation and energy_function: what they refuse -------------------------------------


def test_the_variation_refuses_a_string_and_displacements_that_are_no_list():
    r, phi = coordinates("r phi")
    dr, dphi = sp.symbols("delta_r delta_phi")
    with pytest.raises(LagrangeTypeError, match=r"^the quantity to vary is the string 'f'"):
        variation("f", [r, phi], [dr, dphi])
    with pytest.raises(LagrangeTypeError, match=r"^deltas must be a list, got None"):
        variation(r * sp.cos(phi), [r, phi], None)
    with pytest.raises(LagrangeTypeError, match=r"^deltas must be a list, got None"):
        variation(polar(r, phi), [r, phi], None)
    # What it gives otherwise: δ(r cos φ) = cos φ δr − r sin φ δφ, by hand.
    assert zero(
        variation(r * sp.cos(phi), [r, phi], [dr, dphi])
        - (sp.cos(phi) * dr - r * sp.sin(phi) * dphi)
    )


def test_the_energy_function_refuses_a_lagrangian_that_is_not_an_expression():
    (x,) = coordinates("x")
    with pytest.raises(LagrangeTypeError, match=r"^the Lagrangian is the string 'L'"):
        energy_function("L", [x])
    with pytest.raises(LagrangeTypeError, match=r"^the Lagrangian must be a scalar expression"):
        energy_function([m * x.diff(t) ** 2 / 2], [x])
