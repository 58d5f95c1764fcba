"""Behaviour of lagrange_lib.constraints that the mutation run showed no other test checked.

Single arguments given without a list, the wording of refusals, the time dependence of
inequality and velocity constraints, Frobenius' test with many allowed directions, and the
numeric search for points on the constraint set.
"""

from __future__ import annotations

import itertools
import json
import os
import re
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
import sympy as sp

import lagrange_lib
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
l, R = sp.symbols("l R", positive=True)
X, Y, TH, PH = (sp.Function(n)(t) for n in ("x", "y", "theta", "phi"))
px, py, pth = sp.symbols("x y theta")  # plain symbols for Pfaffian forms


def frobenius_integrable(coefficients, variables) -> bool:
    """ω ∧ dω = 0 for the single form ω = Σ a_i dx_i, component by component.

    The (i, j, k) component of ω ∧ dω is the cyclic sum
    a_i (∂_j a_k − ∂_k a_j) + a_j (∂_k a_i − ∂_i a_k) + a_k (∂_i a_j − ∂_j a_i).
    """
    a = [sp.sympify(c) for c in coefficients]
    d = sp.diff
    for i, j, k in itertools.combinations(range(len(variables)), 3):
        xi, xj, xk = variables[i], variables[j], variables[k]
        component = (
            a[i] * (d(a[k], xj) - d(a[j], xk))
            + a[j] * (d(a[i], xk) - d(a[k], xi))
            + a[k] * (d(a[j], xi) - d(a[i], xj))
        )
        if sp.simplify(component) != 0:
            return False
    return True


# --- arguments given without a list ---------------------------------------------------------


def test_a_single_constraint_and_a_single_coordinate_need_no_list():
    # A particle on a sphere: 3 − 1 = 2 degrees of freedom; a bead fixed at x = l: 1 − 1 = 0.
    assert degrees_of_freedom(x**2 + y**2 + z**2 - l**2, [x, y, z]) == 2
    assert degrees_of_freedom(x - l, x) == 0
    assert K(sp.Eq(x, l), x) == 1
    assert degrees_of_freedom([z, x**2 + y**2 - l**2], sp.Tuple(x, y, z)) == 1
    kind = classify_constraint(x**2 - l**2, x)
    assert kind.holonomic is True and kind.rheonomic is False


def test_pfaffian_forms_accept_a_single_variable_a_tuple_and_a_matrix():
    # dx = 0 integrates to x = c; y dx − x dy = y² d(x/y); the knife edge does not integrate.
    assert is_integrable([[1]], px) is True
    assert is_integrable([[py, -px]], sp.Tuple(px, py)) is True
    assert is_integrable(sp.Matrix([[py, -px]]), [px, py]) is True
    knife = sp.Matrix([[sp.sin(pth), -sp.cos(pth), 0]])
    assert is_integrable(knife, [px, py, pth]) is False


# --- refusals name what is wrong ------------------------------------------------------------


def test_constraints_that_are_not_a_list_of_real_expressions_are_refused_by_name():
    with pytest.raises(LagrangeTypeError, match="constraints must be a list"):
        degrees_of_freedom(5, [x])
    with pytest.raises(ConstraintError, match="constraint 1 is False: an Eq that sympy already"):
        degrees_of_freedom([z, sp.Eq(1, 2)], [x, y, z])
    with pytest.raises(ConstraintError, match="constraint 0 is True: an Eq that sympy already"):
        K([sp.Eq(x, x)], [x])
    with pytest.raises(LagrangeTypeError, match="constraint 1 must be a scalar expression"):
        degrees_of_freedom([z, [x]], [x, y, z])
    complex_constraint = x - sp.I * y
    with pytest.raises(ConstraintError, match=re.escape(f"constraint {complex_constraint} = 0")):
        degrees_of_freedom([z, complex_constraint], [x, y, z])
    with pytest.raises(ConstraintError, match="is complex"):
        K([x**2 + sp.I], [x])


