"""Behaviour of lagrange_lib.equations that the mutation run showed no other test checked.

The expected values are worked by hand (the virtual work of a constant force on a particle in
polar coordinates, the pendulum's M q̈ = F), and each refused input must be named in the message.
"""

from __future__ import annotations

import re

import pytest
import sympy as sp

from lagrange_lib import (
    ConstraintError,
    LagrangeError,
    LagrangeTypeError,
    Particle,
    PositionError,
    SingularMassMatrixError,
    System,
    christoffel_forcing,
    coordinates,
    energy_function,
    generalized_forces,
    kinetic_energy_parts,
    linear_in_accelerations,
    pfaffian_form,
    polar,
    solve_accelerations,
    solve_with_multipliers,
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


# --- pfaffian_form: an equation is lhs − rhs, and each refusal names the constraint --------


def test_a_constraint_given_as_an_equation_is_read_as_its_left_side_minus_its_right():
    x, y = coordinates("x y")
    # x = 2y is f = x − 2y = 0: a = (∂f/∂x, ∂f/∂y) = (1, −2), a_t = ∂f/∂t = 0.
    a, a_t, holonomic = pfaffian_form(sp.Eq(x, 2 * y), [x, y])
    assert zero(a - sp.Matrix([[1, -2]])) and zero(a_t) and holonomic is True
    # A driven bead x = l cos ωt is f = x − l cos ωt: a = (1, 0), a_t = l ω sin ωt.
    w = sp.Symbol("omega", positive=True)
    a, a_t, holonomic = pfaffian_form(sp.Eq(x, l * sp.cos(w * t)), [x, y])
    assert zero(a - sp.Matrix([[1, 0]])) and zero(a_t - l * w * sp.sin(w * t))
    assert holonomic is True


def test_a_rolling_condition_is_a_velocity_constraint_and_not_holonomic():
    x, phi = coordinates("x phi")
    r = sp.Symbol("r", positive=True)
    # Rolling without slipping, ẋ = r φ̇: ẋ − r φ̇ = 0, so a = (1, −r) and a_t = 0.
    a, a_t, holonomic = pfaffian_form(sp.Eq(x.diff(t), r * phi.diff(t)), [x, phi])
    assert zero(a - sp.Matrix([[1, -r]])) and zero(a_t)
    assert holonomic is False


def test_a_refused_constraint_is_named_as_its_expression_equal_to_zero_or_by_its_label():
    x, y = coordinates("x y")
    accelerated = x.diff(t, 2) - y
    expected = re.escape(f"constraint {accelerated} = 0 contains an acceleration")
    with pytest.raises(ConstraintError, match=f"^{expected}"):
        pfaffian_form(accelerated, [x, y])
    # Given as ẍ = y, it is named by ẍ − y, the same expression.
    with pytest.raises(ConstraintError, match=f"^{expected}"):
        pfaffian_form(sp.Eq(x.diff(t, 2), y), [x, y])
    with pytest.raises(ConstraintError, match=r"^constraint the push contains an acceleration"):
        pfaffian_form(accelerated, [x, y], label="the push")


def test_a_constraint_that_is_not_an_expression_is_refused_as_a_constraint():
    (x,) = coordinates("x")
    with pytest.raises(LagrangeTypeError, match=r"^constraint is the string 'x'"):
        pfaffian_form("x", [x])


# --- solve_jointly: q̈ = M⁻¹ F ------------------------------------------------------------


def test_equations_listed_in_another_order_than_the_coordinates_are_solved_all_the_same():
    # Equation 1 holds ÿ and equation 2 ẍ: M = [[0, m], [m, 0]] has no diagonal, yet is regular.
    x, y = coordinates("x y")
    k = sp.Symbol("k", positive=True)
    found = solve_accelerations([m * y.diff(t, 2) + k * y, m * x.diff(t, 2) + k * x], [x, y])
    assert found == {x.diff(t, 2): -k * x / m, y.diff(t, 2): -k * y / m}


def test_a_mass_matrix_that_is_a_sum_of_terms_in_q_is_differentiated_term_by_term():
    # A bead m on the wire y = a x², the wire carried by a block M at x along the floor:
    # M(x) = M + m + 4a²m x², a sum whose last term alone depends on x. By hand,
    # (M + m + 4a²m x²) ẍ = −4a²m x ẋ² − 2 a g m x.
    (x,) = coordinates("x")
    block, a = sp.symbols("M a", positive=True)
    bead = Particle(m, sp.Matrix([x, a * x**2]))
    s = System([bead, Particle(block, sp.Matrix([x, 0]))], [x], potential=m * g * a * x**2)
    M, F = s.equations_of_motion
    assert sp.expand(M[0, 0] - (block + m + 4 * a**2 * m * x**2)) == 0
    by_hand = -4 * a**2 * m * x * x.diff(t) ** 2 - 2 * a * g * m * x
    assert sp.expand(F[0] - by_hand) == 0


def test_the_caldirola_kanai_lagrangian_gives_the_damped_oscillator():
    # L = e^{γt} (m ẋ²/2 − k x²/2): the mass matrix depends on t, yet nothing moves the
    # frame (b = 0, T₀ = 0). Lagrange's equation is ẍ + γ ẋ + (k/m) x = 0.
    (x,) = coordinates("x")
    k, gamma = sp.symbols("k gamma", positive=True)
    grow = sp.exp(gamma * t)
    s = System([Particle(m * grow, sp.Matrix([x, 0]))], [x], potential=k * grow * x**2 / 2)
    assert s.mass_matrix[0, 0].has(t)
    found = s.accelerations[x.diff(t, 2)]
    assert sp.simplify(found - (-gamma * x.diff(t) - k * x / m)) == 0


def test_a_christoffel_symbol_or_a_coefficient_of_velocity_equal_to_one_is_kept():
    # L = x ẋ² (M = 2x, Γ = ½ ∂ₓM = 1 exactly): d/dt(2x ẋ) − ẋ² = 0, so 2x ẍ = −ẋ².
    # L = t ẋ²/2 (∂ₜM = 1 exactly): d/dt(t ẋ) = 0, so t ẍ = −ẋ.
    (x,) = coordinates("x")
    zero = sp.Matrix([0])
    assert christoffel_forcing(sp.Matrix([[2 * x]]), zero, 0, 0, None, [x]) == sp.Matrix(
        [-(x.diff(t) ** 2)]
    )
    assert christoffel_forcing(sp.Matrix([[t]]), zero, 0, 0, None, [x]) == sp.Matrix([-x.diff(t)])


def test_forces_that_are_not_a_sequence_or_not_expressions_are_named():
    (x,) = coordinates("x")
    M, b = sp.Matrix([[m]]), sp.Matrix([0])
    with pytest.raises(LagrangeTypeError, match=r"^forces must be"):
        christoffel_forcing(M, b, 0, 0, 5, [x])
    message = "generalized force Φ for x(t) must be a scalar expression"
    with pytest.raises(LagrangeTypeError, match=re.escape(message)):
        christoffel_forcing(M, b, 0, 0, [[1, 2]], [x])


def test_a_kinetic_or_potential_part_that_is_not_an_expression_is_named():
    (x,) = coordinates("x")
    M, b = sp.Matrix([[m]]), sp.Matrix([0])
    with pytest.raises(LagrangeTypeError, match=re.escape("T₀ must be a scalar expression")):
        christoffel_forcing(M, b, [1, 2], 0, None, [x])
    with pytest.raises(LagrangeTypeError, match=re.escape("the potential must be a scalar")):
        christoffel_forcing(M, b, 0, [1, 2], None, [x])


def test_kinetic_energy_parts_name_the_masses_and_positions_they_refuse():
    x, y = coordinates("x y")
    r = sp.Matrix([x, y])
    with pytest.raises(LagrangeTypeError, match=re.escape("masses must be a list, got int 5.")):
        kinetic_energy_parts(5, [r], [x, y])
    with pytest.raises(
        LagrangeTypeError, match=re.escape("mass is the string 'm'; pass a sympy expression.")
    ):
        kinetic_energy_parts(["m"], [r], [x, y])
    with pytest.raises(
        PositionError,
        match=re.escape("particle position must have 2 or 3 Cartesian components, got 1."),
    ):
        kinetic_energy_parts([m], [[x]], [x, y])
    with pytest.raises(PositionError, match=re.escape("give one mass per position (2), got 1.")):
        kinetic_energy_parts([m], [r, 2 * r], [x, y])


@pytest.mark.parametrize("n", [3, 4, 5], ids=["adjugate", "LU", "LU of 5"])
def test_dependent_coordinates_are_refused_naming_them_on_either_branch_of_the_solve(n):
    # A particle at (q1 + q2, q3) and the rest each on a line: rows 1 and 2 of M are equal,
    # none is zero, so the solve itself finds M singular (by its determinant up to three
    # coordinates, by LU beyond).
    q = coordinates(" ".join(f"q{i}" for i in range(1, n + 1)))
    T = m * ((q[0] + q[1]).diff(t) ** 2 + q[2].diff(t) ** 2) / 2
    T += sum(m * c.diff(t) ** 2 / 2 for c in q[3:])
    qdd = [c.diff(t, 2) for c in q]
    M = sp.Matrix(n, n, lambda i, j: sp.diff(T, q[i].diff(t), q[j].diff(t)))
    assert all(any(M[i, j] != 0 for j in range(n)) for i in range(n)) and M.det() == 0
    names = ", ".join(f"q{i}(t)" for i in range(1, n + 1))
    message = f"the coordinates {names} are not independent; drop one."
    with pytest.raises(SingularMassMatrixError, match=re.escape(message)):
        solve_accelerations([M.row(i).dot(sp.Matrix(qdd)) for i in range(n)], q)


# --- solve_with_multipliers: M q̈ = F + aᵀ λ with a q̈ = c ---------------------------------


def test_multipliers_refuse_a_mass_matrix_with_a_zero_row_naming_its_coordinate():
    x, y = coordinates("x y")
    M = sp.diag(m, 0)  # y carries no kinetic energy
    with pytest.raises(SingularMassMatrixError, match=r"coordinate y\(t\) carries no kinetic"):
        solve_with_multipliers(M, sp.Matrix([0, 0]), sp.Matrix([[1, 0]]), [0], [x, y], ["x = 0"])


def test_three_dependent_constraints_are_refused_naming_them_all():
    x, y, z = coordinates("x y z")
    # Rows (1, 0, 0), (0, 1, 0) and their sum: a M⁻¹ aᵀ = aaᵀ/m has rank 2, not 3.
    a = sp.Matrix([[1, 0, 0], [0, 1, 0], [1, 1, 0]])
    labels = ["x = 0", "y = 0", "x + y = 0"]
    with pytest.raises(ConstraintError, match=r"^the constraints x = 0, y = 0, x \+ y = 0 are not"):
        solve_with_multipliers(m * sp.eye(3), sp.zeros(3, 1), a, sp.zeros(3, 1), [x, y, z], labels)


def test_four_dependent_constraints_are_refused_naming_them_all():
    # Beyond three constraints λ comes from an LU solve instead of the adjugate; a repeated
    # row must still be refused by name. Rows e₁, e₂, e₃ and e₁ + e₂: a aᵀ/m has rank 3.
    qs = coordinates("q1 q2 q3 q4")
    a = sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [1, 1, 0, 0]])
    labels = ["q1 = 0", "q2 = 0", "q3 = 0", "q1 + q2 = 0"]
    with pytest.raises(ConstraintError, match=r"^the constraints q1 = 0, q2 = 0, q3 = 0, q1 \+ q2"):
        solve_with_multipliers(m * sp.eye(4), sp.zeros(4, 1), a, sp.zeros(4, 1), qs, labels)


