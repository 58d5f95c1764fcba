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