def test_missing_or_malformed_cartesian_coordinates_are_refused_by_name():
    with pytest.raises(LagrangeTypeError, match="the Cartesian coordinates must be a list"):
        degrees_of_freedom([x], 5)
    with pytest.raises(ConstraintError, match="give the Cartesian coordinates"):
        degrees_of_freedom([x], [])
    with pytest.raises(ConstraintError, match="give the Cartesian coordinates"):
        classify_constraint(x, [])


def test_malformed_pfaffian_forms_and_variables_are_refused_by_name():
    with pytest.raises(LagrangeTypeError, match="variables must be a list"):
        is_integrable([[1]], 5)
    with pytest.raises(ConstraintError, match="give the variables of the forms"):
        is_integrable([[1]], [])
    with pytest.raises(LagrangeTypeError, match="forms must be a list"):
        is_integrable(5, [px])
    with pytest.raises(ConstraintError, match="give at least one Pfaffian form"):
        is_integrable([], [px])
    flat = [py, -px]
    with pytest.raises(ConstraintError, match="forms is one flat list of coefficients"):
        is_integrable(flat, [px, py])
    with pytest.raises(ConstraintError, match=re.escape(f"e.g. [{flat}]")):
        is_integrable(flat, [px, py])
    with pytest.raises(LagrangeTypeError, match="Pfaffian form 1 must be a list"):
        is_integrable([[1, 0], 3], [px, py])
    with pytest.raises(LagrangeTypeError, match="coefficient 1 of form 0 is the string 'y'"):
        is_integrable([[1, "y"]], [px, py])
    with pytest.raises(ConstraintError, match="every coefficient is zero"):
        is_integrable([[0, 0], [0, 0]], [px, py])


# --- kinds of constraint: holonomic or not, time dependence, wording -------------------------


def test_an_inequality_is_non_holonomic_and_rheonomic_only_if_it_involves_t():
    # x + t ≤ t is x ≤ 0: no explicit time. x² + y² ≤ l²(1 + t²) grows with time.
    still = classify_constraint(sp.Le(x + t, t), [x])
    assert still.holonomic is False and still.rheonomic is False
    assert still.kind == str(still) and "inequality" in still.kind
    growing = classify_constraint(sp.Le(x**2 + y**2, l**2 * (1 + t**2)), [x, y])
    assert growing.holonomic is False and growing.rheonomic is True


def test_holonomic_constraints_say_whether_they_depend_on_time():
    # On coordinates given as functions of t, t enters only through them: scleronomic.
    for c, coords in ((x**2 + y**2 - l**2, [x, y]), (X**2 + Y**2 - l**2, [X, Y])):
        kind = classify_constraint(c, coords)
        assert kind.holonomic is True and kind.rheonomic is False
        assert kind.kind == "holonomic, scleronomic"
    driven = classify_constraint(X - l * sp.cos(t), [X, Y])
    assert (driven.holonomic, driven.rheonomic, driven.kind) == (True, True, "holonomic, rheonomic")


def test_constraints_non_linear_in_the_velocities_are_non_holonomic():
    speed = classify_constraint(X.diff(t) ** 2 + Y.diff(t) ** 2 - 1, [X, Y])
    assert speed.holonomic is False and speed.rheonomic is False
    assert "non-linear in the velocities" in speed.kind
    speeding_up = classify_constraint(X.diff(t) ** 2 + Y.diff(t) ** 2 - (1 + t) ** 2, [X, Y])
    assert speeding_up.holonomic is False and speeding_up.rheonomic is True
    assert "non-linear in the velocities" in speeding_up.kind


def _expected_velocity_kind(constraint, coords):
    """Holonomic and rheonomic by hand: read off a_i, a_t and apply Frobenius on (x, t)."""
    plain = sp.symbols(f"q0:{len(coords)}")
    speeds = sp.symbols(f"u0:{len(coords)}")
    flat = constraint.subs(dict(zip([q.diff(t) for q in coords], speeds, strict=True)))
    flat = flat.subs(dict(zip(coords, plain, strict=True)))
    a = [sp.diff(flat, u) for u in speeds]
    a_t = sp.expand(flat.subs({u: 0 for u in speeds}))
    rheonomic = a_t != 0 or any(c.has(t) for c in a)
    if rheonomic:
        return frobenius_integrable([*a, a_t], [*plain, t]), True
    return frobenius_integrable(a, list(plain)), False