def test_four_constraints_each_holding_one_coordinate_cost_its_whole_force():
    qs = coordinates("q1 q2 q3 q4 q5")
    masses = sp.symbols("m1:6", positive=True)
    forces = sp.Matrix(sp.symbols("f1:6", real=True))
    # q_1 … q_4 held fixed (q̈_k = 0): m_k q̈_k = f_k + λ_k gives λ_k = −f_k;
    # q_5 is free, q̈_5 = f_5 / m_5.
    a = sp.eye(5)[:4, :]
    qdd, lam = solve_with_multipliers(
        sp.diag(*masses), forces, a, sp.zeros(4, 1), qs, ["q1", "q2", "q3", "q4"]
    )
    assert zero(lam - (-forces[:4, :]))
    assert zero(qdd - sp.Matrix([0, 0, 0, 0, forces[4] / masses[4]]))


def test_four_coupled_constraints_give_a_motion_that_obeys_both_equations():
    qs = coordinates("q1 q2 q3 q4 q5")
    M = sp.diag(m, 2 * m, m, m, m)
    F = sp.Matrix(sp.symbols("f1:6", real=True))
    # Neighbours move together, q̈_k + q̈_(k+1) = c_k; the answer must satisfy
    # M q̈ = F + aᵀ λ and a q̈ = c, which the test checks from its own input.
    a = sp.Matrix([[1, 1, 0, 0, 0], [0, 1, 1, 0, 0], [0, 0, 1, 1, 0], [0, 0, 0, 1, 1]])
    c = sp.Matrix([g, 0, -g, 2 * g])
    qdd, lam = solve_with_multipliers(M, F, a, c, qs, ["a", "b", "c", "d"])
    assert lam.shape == (4, 1) and qdd.shape == (5, 1)
    assert zero(M * qdd - F - a.T * lam)
    assert zero(a * qdd - c)
