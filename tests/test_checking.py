"""Self-check of answers: right, equivalent (rearranged, rescaled, gauge), wrong and where."""

from __future__ import annotations

import pytest
import sympy as sp

from lagrange_lib import LagrangeError, LagrangeTypeError, t
from lagrange_lib.catalogue import double_pendulum, simple_pendulum
from lagrange_lib.checking import check_acceleration, check_equation, check_lagrangian

S = simple_pendulum()
(PHI,) = S.coordinates
P = {p.name: p for p in S.parameters}
m, l, g = P["m"], P["l"], P["g"]
V = PHI.diff(t)
L = m * l**2 * V**2 / 2 + m * g * l * sp.cos(PHI)


def test_lagrangian_verdicts():
    assert check_lagrangian(L, S).status == "right"
    assert check_lagrangian(L / m, S).status == "equivalent"
    gauge = check_lagrangian(L + (sp.sin(PHI) * t).diff(t) + 3, S)
    assert gauge.status == "equivalent" and "time derivative" in gauge.message
    wrong = check_lagrangian(m * l**2 * V**2 / 2 - m * g * l * sp.cos(PHI), S)
    assert wrong.status == "wrong" and "remaining" in wrong.message and not wrong
    half = check_lagrangian(m * l**2 * V**2 + m * g * l * sp.cos(PHI), S)
    assert half.status == "wrong" and "phi_dot²" in half.message


def test_equation_verdicts():
    assert (
        check_equation(m * l**2 * PHI.diff(t, 2) + m * g * l * sp.sin(PHI), S, PHI).status
        == "right"
    )
    rearranged = check_equation(sp.Eq(PHI.diff(t, 2), -g / l * sp.sin(PHI)), S, PHI)
    assert rearranged.status == "equivalent" and rearranged
    wrong = check_equation(2 * m * l**2 * PHI.diff(t, 2) + m * g * l * sp.sin(PHI), S, PHI)
    assert wrong.status == "wrong" and "phi_ddot" in wrong.message
    d = double_pendulum()
    p1, p2 = d.coordinates
    assert check_equation(-3 * d.equations[1], d, p2).status == "equivalent"
    assert check_equation(d.equations[0], d, p2).status == "wrong"


def test_an_answer_with_a_third_derivative_or_an_unevaluated_one_is_judged_as_written():
    """A q⃛ is no term of a Lagrange equation, and d/dt cos φ is −sin φ φ̇ (chain rule).

    The numeric zero test gives each derivative of the answer its own number: replacing q̈
    first would turn q⃛ into the derivative of a number, 0, and accept the answer.
    """
    residual = m * l**2 * PHI.diff(t, 2) + m * g * l * sp.sin(PHI)
    assert check_equation(residual + PHI.diff(t, 3), S, PHI).status == "wrong"
    assert check_equation(residual + l * PHI.diff(t, 3) * V, S, PHI).status == "wrong"
    unevaluated = sp.Derivative(sp.cos(PHI), t)
    assert check_equation(residual + unevaluated, S, PHI).status == "wrong"
    assert check_equation(residual + unevaluated + sp.sin(PHI) * V, S, PHI).status == "right"


def test_acceleration_verdicts():
    assert check_acceleration(-g / l * sp.sin(PHI), S, PHI).status == "right"
    same = check_acceleration(-2 * g * sp.sin(PHI / 2) * sp.cos(PHI / 2) / l, S, PHI)
    assert same.status == "equivalent"
    wrong = check_acceleration(-g * sp.sin(PHI), S, PHI)
    assert wrong.status == "wrong" and "sample state" in wrong.message


def test_answers_are_never_parsed_from_text():
    with pytest.raises(LagrangeTypeError, match="string"):
        check_lagrangian("m*l**2*phi'**2/2", S)
    with pytest.raises(LagrangeError, match="does not know"):
        check_lagrangian(sp.Symbol("m") * V**2, S)
    with pytest.raises(LagrangeError, match="not a coordinate"):
        check_equation(L, S, sp.Function("psi")(t))
