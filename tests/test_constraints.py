"""Degrees of freedom n = 3N − K with K the number of independent constraints (§2-1)."""

from __future__ import annotations

import pytest
import sympy as sp

from lagrange_lib import (
    ConstraintError,
    LagrangeTypeError,
    classify_constraint,
    degrees_of_freedom,
    is_integrable,
    t,
)
from lagrange_lib import independent_constraints as K

x, y, z = sp.symbols("x y z", real=True)
x1, y1, z1, x2, y2, z2 = sp.symbols("x1 y1 z1 x2 y2 z2", real=True)
l, l1, l2, a = sp.symbols("l l1 l2 a", positive=True)


def test_simple_and_double_pendulum():
    assert degrees_of_freedom([z, x**2 + y**2 - l**2], [x, y, z]) == 1
    cons = [z1, z2, x1**2 + y1**2 - l1**2, (x2 - x1) ** 2 + (y2 - y1) ** 2 - l2**2]
    assert degrees_of_freedom(cons, [x1, y1, z1, x2, y2, z2]) == 2


def test_equations_are_accepted_as_eq():
    assert degrees_of_freedom([sp.Eq(z, 0), sp.Eq(x**2 + y**2, l**2)], [x, y, z]) == 1


def test_redundant_constraints_do_not_count():
    assert K([z, 2 * z], [x, y, z]) == 1
    assert K([z, x**2 + y**2 - l**2, 3 * z - (x**2 + y**2 - l**2)], [x, y, z]) == 2
    assert degrees_of_freedom([x - y, y - z, x - z], [x, y, z]) == 1


def test_rank_is_taken_on_the_constraint_set_not_off_it():
    # Off the set z = 0 the gradients (0,0,1) and (z,0,1+x) are independent; on it they are not.
    assert K([z, z + x * z], [x, y, z]) == 1
    # (x^2+y^2-l^2)^2 has a vanishing gradient on the circle: it adds nothing.
    assert K([z, x**2 + y**2 - l**2, (x**2 + y**2 - l**2) ** 2], [x, y, z]) == 2


def test_rigid_body_of_three_particles_has_six_degrees_of_freedom():
    pts = sp.symbols("x1:4 y1:4 z1:4", real=True)
    X, Y, Z = pts[0:3], pts[3:6], pts[6:9]
    d = lambda i, j: (X[i] - X[j]) ** 2 + (Y[i] - Y[j]) ** 2 + (Z[i] - Z[j]) ** 2 - a**2  # noqa: E731
    assert degrees_of_freedom([d(0, 1), d(1, 2), d(0, 2)], list(pts)) == 6


def test_time_dependent_constraint_counts_like_any_other():
    length = sp.Function("l", positive=True)(t)
    assert degrees_of_freedom([z, x**2 + y**2 - length**2], [x, y, z]) == 1
    assert degrees_of_freedom([z, x - sp.cos(t)], [x, y, z]) == 1


def test_no_constraints_leaves_every_coordinate_free():
    assert degrees_of_freedom([], [x, y, z]) == 3


def test_errors_name_the_problem():
    with pytest.raises(ConstraintError, match="consistent"):
        degrees_of_freedom([x**2 + y**2 + 1], [x, y, z])
    with pytest.raises(ConstraintError, match="involves none of the coordinates"):
        degrees_of_freedom([l - 2], [x, y, z])
    with pytest.raises(LagrangeTypeError, match="string"):
        degrees_of_freedom(["x - y"], [x, y, z])
    q = sp.Function("q")(t)
    with pytest.raises(ConstraintError, match="velocities"):
        degrees_of_freedom([q.diff(t) - 1], [q])
    with pytest.raises(ConstraintError, match="twice"):
        degrees_of_freedom([x], [x, x])
    with pytest.raises(ConstraintError, match="not a coordinate symbol"):
        degrees_of_freedom([x], [x + y])


# --- kinds of constraint (§2-7) --------------------------------------------------------

X, Y, TH, PH = (sp.Function(n)(t) for n in ("x", "y", "theta", "phi"))
R = sp.Symbol("R", positive=True)


def test_pendulum_constraints_are_holonomic_and_scleronomic():
    for c in (z, x**2 + y**2 - l**2):
        kind = classify_constraint(c, [x, y, z])
        assert kind.holonomic and kind.scleronomic and not kind.rheonomic