@pytest.mark.parametrize(
    ("constraint", "coords", "integrable", "rheonomic"),
    [
        # Knife edge: sin θ ẋ − cos θ ẏ = 0 does not integrate, and has no explicit t.
        (sp.sin(TH) * X.diff(t) - sp.cos(TH) * Y.diff(t), [X, Y, TH], False, False),
        # Rolling wheel: ẋ = R φ̇ integrates to x − R φ = c.
        (X.diff(t) - R * PH.diff(t), [X, PH], True, False),
        # Sliding at unit speed: ẋ = 1 integrates to x − t = c, which involves t.
        (X.diff(t) - 1, [X], True, True),
        # ẋ = t: x − t²/2 = c.
        (X.diff(t) - t, [X, Y], True, True),
        # ẋ = t ẏ: dx − t dy has (dx − t dy) ∧ (−dt ∧ dy) = −dx ∧ dt ∧ dy ≠ 0.
        (X.diff(t) - t * Y.diff(t), [X, Y], False, True),
    ],
)
def test_a_velocity_constraint_is_classified_by_frobenius_with_t_as_a_variable(
    constraint, coords, integrable, rheonomic
):
    assert _expected_velocity_kind(constraint, coords) == (integrable, rheonomic)
    kind = classify_constraint(constraint, coords)
    assert kind.holonomic is integrable and kind.integrable is integrable
    assert kind.rheonomic is rheonomic and kind.scleronomic is not rheonomic
    time = "rheonomic" if rheonomic else "scleronomic"
    if integrable:
        assert kind.kind == f"holonomic ({time}), an integrable velocity constraint"
    else:
        assert kind.kind == f"non-holonomic, a non-integrable Pfaffian form ({time})"


def test_the_pfaffian_coefficients_of_a_driven_velocity_constraint_include_a_t():
    # 2 ẋ − 3 ẏ + t = 0: a_x = 2, a_y = −3, a_t = t.
    kind = classify_constraint(2 * X.diff(t) - 3 * Y.diff(t) + t, [X, Y])
    assert kind.pfaffian == (2, -3, t)
    assert kind.rheonomic is True and kind.holonomic is True


# --- Frobenius' theorem with many allowed directions ----------------------------------------


x1, x2, x3, x4, x5 = sp.symbols("x1:6")
FIVE = [x1, x2, x3, x4, x5]


@pytest.mark.parametrize(
    "form",
    [
        # dx1 + x4 dx2: the contact form dz − y dx with idle variables x3, x5 in between.
        [1, x4, 0, 0, 0],
        [1, 0, 0, x2, 0],
        [1, 0, x5, 0, 0],
        [1, x3, 0, 0, 0],
        # d(x1 + x2 x4), d(x1 x2 x3 x4 x5) and d(x1 + … + x5): integrable.
        [1, x4, 0, x2, 0],
        [
            x2 * x3 * x4 * x5,
            x1 * x3 * x4 * x5,
            x1 * x2 * x4 * x5,
            x1 * x2 * x3 * x5,
            x1 * x2 * x3 * x4,
        ],
        [1, 1, 1, 1, 1],
    ],
)
def test_every_pair_of_allowed_directions_is_bracketed(form):
    # One form in five variables leaves four allowed directions, six pairs to bracket.
    assert is_integrable([form], FIVE) is frobenius_integrable(form, FIVE)


# --- the numeric search for points on the constraint set ------------------------------------


