"""Generalized coordinates, their validation, and the standard maps (§2-1, §2-6)."""

from __future__ import annotations

import pytest
import sympy as sp

from lagrange_lib import (
    CoordinateError,
    LagrangeError,
    LagrangeTypeError,
    check_coordinates,
    coordinates,
    cylindrical,
    polar,
    spherical,
    t,
)


def test_coordinates_are_functions_of_t_and_always_a_tuple():
    (phi,) = coordinates("phi")
    q1, q2 = coordinates("q1, q2")
    assert phi.args == (t,) and phi.diff(t) != 0
    assert isinstance(coordinates("x"), tuple)
    assert (q1, q2) == coordinates(["q1", "q2"])


@pytest.mark.parametrize("names", ["", "q q", "1q", "a b a"])
def test_bad_names_are_refused(names):
    with pytest.raises(CoordinateError):
        coordinates(names)


def test_check_coordinates_names_the_bad_one():
    q1, q2 = coordinates("q1 q2")
    x = sp.Symbol("x")
    with pytest.raises(CoordinateError, match="x is not a function of t"):
        check_coordinates([q1, x])
    with pytest.raises(CoordinateError, match="q1\\(t\\) appears twice"):
        check_coordinates([q1, q1])
    with pytest.raises(LagrangeTypeError, match="string"):
        check_coordinates("q1 q2")
    f = sp.Function("f")(t, x)
    with pytest.raises(CoordinateError, match="not a function of t alone"):
        check_coordinates([f])


def test_library_errors_are_value_or_type_errors():
    assert issubclass(LagrangeError, ValueError)
    assert issubclass(LagrangeTypeError, TypeError)


def test_standard_maps_have_unit_radius_identities():
    r, theta, phi, rho, z = sp.symbols("r theta phi rho z", positive=True)
    assert sp.simplify((polar(r, phi).T * polar(r, phi))[0]) == r**2
    assert sp.simplify((cylindrical(rho, phi, z).T * cylindrical(rho, phi, z))[0]) == rho**2 + z**2
    assert sp.simplify((spherical(r, theta, phi).T * spherical(r, theta, phi))[0]) == r**2


def test_lines_puts_one_equation_per_line_and_cuts_long_sums_between_terms():
    from lagrange_lib import catalogue, lines
    from lagrange_lib.coordinates import _width

    pendulum = catalogue.double_pendulum()
    shown = lines([sp.Eq(e, 0) for e in pendulum.equations], width=40)
    rows = shown.latex_rows()
    assert len(rows) > len(pendulum.equations)  # each equation on at least one line
    assert sum(row.endswith("= 0") for row in rows) == len(pendulum.equations)
    # Every term of every equation is printed once, on some line.
    terms = [term for e in pendulum.equations for term in sp.Add.make_args(e)]
    assert all(any(sp.latex(term) in row for row in rows) for term in terms if _width(term) <= 40)
    latex = shown._repr_latex_()
    assert latex.startswith(r"$\displaystyle \begin{aligned}") and latex.endswith(r"\end{aligned}$")
    short = lines({sp.Symbol("x"): 1}, sp.Eq(sp.Symbol("y"), 2))
    assert short.latex_rows() == ["x &= 1", "y &= 2"]


def test_total_time_derivative_is_the_chain_rule_on_plain_symbols():
    # Against sympy's own d/dt of the same expression written with functions of t.
    from lagrange_lib import total_time_derivative

    q1, q2 = coordinates("q1 q2")
    Q = sp.symbols("Q1 Q2", real=True)
    V = sp.symbols("V1 V2", real=True)
    A = sp.symbols("A1 A2", real=True)
    back = {**dict(zip(Q, (q1, q2), strict=True))}
    back |= {v: q.diff(t) for v, q in zip(V, (q1, q2), strict=True)}
    back |= {a: q.diff(t, 2) for a, q in zip(A, (q1, q2), strict=True)}
    f = V[0] ** 2 * sp.cos(Q[1]) + t * Q[0] * V[1] + sp.exp(t) * Q[1] ** 3
    by_chain_rule = total_time_derivative(f, Q, V, A).xreplace(back)
    by_sympy = f.xreplace(back).diff(t)
    assert sp.simplify(by_chain_rule - by_sympy) == 0
    # A Matrix is differentiated entry by entry; a function of t alone gives its derivative.
    column = total_time_derivative(sp.Matrix([Q[0] * V[0], sp.sin(t)]), Q, V, A)
    assert column == sp.Matrix([V[0] ** 2 + Q[0] * A[0], sp.cos(t)])
    with pytest.raises(LagrangeError, match="q has 2 symbols, qdot 1"):
        total_time_derivative(f, Q, V[:1], A)
    with pytest.raises(LagrangeTypeError, match="qdot must be a list"):
        total_time_derivative(f, Q, "V1 V2", A)


def test_cross_z_is_the_torque_about_the_origin():
    from lagrange_lib import PositionError, cross_z

    x, y, fx, fy = sp.symbols("x y F_x F_y", real=True)
    # The z component of the 3-d cross product, by sympy's own Matrix.cross.
    full = sp.Matrix([x, y, 0]).cross(sp.Matrix([fx, fy, 0]))
    assert sp.expand(cross_z(sp.Matrix([x, y]), [fx, fy]) - full[2]) == 0
    assert full[0] == full[1] == 0
    # A radial force has no torque; a unit tangential push at r = 2 has torque 2.
    phi = sp.Symbol("phi", real=True)
    e_r, e_phi = [sp.cos(phi), sp.sin(phi)], [-sp.sin(phi), sp.cos(phi)]
    assert sp.simplify(cross_z([2 * c for c in e_r], e_r)) == 0
    assert sp.simplify(cross_z([2 * c for c in e_r], e_phi)) == 2
    assert cross_z([1.0, 2.0], [3.0, 4.0]) == -2.0
    with pytest.raises(PositionError, match="b has 3 components"):
        cross_z([x, y], [fx, fy, 0])