def test_time_dependent_constraints_are_rheonomic():
    length = sp.Function("l", positive=True)(t)
    assert classify_constraint(x**2 + y**2 - length**2, [x, y, z]).rheonomic
    w = sp.Symbol("omega", positive=True)
    # Bead on a hoop turning at ω: the bead stays in the hoop's turning plane.
    hoop_plane = x * sp.sin(w * t) - y * sp.cos(w * t)
    kind = classify_constraint(hoop_plane, [x, y, z])
    assert kind.holonomic and kind.rheonomic and "rheonomic" in kind.kind


def test_knife_edge_and_rolling_coin_are_not_holonomic():
    knife = sp.sin(TH) * X.diff(t) - sp.cos(TH) * Y.diff(t)
    kind = classify_constraint(knife, [X, Y, TH])
    assert not kind.holonomic and kind.integrable is False and "non-holonomic" in kind.kind
    x_, y_, th_, ph_ = sp.symbols("x y theta phi")
    coin = [[1, 0, 0, -R * sp.cos(th_)], [0, 1, 0, -R * sp.sin(th_)]]
    assert is_integrable(coin, [x_, y_, th_, ph_]) is False
    assert is_integrable([coin[0]], [x_, y_, th_, ph_]) is False


def test_integrable_forms_are_holonomic_even_with_an_integrating_factor():
    x_, y_, z_, ph_ = sp.symbols("x y z phi")
    assert is_integrable([[1, 0, -R]], [x_, y_, ph_])  # rolling straight: x = R φ + c
    assert is_integrable([[y_, -x_]], [x_, y_])  # y dx − x dy = y² d(x/y)
    assert is_integrable([[z_, z_, 1]], [x_, y_, z_])  # z(dx + dy + dz/z): factor 1/z
    assert is_integrable([[y_ * z_, x_ * z_, x_ * y_]], [x_, y_, z_])  # d(xyz)
    assert not is_integrable([[y_, x_ * z_, 1]], [x_, y_, z_])
    wheel = X.diff(t) - R * PH.diff(t)
    kind = classify_constraint(wheel, [X, PH])
    assert kind.holonomic and kind.scleronomic and kind.pfaffian == (1, -R, 0)
    ratio = Y * X.diff(t) - X * Y.diff(t)
    assert classify_constraint(ratio, [X, Y]).holonomic


def test_inequalities_and_non_linear_velocity_constraints_are_non_holonomic():
    assert not classify_constraint(sp.Le(x**2 + y**2, l**2), [x, y]).holonomic
    speed = X.diff(t) ** 2 + Y.diff(t) ** 2 - 1
    assert not classify_constraint(speed, [X, Y]).holonomic


def test_pfaffian_form_errors_name_the_problem():
    x_, y_ = sp.symbols("x y")
    with pytest.raises(ConstraintError, match="form 0 has 3 coefficients for 2 variables"):
        is_integrable([[1, 2, 3]], [x_, y_])
    with pytest.raises(ConstraintError, match="once each"):
        is_integrable([[1, 2]], [x_, x_])
    with pytest.raises(ConstraintError, match="velocities"):
        classify_constraint(sp.Derivative(sp.Function("q")(t), t), [x, y])


def test_a_velocity_constraint_whose_coefficients_depend_on_time_is_rheonomic():
    """t ẋ + (1 − t) ẏ = 0: the sum of its coefficients is free of t, each one is not.

    By hand, with t as a third variable: ω = t dx + (1 − t) dy, dω = dt∧dx − dt∧dy and
    ω∧dω = dx∧dy∧dt ≠ 0, so the form is not integrable (non-holonomic), and it is rheonomic.
    """
    kind = classify_constraint(t * X.diff(t) + (1 - t) * Y.diff(t), [X, Y])
    assert kind.rheonomic and not kind.holonomic
    assert "non-holonomic" in kind.kind and "rheonomic" in kind.kind
    assert not is_integrable([[t, 1 - t, 0]], [x, y, t])
    steady = classify_constraint(X.diff(t) + Y.diff(t), [X, Y])
    assert steady.holonomic and not steady.rheonomic