@pytest.mark.filterwarnings("ignore:invalid value encountered in log:RuntimeWarning")
def test_constraints_defined_only_for_positive_coordinates_are_counted():
    # log v = 0 at v = 1 with gradient 1/v = 1: three independent constraints, none free.
    v = sp.symbols("v1:4", real=True)
    assert K([sp.log(c) for c in v], list(v)) == 3
    assert degrees_of_freedom([sp.log(v[0]), sp.log(v[1] * v[2])], list(v)) == 1


def test_a_constraint_with_a_spurious_minimum_of_its_square_is_still_counted():
    # x³ − 3x + 3 = 0 has one real root, x ≈ −2.10, where the slope 3x² − 3 is not zero,
    # while C² has a local minimum at x = 1 where C = 1: starts near it find no root.
    c = x**3 - 3 * x + 3
    roots = sp.real_roots(c)
    assert len(roots) == 1 and sp.diff(c, x).subs(x, roots[0]) != 0
    assert K([c], [x]) == 1
    assert degrees_of_freedom([c, z], [x, y, z]) == 1


def test_the_count_does_not_depend_on_the_units_of_the_constraints():
    # On z = 0 the gradients 10⁶(0, 0, 1) and 10⁶(z, 0, 1 + x) are parallel: one constraint.
    assert K([10**6 * z, 10**6 * (z + x * z)], [x, y, z]) == 1
    assert K([z / 10, (z + x * z) / 10], [x, y, z]) == 1
    # A pendulum's constraint times a factor that never vanishes on it adds nothing.
    circle = 10**6 * (x**2 + y**2 - l**2)
    assert degrees_of_freedom([circle, (2 + x / l) * circle], [x, y]) == 1
    # A bead held at x = 0 by a constraint written with a small coefficient still counts.
    assert K([sp.Float("1.5e-7") * x], [x, y]) == 1


def test_constraints_that_vanish_only_at_infinity_are_inconsistent():
    # 1/x and e^(−x) get as small as one likes as x grows, but no real x makes them zero: the
    # search must not take a far-out point where the residual is tiny for a solution.
    for c in (1 / x, sp.exp(-x)):
        with pytest.raises(ConstraintError, match="no configuration satisfies all the constraints"):
            K([c], [x])


@pytest.mark.filterwarnings("ignore:invalid value encountered in log:RuntimeWarning")
@pytest.mark.filterwarnings("ignore:divide by zero encountered in log:RuntimeWarning")
def test_a_root_at_the_edge_of_the_domain_of_the_constraint_is_found():
    # log x + 30 = 0 at x = e^(−30) ≈ 9e-14, next to the edge x = 0 of the logarithm's domain,
    # where the slope 1/x = e^30 is not zero: one independent constraint, no freedom left.
    assert K([sp.log(x) + 30], [x]) == 1
    assert degrees_of_freedom([sp.log(x) + 30], [x]) == 0


def test_the_count_is_the_rank_on_the_generic_part_of_the_constraint_set():
    # On the cylinder x² + z² = 1, y (x − 1) = 0 holds on the circle y = 0 and on the line
    # x = 1, z = 0: two curves, one degree of freedom. On the circle the gradients (2x, 0, 2z)
    # and (0, x − 1, 0) are independent (K = 2); on the line they are parallel, (2, 0, 0) and
    # (y, 0, 0), so a count read at a single point of the line would say K = 1.
    assert degrees_of_freedom([x**2 + z**2 - 1, y * (x - 1)], [x, y, z]) == 1
    assert K([x**2 + z**2 - 1, y * (x - 1)], [x, y, z]) == 2


_COUNTS = textwrap.dedent(
    """
    import json, warnings
    import sympy as sp
    from lagrange_lib import independent_constraints, t

    warnings.simplefilter("ignore")
    x = sp.Symbol("x", real=True)

    def outcome(p, q):
        try:
            return independent_constraints([x**2 - (p - q)], [x])
        except ValueError as error:
            return str(error)

    print(json.dumps([outcome(sp.Function(p)(t), sp.Function(q)(t)) for p, q in PAIRS]))
    """
)


