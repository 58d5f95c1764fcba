"""Behaviour of lagrange_lib.checking that the mutation run showed no other test checked.

The expected values are worked by hand (Newton's equations of the pendulums, L = E_c − U of a
particle in polar coordinates) or are the differences the test itself builds into an answer.
"""

from __future__ import annotations

import re

import pytest
import sympy as sp

from lagrange_lib import LagrangeError, LagrangeTypeError, Particle, System, coordinates, t
from lagrange_lib.catalogue import (
    central_force,
    damped_pendulum,
    pendulum_on_cart,
    simple_pendulum,
)
from lagrange_lib.checking import check_acceleration, check_equation, check_lagrangian

# The simple pendulum, worked by hand: x = l sin φ, y = l cos φ (y down), U = −m g y.
S = simple_pendulum()
(PHI,) = S.coordinates
m, l, g = (sp.Symbol(name, positive=True) for name in ("m", "l", "g"))
V, A = PHI.diff(t), PHI.diff(t, 2)
L_HAND = m * l**2 * V**2 / 2 + m * g * l * sp.cos(PHI)
EQ_HAND = m * l**2 * A + m * g * l * sp.sin(PHI)  # d/dt ∂L/∂φ̇ − ∂L/∂φ
ACC_HAND = -g / l * sp.sin(PHI)
# sin φ written with the half-angle tangent: tan(φ/2)(1 + cos φ) = sin φ for every φ.
SIN_BY_HALF_ANGLE = sp.tan(PHI / 2) * (1 + sp.cos(PHI))


def same(a, b) -> bool:
    return sp.simplify(sp.expand(a - b)) == 0


def same_terms(found: dict, expected: dict) -> bool:
    return set(found) == set(expected) and all(same(found[k], expected[k]) for k in expected)


def blamed(message: str) -> set:
    """The groups of terms a wrong verdict's message points at."""
    assert message.startswith("look again at ") and message.endswith(
        ": they differ from the correct ones."
    )
    return set(re.findall(r"the (\S+(?: \S+)*?) terms", message))


def message_of(excinfo) -> str:
    return str(excinfo.value)


# --- the verdicts say what was checked -------------------------------------------------------


def test_right_verdicts_name_what_the_answer_is():
    eq = check_equation(EQ_HAND, S, PHI)
    assert eq.status == "right" and eq.message == "this is Lagrange's equation for phi(t)."
    acc = check_acceleration(ACC_HAND, S, PHI)
    assert acc.status == "right" and acc.message == "this is the acceleration of phi(t)."
    lag = check_lagrangian(L_HAND, S)
    assert lag.status == "right" and lag.message == "this is L = E_c − U."


def test_an_equation_divided_by_the_mass_is_equivalent_and_the_factor_is_reported():
    verdict = check_equation(EQ_HAND / m, S, PHI)
    assert verdict.status == "equivalent"
    assert same(verdict.details["factor"], 1 / m)
    assert verdict.message == "the same equation, multiplied by 1/m (or rearranged)."


def test_an_acceleration_in_another_form_is_reported_as_written_differently():
    verdict = check_acceleration(-2 * g * sp.sin(PHI / 2) * sp.cos(PHI / 2) / l, S, PHI)
    assert verdict.status == "equivalent"
    assert verdict.message == "the same acceleration, written differently."


def test_a_rescaled_lagrangian_is_equivalent_and_the_message_gives_the_factor():
    verdict = check_lagrangian(2 * L_HAND, S)
    assert verdict.status == "equivalent"
    assert verdict.message == "2 times a valid Lagrangian: the same equations of motion."


def test_the_notebook_display_marks_right_and_equivalent_with_a_tick_and_wrong_with_a_cross():
    right = check_lagrangian(L_HAND, S)
    equivalent = check_lagrangian(L_HAND / m, S)
    wrong = check_lagrangian(L_HAND + m * g * l * sp.sin(PHI), S)
    assert right._repr_markdown_() == f"**✔ right** — {right.message}"
    assert equivalent._repr_markdown_() == f"**✔ equivalent** — {equivalent.message}"
    assert wrong._repr_markdown_() == f"**✘ wrong** — {wrong.message}"


# --- what is not equivalent ------------------------------------------------------------------