def test_the_count_with_given_functions_of_time_is_the_same_on_every_run():
    # Whether x² = l(t) − m(t) has solutions depends on the generic values the lengths take;
    # those are fixed, so every call, and an interpreter with another hash seed, agree.
    pairs = list(zip("abcdefghijklmn", "opqrsuvwABCDEF", strict=True))
    script = _COUNTS.replace("PAIRS", repr(pairs))
    package_root = str(Path(lagrange_lib.__file__).resolve().parent.parent)
    other_seed = "2" if os.environ.get("PYTHONHASHSEED") == "1" else "1"
    env = dict(os.environ, PYTHONHASHSEED=other_seed)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root, env.get("PYTHONPATH")]))
    run = subprocess.Popen(
        [sys.executable, "-c", script], env=env, stdout=subprocess.PIPE, text=True
    )

    def outcome(p, q):
        try:
            return K([x**2 - (p - q)], [x])
        except ValueError as error:
            return str(error)

    here = [[outcome(sp.Function(p)(t), sp.Function(q)(t)) for p, q in pairs] for _ in range(3)]
    out, _ = run.communicate(timeout=120)
    assert run.returncode == 0
    assert here[0] == here[1] == here[2] == json.loads(out)


def test_constraints_written_with_special_functions_are_counted_and_accepted():
    """Bessel functions, Γ and erf are numbers through scipy, as they are in sympy's lambdify.

    A bead on the wire y = J₀(x): one constraint in the plane, one degree of freedom; Γ of a
    coordinate repeated in two constraints that still fix both x and z; and a System of a
    bead on the space curve y = J₀(x), z = Γ(x + 3), whose two constraints the rank check
    evaluates, is built and solved: its constraint force has no part along the curve.
    """
    wire = y - sp.besselj(0, x)
    assert K([wire], [x, y]) == 1
    assert degrees_of_freedom([wire], [x, y]) == 1
    assert K([x - sp.gamma(y + 3), z - sp.gamma(y + 3)], [x, y, z]) == 2
    assert K([sp.erf(x) - y / 2], [x, y]) == 1

    from lagrange_lib import Particle, System, coordinates

    X, Y, Z = coordinates("X Y Z")
    m, g = sp.symbols("m g", positive=True)
    curve = [sp.besselj(0, X), sp.gamma(X + 3)]
    bead = System(
        Particle(m, sp.Matrix([X, Y, Z])),
        (X, Y, Z),
        m * g * Y,
        constraints=[Y - curve[0], Z - curve[1]],
    )
    tangent = [1, sp.diff(curve[0], X), sp.diff(curve[1], X)]
    along = sum(f * d for f, d in zip(bead.constraint_forces, tangent, strict=True))
    assert sp.simplify(along) == 0


@pytest.mark.filterwarnings("ignore:invalid value encountered in log:RuntimeWarning")
@pytest.mark.filterwarnings("ignore:divide by zero encountered in log:RuntimeWarning")
def test_constraints_of_very_different_scales_are_each_counted():
    # 10⁹ x = 0 and y = 0 fix two coordinates, whatever the units; on log x + 30 = 0 the
    # gradient is e³⁰ ≈ 10¹³ in x, beside the 1 of z = 0. Read against the largest singular
    # value, the smaller row looked like rounding and one constraint went uncounted.
    assert K([sp.Float("1e9") * x, y], [x, y]) == 2
    assert K([sp.Float("1e-9") * x], [x, y]) == 1  # a gradient of 10⁻⁹ is not rounding either
    assert K([sp.Float("0.5") * x, y], [x, y]) == 2
    assert K([sp.log(x) + 30, z], [x, z]) == 2
    assert degrees_of_freedom([sp.Float("1e9") * x, y], [x, y, z]) == 1


def test_a_constraint_with_an_absolute_value_is_counted():
    # |x| = 1 holds on the lines x = ±1, where the gradient is (sign x, 0): one constraint.
    assert K([sp.Abs(x) - 1], [x, y]) == 1
    assert degrees_of_freedom([sp.Abs(x) - 1, z], [x, y, z]) == 1