def test_an_empty_answer_is_wrong_not_zero_times_the_right_one():
    """0 = 0 holds on every motion, and a constant Lagrangian has no equations of motion."""
    assert check_equation(sp.Integer(0), S, PHI).status == "wrong"
    assert check_lagrangian(sp.Integer(5), S).status == "wrong"


def test_an_equation_multiplied_by_the_time_is_not_a_constant_multiple():
    assert check_equation(t * EQ_HAND, S, PHI).status == "wrong"


@pytest.mark.parametrize("value", [sp.Rational(-3, 2), sp.Integer(0), sp.Rational(3, 2)])
@pytest.mark.parametrize("rate", [V, A], ids=["velocity", "acceleration"])
def test_an_answer_right_only_at_one_velocity_or_acceleration_is_wrong(rate, value):
    """The zero test samples generic states, not one fixed value of φ̇ or φ̈."""
    assert check_equation(EQ_HAND + m * l**2 * (rate - value), S, PHI).status == "wrong"


# --- where a wrong answer goes wrong ---------------------------------------------------------


def test_an_extra_drag_like_term_is_located_among_the_velocity_terms():
    verdict = check_equation(EQ_HAND + 3 * m * l * V, S, PHI)
    assert verdict.status == "wrong"
    assert blamed(verdict.message) == {"phi_dot"}
    assert same(verdict.details["expected"], EQ_HAND)
    assert same_terms(verdict.details["differences"], {"phi_dot": 3 * m * l * V})


def test_a_missing_group_of_terms_is_located_and_its_difference_kept_for_the_instructor():
    verdict = check_equation(m * l**2 * A, S, PHI)
    assert verdict.status == "wrong"
    assert blamed(verdict.message) == {"remaining"}
    assert same_terms(verdict.details["differences"], {"remaining": -m * g * l * sp.sin(PHI)})


def test_several_wrong_terms_of_one_kind_are_summed_in_one_difference():
    extra = m * g * PHI + g * l * PHI**2
    verdict = check_equation(EQ_HAND + extra, S, PHI)
    assert blamed(verdict.message) == {"remaining"}
    assert same_terms(verdict.details["differences"], {"remaining": extra})


def test_an_equation_off_by_one_is_located_in_the_remaining_terms():
    verdict = check_equation(EQ_HAND + 1, S, PHI)
    assert blamed(verdict.message) == {"remaining"}
    assert same_terms(verdict.details["differences"], {"remaining": sp.Integer(1)})


def test_a_group_written_in_another_form_is_not_blamed():
    """sin φ = 2 sin(φ/2) cos(φ/2): only the doubled acceleration term is wrong."""
    answer = 2 * m * l**2 * A + 2 * m * g * l * sp.sin(PHI / 2) * sp.cos(PHI / 2)
    verdict = check_equation(answer, S, PHI)
    assert verdict.status == "wrong"
    assert blamed(verdict.message) == {"phi_ddot"}
    assert same_terms(verdict.details["differences"], {"phi_ddot": m * l**2 * A})


def test_velocity_terms_are_labelled_by_their_power():
    verdict = check_equation(EQ_HAND + m * l * V**3 + m * l * V**2, S, PHI)
    assert blamed(verdict.message) == {"phi_dot²", "phi_dot^3"}
    assert same_terms(
        verdict.details["differences"], {"phi_dot²": m * l * V**2, "phi_dot^3": m * l * V**3}
    )


def test_a_wrong_lagrangian_keeps_the_correct_one_and_the_difference():
    answer = m * l**2 * V**2 / 2 - m * g * l * sp.cos(PHI)
    verdict = check_lagrangian(answer, S)
    assert verdict.status == "wrong"
    assert same(verdict.details["expected"], L_HAND)
    assert same_terms(verdict.details["differences"], {"remaining": -2 * m * g * l * sp.cos(PHI)})


def test_a_wrong_acceleration_keeps_the_correct_one_and_reports_both_at_one_state():
    verdict = check_acceleration(2 * ACC_HAND, S, PHI)
    assert verdict.status == "wrong"
    assert same(verdict.details["expected"], ACC_HAND)
    mine, ours = map(float, re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", verdict.message))
    assert mine == pytest.approx(2 * ours, rel=1e-3)
    # The same answer gets the same message: the sample state is reproducible.
    assert check_acceleration(2 * ACC_HAND, S, PHI).message == verdict.message


# --- forces that the Lagrangian leaves out ---------------------------------------------------


def test_a_gauge_term_is_equivalent_also_with_a_drag_force():
    """Damped pendulum: the drag −b v on the mass gives Φ_φ = −b l² φ̇ on both sides."""
    D = damped_pendulum()
    (phi,) = D.coordinates
    L = m * l**2 * phi.diff(t) ** 2 / 2 + m * g * l * sp.cos(phi)
    verdict = check_lagrangian(L + (t * sp.sin(phi)).diff(t), D)
    assert verdict.status == "equivalent"
    assert "time derivative" in verdict.message


def test_an_acceleration_may_depend_on_the_velocities():
    """Newton for the damped pendulum: m l φ̈ = −m g sin φ − b l φ̇."""
    D = damped_pendulum()
    (phi,) = D.coordinates
    b = sp.Symbol("b", positive=True)
    answer = -g / l * sp.sin(phi) - b / m * phi.diff(t)
    assert check_acceleration(answer, D, phi).status == "right"


# --- an undefined potential U(r) -------------------------------------------------------------


def test_answers_with_the_systems_own_undefined_potential():
    """A particle in a central potential U(r): L = m (ṙ² + r² φ̇²)/2 − U(r), r̈ = r φ̇² − U'/m."""
    C = central_force()
    r, phi = C.coordinates
    (mc,) = C.parameters
    U = sp.Function("U")(r)
    kinetic = mc * (r.diff(t) ** 2 + r**2 * phi.diff(t) ** 2) / 2
    assert check_lagrangian(kinetic - U, C).status == "right"
    flipped = check_lagrangian(kinetic + U, C)
    assert flipped.status == "wrong"
    assert same_terms(flipped.details["differences"], {"remaining": 2 * U})
    acc = r * phi.diff(t) ** 2 - U.diff(r) / mc
    assert check_acceleration(acc, C, r).status == "right"
    # With U unknown there are no numbers to show: the message says only that it differs.
    wrong = check_acceleration(r * phi.diff(t) ** 2 + U.diff(r) / mc, C, r)
    assert wrong.status == "wrong"
    assert wrong.message == "it differs from the correct acceleration."
    assert same(wrong.details["expected"], acc)


# --- zero tests the symbolic rules cannot settle ---------------------------------------------


def test_answers_that_only_a_numeric_zero_test_recognizes_are_accepted():
    """tan(φ/2)(1 + cos φ) = sin φ is an identity that sympy.simplify does not find."""
    assert sp.simplify(SIN_BY_HALF_ANGLE - sp.sin(PHI)) != 0  # what makes this case hard
    acc = check_acceleration(-g / l * SIN_BY_HALF_ANGLE, S, PHI)
    assert acc.status == "equivalent"
    eq = check_equation(m * l**2 * A + m * g * l * SIN_BY_HALF_ANGLE, S, PHI)
    assert eq.status == "right"
    lag = check_lagrangian(L_HAND + m * (SIN_BY_HALF_ANGLE - sp.sin(PHI)), S)
    assert lag.status == "right"


@pytest.mark.parametrize("order", [2, 3, 4])
def test_the_numeric_zero_test_gives_every_derivative_a_number_of_its_own(order):
    """A zero that only the numbers see, multiplied by φ̈, φ⃛ or φ⁗, is still zero.

    Each derivative in the answer needs its own number; one left as a symbol (or turned into
    the derivative of a number) cannot be evaluated, and the right answer would be refused.
    """
    hidden_zero = SIN_BY_HALF_ANGLE - sp.sin(PHI)
    answer = EQ_HAND + PHI.diff(t, order) * hidden_zero
    assert check_equation(answer, S, PHI).status == "right"
    # Two higher derivatives at once: they are numbered in a fixed order.
    both = EQ_HAND + (PHI.diff(t, 3) + PHI.diff(t, 4) * V) * hidden_zero
    assert check_equation(both, S, PHI).status == "right"


# --- refused answers name the argument and the culprit ---------------------------------------


def test_a_non_expression_answer_is_refused_naming_the_argument():
    with pytest.raises(LagrangeTypeError, match=r"^the Lagrangian must be a sympy expression"):
        check_lagrangian(None, S)
    with pytest.raises(LagrangeTypeError, match=r"^the equation must be a scalar expression"):
        check_equation([EQ_HAND], S, PHI)
    with pytest.raises(LagrangeTypeError, match=r"^the acceleration must be a sympy expression"):
        check_acceleration(None, S, PHI)


def test_an_eq_is_refused_where_an_expression_is_due():
    with pytest.raises(LagrangeError, match=r"give the Lagrangian itself, not an Eq"):
        check_lagrangian(sp.Eq(sp.Symbol("L"), L_HAND), S)
    with pytest.raises(LagrangeError, match=r"give the acceleration itself .*, not an Eq"):
        check_acceleration(sp.Eq(A, ACC_HAND), S, PHI)


def test_an_acceleration_containing_an_acceleration_is_refused():
    with pytest.raises(LagrangeError, match=r"may not contain accelerations; solve for it"):
        check_acceleration((A + ACC_HAND) / 2, S, PHI)


def test_an_unknown_coordinate_is_refused_with_the_systems_coordinates_listed():
    C = pendulum_on_cart()
    psi = sp.Function("psi")(t)
    expected = r"^psi\(t\) is not a coordinate of the system \(x\(t\), theta\(t\)\)\.$"
    with pytest.raises(LagrangeError, match=expected):
        check_equation(C.equations[0], C, psi)
    with pytest.raises(LagrangeError, match=expected):
        check_acceleration(sp.Integer(0), C, psi)


def test_an_unknown_symbol_is_named_and_the_systems_parameters_are_listed():
    k = sp.Symbol("k")
    for check, what in [
        (lambda e: check_lagrangian(e, S), "the Lagrangian"),
        (lambda e: check_equation(e, S, PHI), "the equation"),
        (lambda e: check_acceleration(e, S, PHI), "the acceleration"),
    ]:
        with pytest.raises(LagrangeError) as excinfo:
            check(k * PHI)
        head = f"{what} uses k, which the system does not know; its parameters are "
        msg = message_of(excinfo)
        assert msg.startswith(head) and msg.endswith(".")
        assert set(msg[len(head) : -1].split(", ")) == {"m", "l", "g"}


def test_several_unknown_symbols_are_all_named_in_order():
    a, k = sp.symbols("a k")
    with pytest.raises(LagrangeError, match=r"^the Lagrangian uses a, k, which the system"):
        check_lagrangian(k * V**2 + a * PHI, S)


def test_a_parameter_lookalike_gets_a_hint_about_assumptions():
    """sympy's plain Symbol("m") is not the system's positive m."""
    with pytest.raises(LagrangeError) as excinfo:
        check_lagrangian(sp.Symbol("m") * l**2 * V**2 / 2, S)
    assert message_of(excinfo).startswith(
        "the Lagrangian uses m, which the system does not know (a symbol of the same name but "
        "other assumptions: take the system's own, e.g. {p.name: p for p in system.parameters}); "
        "its parameters are "
    )


def test_a_system_without_parameters_says_so():
    (x,) = coordinates("x")
    free = System([Particle(1, sp.Matrix([x, 0]))], (x,), potential=x**2 / 2)
    with pytest.raises(LagrangeError) as excinfo:
        check_lagrangian(sp.Symbol("k") * x**2, free)
    assert message_of(excinfo) == (
        "the Lagrangian uses k, which the system does not know; its parameters are none."
    )


def test_an_unknown_function_of_time_is_named_with_the_systems_coordinates():
    C = pendulum_on_cart()
    psi, f = sp.Function("psi")(t), sp.Function("f")(t)
    with pytest.raises(LagrangeError) as excinfo:
        check_lagrangian(C.lagrangian + psi**2 + f, C)
    assert message_of(excinfo) == (
        "the Lagrangian uses f(t), psi(t), which is not a coordinate of the system "
        "(x(t), theta(t))."
    )


def test_a_coordinate_absent_from_the_potential_may_be_used():
    """The cart's x carries kinetic energy only: E_c = (M + m) ẋ²/2 + m l ẋ θ̇ cos θ + m l² θ̇²/2."""
    C = pendulum_on_cart()
    x, theta = C.coordinates
    M, mm, ll, gg = (sp.Symbol(n, positive=True) for n in ("M", "m", "l", "g"))
    xd, thd = x.diff(t), theta.diff(t)
    kinetic = (M + mm) * xd**2 / 2 + mm * ll * xd * thd * sp.cos(theta) + mm * ll**2 * thd**2 / 2
    assert check_lagrangian(kinetic + mm * gg * ll * sp.cos(theta), C).status == "right"
