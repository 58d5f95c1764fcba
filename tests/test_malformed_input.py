"""Malformed input is refused with the library's own errors, and nothing else (property tests).

The contract: bad input raises a ``LagrangeError`` (a ValueError) or a ``LagrangeTypeError``
(a TypeError) whose message names the offending coordinate, constraint or parameter; never a
bare sympy or numpy exception, AttributeError, IndexError, KeyError …

Two kinds of test. Where the generated input is certainly malformed, :func:`refused` demands
one of the library errors (and, where there is one, the offending name in its message). Where
the input is arbitrary and may happen to be valid, :func:`succeeds_or_refuses` accepts either
a result or a library error, and lets any other exception fail the test.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given, settings
from hypothesis import strategies as st

from lagrange_lib import (
    ConstraintError,
    CoordinateError,
    LagrangeError,
    LagrangeTypeError,
    ParameterError,
    Particle,
    PositionError,
    SingularMassMatrixError,
    StateError,
    System,
    check_coordinates,
    classify_constraint,
    coordinates,
    degrees_of_freedom,
    generalized_forces,
    is_integrable,
    lagrange_equations,
    metric_tensor,
    solve_accelerations,
    t,
)
from lagrange_lib.catalogue import driven_support_pendulum, simple_pendulum

LIBRARY_ERRORS = (LagrangeError, LagrangeTypeError)

FAST = settings(max_examples=150, deadline=None, database=None)
MEDIUM = settings(max_examples=100, deadline=None, database=None)
SLOW = settings(max_examples=40, deadline=None, database=None)


# --- helpers ------------------------------------------------------------------------------


def mentions(message: str, name) -> bool:
    """Does ``message`` mention ``name`` as a whole word (not as part of a longer name)?"""
    return re.search(rf"(?<!\w){re.escape(str(name))}(?!\w)", message) is not None


def refused(call, *args, names=(), error=LIBRARY_ERRORS, **kwargs) -> Exception:
    """``call(*args, **kwargs)`` must raise a library error whose message names ``names``.

    Any other exception escapes ``pytest.raises`` and fails the test with its traceback.
    """
    with pytest.raises(error) as info:
        call(*args, **kwargs)
    message = str(info.value)
    for name in names:
        assert mentions(message, name), f"the message does not name {name!r}: {message!r}"
    return info.value


def succeeds_or_refuses(call, *args, **kwargs):
    """The call either succeeds or raises a library error with a message; nothing else."""
    try:
        return call(*args, **kwargs)
    except LIBRARY_ERRORS as exc:
        assert str(exc).strip(), f"{type(exc).__name__} raised without a message"
        return exc


def shown(value) -> str:
    """How a message shows an offending value: str() for sympy objects, repr() otherwise."""
    return str(value) if isinstance(value, sp.Basic) else repr(value)


class Opaque:
    """An object sympy cannot read."""

    def __repr__(self) -> str:
        return "Opaque()"


# --- shared strategies --------------------------------------------------------------------

X, Y, Z = sp.symbols("x y z", real=True)
m = sp.Symbol("m", positive=True)
q1, q2, q3 = coordinates("q1 q2 q3")
f = sp.Function("f")

identifiers = st.from_regex(r"[a-z][a-z0-9_]{0,5}", fullmatch=True)
names_lists = st.lists(identifiers, min_size=1, max_size=4, unique=True)

#: A component of a position vector: numbers, symbols and functions of the coordinates.
components = st.one_of(
    st.integers(-3, 3),
    st.sampled_from([X, Y, Z, m, q1, q2, sp.sin(q1), q1 * t, sp.Rational(1, 2)]),
)

#: Things that are no number, expression or sequence the library could want.
junk_atoms = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(),
    st.complex_numbers(),
    st.text(max_size=6),
    st.sampled_from(
        [
            X,
            Y,
            q1,
            q2,
            f(X),
            f(t, X),
            q1.diff(t),
            q1.diff(t, 3),
            sp.nan,
            sp.oo,
            sp.zoo,
            sp.I,
            sp.true,
            sp.Eq(X, 1),
            X > 0,
            sp.Matrix([1, 2]),
            sp.ImmutableMatrix([[1, 0], [0, 1]]),
            Opaque(),
            "1+",
            "x",
        ]
    ),
)
junk = st.recursive(
    junk_atoms,
    lambda inner: (
        st.lists(inner, max_size=4)
        | st.tuples(inner, inner)
        | st.dictionaries(st.text(max_size=3), inner, max_size=2)
    ),
    max_leaves=8,
)


def function_coordinates(names):
    """The coordinates named ``names``, as a list (or an empty list)."""
    return list(coordinates(names)) if names else []


# --- coordinates(names) -------------------------------------------------------------------


@FAST
@given(
    names=st.one_of(
        st.text(max_size=12),
        st.lists(
            st.one_of(st.text(max_size=5), identifiers, st.integers(), st.floats(), st.none()),
            max_size=5,
        ),
    )
)
def test_coordinates_of_arbitrary_strings_and_lists(names):
    result = succeeds_or_refuses(coordinates, names)
    if not isinstance(result, Exception):
        assert isinstance(result, tuple) and result
        assert check_coordinates(result) == result


@FAST
@given(names=st.text(alphabet=" ,\t\n", max_size=6), as_list=st.booleans())
def test_coordinates_refuses_no_names(names, as_list):
    refused(coordinates, [] if as_list else names, error=CoordinateError)


@FAST
@given(names=names_lists, data=st.data(), as_string=st.booleans())
def test_coordinates_refuses_repeated_names(names, data, as_string):
    repeated = data.draw(st.sampled_from(names), label="repeated")
    listed = data.draw(st.permutations([*names, repeated]), label="listed")
    argument = ", ".join(listed) if as_string else listed
    refused(coordinates, argument, names=[repeated], error=CoordinateError)


def _single_token(s: str) -> bool:
    return bool(s) and not s.isidentifier() and not any(c.isspace() or c == "," for c in s)


non_identifiers = st.one_of(
    st.sampled_from(["1q", "q-1", "a.b", "x+y", "2", "$", "q'", "φ'"]),
    st.from_regex(r"[0-9][a-z0-9]{0,3}", fullmatch=True),
    st.text(max_size=5).filter(lambda s: not s.isidentifier()),
)


@FAST
@given(names=names_lists, bad=non_identifiers, data=st.data())
def test_coordinates_refuses_non_identifiers(names, bad, data):
    where = data.draw(st.integers(0, len(names)), label="where")
    listed = [*names[:where], bad, *names[where:]]
    refused(coordinates, listed, names=[repr(bad)], error=CoordinateError)
    if _single_token(bad):
        refused(coordinates, " ".join(listed), names=[repr(bad)], error=CoordinateError)


@FAST
@given(
    names=names_lists,
    bad=st.one_of(
        st.integers(),
        st.floats(),
        st.none(),
        st.binary(max_size=3),
        st.just(sp.Symbol("x")),
        st.lists(identifiers, min_size=1, max_size=2),
    ),
    data=st.data(),
)
def test_coordinates_refuses_numbers_and_other_non_names_in_lists(names, bad, data):
    where = data.draw(st.integers(0, len(names)), label="where")
    listed = [*names[:where], bad, *names[where:]]
    refused(coordinates, listed, names=[shown(bad) if isinstance(bad, sp.Basic) else repr(bad)])


@FAST
@given(names=st.one_of(st.integers(), st.floats(), st.none(), st.just(sp.Symbol("x"))))
@example(names=5)
@example(names=None)
def test_coordinates_refuses_non_sequences(names):
    refused(coordinates, names)


# --- check_coordinates(coords) ------------------------------------------------------------

OTHER = sp.Symbol("X")

bad_coordinates = st.one_of(
    identifiers.map(sp.Symbol),  # a plain symbol
    st.integers(),
    st.floats(),
    identifiers,  # a string
    identifiers.map(lambda n: sp.Function(n)(OTHER)),  # a function of another symbol
    identifiers.map(lambda n: sp.Function(n)(t, OTHER)),  # a function of (t, x)
    identifiers.map(lambda n: sp.Function(n, real=True)(t).diff(t)),  # a velocity
    identifiers.map(lambda n: sp.Function(n, real=True)(2 * t)),
    identifiers.map(lambda n: 2 * sp.Function(n, real=True)(t)),
    identifiers.map(lambda n: sp.Function(n, real=True)(t) ** 2),
    st.none(),
    names_lists.map(function_coordinates),  # a nested list of coordinates
    st.just(t),
    st.just(sp.Integer(3)),
)


@FAST
@given(names=st.lists(identifiers, max_size=3, unique=True), bad=bad_coordinates, data=st.data())
def test_check_coordinates_refuses_non_coordinates(names, bad, data):
    good = function_coordinates(names)
    where = data.draw(st.integers(0, len(good)), label="where")
    listed = [*good[:where], bad, *good[where:]]
    refused(check_coordinates, listed, names=[shown(bad)])
    if not isinstance(bad, list):
        alone_names = [shown(bad)] if isinstance(bad, sp.Basic | str) else []
        refused(check_coordinates, bad, names=alone_names)


@FAST
@given(names=names_lists, data=st.data())
def test_check_coordinates_refuses_repeated_coordinates(names, data):
    good = function_coordinates(names)
    repeated = data.draw(st.sampled_from(good), label="repeated")
    listed = data.draw(st.permutations([*good, repeated]), label="listed")
    refused(check_coordinates, listed, names=[repeated], error=CoordinateError)


@FAST
@given(coords=st.one_of(junk, st.lists(st.one_of(bad_coordinates, st.sampled_from([q1, q2])))))
def test_check_coordinates_of_arbitrary_input(coords):
    result = succeeds_or_refuses(check_coordinates, coords)
    if not isinstance(result, Exception):
        assert isinstance(result, tuple) and result


# --- Particle(mass, position) -------------------------------------------------------------


def _matrix(shape, entries):
    return sp.Matrix(shape[0], shape[1], entries[: shape[0] * shape[1]])


wrong_length = st.lists(components, max_size=6).filter(lambda v: len(v) not in (2, 3))
square_or_wide = st.sampled_from([(2, 2), (2, 3), (3, 2), (3, 3), (2, 4)])
malformed_positions = st.one_of(
    wrong_length,  # 0, 1, 4, 5, 6 components
    wrong_length.map(sp.Matrix),
    wrong_length.map(lambda v: sp.Matrix([v]) if v else sp.Matrix(0, 1, [])),  # a row
    st.tuples(square_or_wide, st.lists(components, min_size=12, max_size=12)).map(
        lambda a: _matrix(*a)
    ),
    st.tuples(square_or_wide, st.lists(components, min_size=12, max_size=12)).map(
        lambda a: _matrix(*a).tolist()
    ),
    st.text(max_size=6),
    st.none(),
    components,  # a scalar, not a vector
    st.tuples(
        st.lists(components, min_size=2, max_size=3),
        st.sampled_from([None, [], {}, Opaque(), [1, 2], sp.Matrix([1, 2]), sp.true]),
        st.integers(0, 2),
    ).map(lambda a: [*a[0][: a[2]], a[1], *a[0][a[2] :]][:3]),  # a list containing non-scalars
)


@FAST
@given(position=malformed_positions)
@example(position=[[], 0, 0])
@example(position=[X])
@example(position=[X, Y, Z, X])
@example(position=[X, Y, Z, X, Y])
@example(position=sp.Matrix([[X, Y], [Y, X]]))
@example(position=[])
@example(position=None)
@example(position=[None, X])
def test_particle_refuses_malformed_positions(position):
    refused(Particle, m, position, names=["position"])


@FAST
@given(
    position=st.lists(components, min_size=2, max_size=3),
    text=st.text(max_size=5),
    where=st.integers(0, 2),
)
@example(position=[X, Y], text="x", where=0)
def test_particle_refuses_strings_in_positions(position, text, where):
    position = [*position[:where], text, *position[where:]][:3]
    refused(Particle, m, position, names=["position"])


malformed_masses = st.one_of(
    st.text(max_size=5),
    st.integers(max_value=0),
    st.floats(max_value=0, allow_nan=False),
    st.fractions(max_value=0).map(lambda r: sp.Rational(r.numerator, r.denominator)),
    st.sampled_from(
        [
            0,
            0.0,
            -0.0,
            sp.S.Zero,
            sp.Float(0),
            -m,
            sp.Symbol("k", negative=True),
            -sp.oo,
            None,
            [m],
            [1, 2],
            (),
            sp.Matrix([m]),
            sp.true,
            Fraction(-1, 3),
        ]
    ),
    st.lists(st.floats(min_value=0.1, max_value=10), min_size=1, max_size=3),
)


@FAST
@given(mass=malformed_masses, position=st.lists(components, min_size=2, max_size=3))
@example(mass=-math.inf, position=[X, Y])
@example(mass="m", position=[X, Y])
@example(mass=-1, position=[X, Y])
@example(mass=0, position=[X, Y])
@example(mass=None, position=[X, Y])
@example(mass=[1, 2], position=[X, Y])
def test_particle_refuses_malformed_masses(mass, position):
    refused(Particle, mass, position, names=["mass"])


@FAST
@given(mass=st.one_of(junk, malformed_masses), position=st.one_of(junk, malformed_positions))
def test_particle_of_arbitrary_input(mass, position):
    result = succeeds_or_refuses(Particle, mass, position)
    if not isinstance(result, Exception):
        assert result.position.shape in ((2, 1), (3, 1))


# --- System(particles, coordinates, potential, forces) ------------------------------------


def _plane_particles(coords, n):
    """n particles in the plane, at positions built from the coordinates."""
    return [Particle(m, sp.Matrix([coords[i % len(coords)] * (i + 1), 0])) for i in range(n)]


@MEDIUM
@given(
    names=names_lists,
    stray_name=identifiers,
    of_time=st.booleans(),
    shape=st.sampled_from(["sum", "sin", "product"]),
)
@example(names=["q"], stray_name="w", of_time=True, shape="sum")
def test_system_refuses_a_function_of_t_that_is_not_a_coordinate(names, stray_name, of_time, shape):
    if stray_name in names:
        stray_name = stray_name + "_stray"
    coords = function_coordinates(names)
    stray = sp.Function(stray_name)(t if of_time else OTHER)
    q = coords[0]
    component = {"sum": q + stray, "sin": sp.sin(stray) * q, "product": q * stray}[shape]
    particle = Particle(m, sp.Matrix([component, q]))
    refused(System, [particle], coords, names=[stray], error=PositionError)


@MEDIUM
@given(names=names_lists, n=st.integers(1, 3), k=st.integers(0, 5), dim=st.sampled_from([2, 3]))
def test_system_refuses_the_wrong_number_of_forces(names, n, k, dim):
    if k == n:
        k = n + 1
    coords = function_coordinates(names)
    particles = [Particle(m, sp.Matrix([coords[0] * (i + 1), *[0] * (dim - 1)])) for i in range(n)]
    forces = [sp.zeros(dim, 1)] * k
    refused(System, particles, coords, forces=forces, names=["forces"], error=PositionError)


@MEDIUM
@given(
    names=names_lists,
    n=st.integers(1, 3),
    dim=st.sampled_from([2, 3]),
    force_dim=st.integers(0, 5),
    data=st.data(),
)
def test_system_refuses_forces_of_the_wrong_dimension(names, n, dim, force_dim, data):
    if force_dim == dim:
        force_dim = 5 - dim  # 2 → 3, 3 → 2
    coords = function_coordinates(names)
    particles = [Particle(m, sp.Matrix([coords[0] * (i + 1), *[0] * (dim - 1)])) for i in range(n)]
    which = data.draw(st.integers(0, n - 1), label="which")
    forces = [sp.zeros(dim, 1)] * n
    forces[which] = sp.Matrix([X] * force_dim) if force_dim else []
    refused(
        System,
        particles,
        coords,
        forces=forces,
        names=[f"force on particle {which}"],
        error=PositionError,
    )


non_particles = st.one_of(
    st.integers(),
    st.text(max_size=4),
    st.none(),
    st.sampled_from([sp.Matrix([q1, 0]), X, q1, (m, sp.Matrix([q1, 0])), Opaque()]),
)


@MEDIUM
@given(n=st.integers(0, 3), bad=non_particles, data=st.data())
def test_system_refuses_non_particles_in_the_list(n, bad, data):
    particles = _plane_particles([q1], n)
    where = data.draw(st.integers(0, n), label="where")
    listed = [*particles[:where], bad, *particles[where:]]
    refused(System, listed, [q1], names=[repr(bad)], error=LagrangeTypeError)


@MEDIUM
@given(
    particles=st.one_of(
        st.integers(), st.floats(), st.none(), st.sampled_from([X, q1, sp.Integer(2)])
    )
)
@example(particles=5)
@example(particles=None)
def test_system_refuses_particles_that_are_no_sequence(particles):
    refused(System, particles, [q1])


@MEDIUM
@given(n2=st.integers(1, 3), n3=st.integers(1, 3), data=st.data())
def test_system_refuses_mixed_plane_and_space_particles(n2, n3, data):
    flat = [Particle(m, sp.Matrix([q1 + i, q2])) for i in range(n2)]
    space = [Particle(m, sp.Matrix([q1, q2, i])) for i in range(n3)]
    particles = data.draw(st.permutations(flat + space), label="particles")
    refused(System, particles, [q1, q2], names=["components"], error=PositionError)


@MEDIUM
@given(names=names_lists, dim=st.sampled_from([2, 3]))
def test_system_refuses_plain_symbols_as_coordinates(names, dim):
    symbols = [sp.Symbol(n) for n in names]
    position = sp.Matrix([symbols[i % len(symbols)] for i in range(dim)])
    refused(System, [Particle(m, position)], symbols, names=[symbols[0]], error=CoordinateError)


def _small_system_uses(system) -> None:
    """Exercise what a built System computes, so that malformed parts show up."""
    system.lagrangian  # noqa: B018
    system.equations_of_motion  # noqa: B018
    system.parameters  # noqa: B018


@MEDIUM
@given(
    forces=st.one_of(
        junk,
        st.lists(st.one_of(junk, st.lists(components, max_size=4)), max_size=3),
    ),
    n=st.integers(1, 2),
)
@example(forces=5, n=1)
def test_system_of_arbitrary_forces(forces, n):
    particles = [Particle(m, sp.Matrix([q1 * (i + 1), q2])) for i in range(n)]
    system = succeeds_or_refuses(System, particles, [q1, q2], forces=forces)
    if not isinstance(system, Exception):
        succeeds_or_refuses(_small_system_uses, system)


@MEDIUM
@given(potential=st.one_of(junk, st.sampled_from([m * q1, q1.diff(t) ** 2, q1.diff(t, 3)])))
@example(potential=None)
@example(potential=False)
@example(potential="")
@example(potential="1+")
@example(potential=Opaque())
@example(potential=[1, 2])
@example(potential=X > 0)
def test_system_of_arbitrary_potential(potential):
    particle = Particle(m, sp.Matrix([q1, q2]))
    system = succeeds_or_refuses(System, [particle], [q1, q2], potential=potential)
    if not isinstance(system, Exception):
        succeeds_or_refuses(_small_system_uses, system)


@MEDIUM
@given(particles=st.lists(st.one_of(junk, non_particles), max_size=3), coords=junk)
def test_system_of_arbitrary_particles_and_coordinates(particles, coords):
    succeeds_or_refuses(System, particles, coords)


# --- metric_tensor(position, coords) and generalized_forces(forces, positions, coords) -----


@FAST
@given(position=malformed_positions, functions=st.booleans())
@example(position=[[], 0, 0], functions=False)
def test_metric_tensor_refuses_malformed_positions(position, functions):
    coords = [q1, q2] if functions else [X, Y]
    refused(metric_tensor, position, coords, names=["position"])


@FAST
@given(names=names_lists, data=st.data(), functions=st.booleans())
@example(names=["x"], data=None, functions=False)
def test_metric_tensor_refuses_repeated_coordinates(names, data, functions):
    coords = function_coordinates(names) if functions else [sp.Symbol(n) for n in names]
    if data is None:  # the explicit example: [x, x]
        repeated, listed = coords[0], [coords[0], coords[0]]
    else:
        repeated = data.draw(st.sampled_from(coords), label="repeated")
        listed = data.draw(st.permutations([*coords, repeated]), label="listed")
    position = sp.Matrix([sum(coords), coords[0]])
    refused(metric_tensor, position, listed, names=[repeated])


@FAST
@given(coords=st.one_of(junk, st.lists(st.one_of(bad_coordinates, st.sampled_from([X, Y, q1])))))
@example(coords=None)
@example(coords=5)
def test_metric_tensor_of_arbitrary_coordinates(coords):
    succeeds_or_refuses(metric_tensor, sp.Matrix([X * Y, q1, X]), coords)


@FAST
@given(n=st.integers(1, 3), k=st.integers(0, 4), functions=st.booleans())
def test_generalized_forces_refuses_mismatched_lengths(n, k, functions):
    if k == n:
        k = n + 1
    coords = [q1, q2] if functions else [X, Y]
    positions = [sp.Matrix([coords[0] * (i + 1), coords[1]]) for i in range(n)]
    forces = [sp.Matrix([1, 0])] * k
    refused(generalized_forces, forces, positions, coords, names=["forces"])


@FAST
@given(
    n=st.integers(1, 3), dim=st.sampled_from([2, 3]), force_dim=st.integers(0, 5), data=st.data()
)
def test_generalized_forces_refuses_mismatched_shapes(n, dim, force_dim, data):
    if force_dim == dim:
        force_dim = 5 - dim
    positions = [sp.Matrix([X * (i + 1), *[Y] * (dim - 1)]) for i in range(n)]
    which = data.draw(st.integers(0, n - 1), label="which")
    forces = [sp.Matrix([1] * dim)] * n
    forces[which] = [Z] * force_dim
    refused(generalized_forces, forces, positions, [X, Y], names=[f"particle {which}"])


@FAST
@given(
    forces=st.one_of(junk, st.lists(st.one_of(junk, st.lists(components, max_size=4)), max_size=3)),
    positions=st.one_of(junk, st.lists(st.one_of(junk, malformed_positions), max_size=3)),
    coords=st.one_of(junk, st.sampled_from([[X, Y], [q1, q2], [X, X], [X, q1]])),
)
@example(forces=[], positions=[], coords=None)
@example(forces=None, positions=[[X, Y]], coords=[X, Y])
@example(forces=0, positions=[[X, Y]], coords=[X, Y])
@example(forces=[[1, 2]], positions=5, coords=[X, Y])
def test_generalized_forces_of_arbitrary_input(forces, positions, coords):
    succeeds_or_refuses(generalized_forces, forces, positions, coords)


# --- lagrange_equations(L, coords, forces) and solve_accelerations(equations, coords) -----


@FAST
@given(text=st.text(max_size=10), names=names_lists)
@example(text="m*q1**2/2", names=["q1"])
def test_lagrange_equations_refuses_a_string_lagrangian(text, names):
    refused(
        lagrange_equations,
        text,
        function_coordinates(names),
        names=["Lagrangian"],
        error=LagrangeTypeError,
    )


@FAST
@given(names=names_lists, k=st.integers(0, 5), as_matrix=st.booleans())
def test_lagrange_equations_refuses_the_wrong_number_of_forces(names, k, as_matrix):
    coords = function_coordinates(names)
    if k == len(coords):
        k += 1
    forces = [sp.Integer(0)] * k
    if as_matrix and k:
        forces = sp.Matrix(forces)
    L = sum(c.diff(t) ** 2 for c in coords) / 2
    refused(lagrange_equations, L, coords, forces, names=["forces", *coords])


@FAST
@given(names=st.lists(identifiers, max_size=3, unique=True), bad=bad_coordinates, data=st.data())
def test_lagrange_equations_refuses_bad_coordinates(names, bad, data):
    good = function_coordinates(names)
    where = data.draw(st.integers(0, len(good)), label="where")
    listed = [*good[:where], bad, *good[where:]]
    L = sum((c.diff(t) ** 2 for c in good), sp.Integer(0)) + X
    refused(lagrange_equations, L, listed, names=[shown(bad)])


@FAST
@given(
    L=st.one_of(junk, st.sampled_from([q1.diff(t) ** 2 - q1**2, q1.diff(t, 2) * q1])),
    coords=st.one_of(junk, st.sampled_from([[q1], [q1, q2], (q1,)])),
    forces=st.one_of(junk, st.lists(junk, max_size=2)),
)
@example(L=q1.diff(t) ** 2, coords=[q1], forces=5)
def test_lagrange_equations_of_arbitrary_input(L, coords, forces):
    succeeds_or_refuses(lagrange_equations, L, coords, forces)


@FAST
@given(names=names_lists, k=st.integers(0, 5))
def test_solve_accelerations_refuses_the_wrong_number_of_equations(names, k):
    coords = function_coordinates(names)
    n = len(coords)
    if k == n:
        k = n + 1
    equations = [coords[i % n].diff(t, 2) + coords[i % n] for i in range(k)]
    error = refused(solve_accelerations, equations, coords, error=LagrangeError)
    assert f"({n})" in str(error) and f"got {k}" in str(error), str(error)


@MEDIUM
@given(
    names=st.lists(identifiers, min_size=2, max_size=2, unique=True),
    mass=st.one_of(st.just(m), st.integers(1, 5), st.floats(0.1, 10)),
    absent_first=st.booleans(),
    dim=st.sampled_from([2, 3]),
)
@example(names=["x", "y"], mass=m, absent_first=False, dim=2)
def test_a_coordinate_absent_from_the_kinetic_energy_is_named(names, mass, absent_first, dim):
    present, absent = coordinates(names)
    coords = [absent, present] if absent_first else [present, absent]
    system = System([Particle(mass, sp.Matrix([present, *[0] * (dim - 1)]))], coords)
    refused(lambda: system.accelerations, names=[absent], error=SingularMassMatrixError)
    refused(solve_accelerations, system.equations, coords, names=[absent])


@FAST
@given(
    equations=st.one_of(
        junk,
        st.lists(
            st.one_of(junk, st.sampled_from([q1.diff(t, 2), q1.diff(t, 2) ** 2, q1, 0])),
            max_size=3,
        ),
    ),
    coords=st.one_of(junk, st.sampled_from([[q1], [q1, q2], [X]])),
)
@example(equations=5, coords=[q1])
def test_solve_accelerations_of_arbitrary_input(equations, coords):
    succeeds_or_refuses(solve_accelerations, equations, coords)


# --- degrees_of_freedom, classify_constraint, is_integrable --------------------------------

polynomials = st.builds(
    lambda a, b, c, d, e: a * X**2 + b * Y**2 + c * X * Y + d * X + e,
    *[st.integers(-2, 2)] * 5,
)

bad_variables = st.one_of(
    st.integers(),
    st.text(max_size=3),
    st.none(),
    st.sampled_from([X + Y, 2 * X, q1.diff(t), sp.Integer(1), sp.Matrix([X, Y]), [X], Opaque()]),
)


@MEDIUM
@given(text=st.text(max_size=8), extra=st.lists(polynomials, max_size=2), where=st.integers(0, 2))
@example(text="x**2 + y**2 - 1", extra=[], where=0)
def test_degrees_of_freedom_refuses_string_constraints(text, extra, where):
    constraints = [*extra[:where], text, *extra[where:]]
    refused(degrees_of_freedom, constraints, [X, Y], names=[repr(text)], error=LagrangeTypeError)


@MEDIUM
@given(bad=bad_variables, where=st.integers(0, 2))
def test_degrees_of_freedom_refuses_non_symbol_coordinates(bad, where):
    variables = [*[X, Y][:where], bad, *[X, Y][where:]]
    refused(degrees_of_freedom, [X**2 + Y**2 - 1], variables, names=[repr(bad)])
    refused(classify_constraint, X**2 + Y**2 - 1, variables, names=[repr(bad)])


@MEDIUM
@given(names=names_lists, data=st.data())
def test_degrees_of_freedom_refuses_repeated_or_no_coordinates(names, data):
    symbols = [sp.Symbol(n) for n in names]
    refused(degrees_of_freedom, [symbols[0]], [], error=ConstraintError)
    repeated = data.draw(st.sampled_from(symbols), label="repeated")
    listed = data.draw(st.permutations([*symbols, repeated]), label="listed")
    refused(degrees_of_freedom, [symbols[0]], listed, names=[repeated], error=ConstraintError)
    refused(classify_constraint, symbols[0], listed, names=[repeated], error=ConstraintError)


@SLOW
@given(constant=st.integers(-3, 3), other=st.sampled_from([Z, sp.Symbol("l"), t]))
def test_degrees_of_freedom_refuses_constraints_on_none_of_the_coordinates(constant, other):
    constraint = other - constant
    refused(
        degrees_of_freedom,
        [X**2 + Y**2 - 1, constraint],
        [X, Y],
        names=[constraint],
        error=ConstraintError,
    )


@SLOW
@given(
    constraints=st.one_of(
        junk,
        st.lists(st.one_of(junk, polynomials), max_size=2),
    ),
    variables=st.one_of(junk, st.sampled_from([[X, Y], [q1, q2], [X], (X, Y, Z)])),
)
@example(constraints=5, variables=[X])
@example(constraints=None, variables=[X])
@example(constraints=[X], variables=None)
def test_degrees_of_freedom_of_arbitrary_input(constraints, variables):
    result = succeeds_or_refuses(degrees_of_freedom, constraints, variables)
    if not isinstance(result, Exception):
        assert isinstance(result, int) and result >= 0


@MEDIUM
@given(
    names=st.lists(identifiers, min_size=1, max_size=3, unique=True),
    stray_name=identifiers,
    coefficient=st.integers(1, 3),
)
def test_classify_constraint_refuses_velocities_it_cannot_place(names, stray_name, coefficient):
    coords = function_coordinates(names)
    if stray_name in names:
        stray_name += "_stray"
    stray = sp.Function(stray_name, real=True)(t).diff(t)
    constraint = coords[0].diff(t) + coefficient * stray
    refused(classify_constraint, constraint, coords, names=[stray], error=ConstraintError)
    # Velocities of plain-symbol coordinates cannot be recognised at all.
    symbols = [sp.Symbol(n) for n in names]
    velocity = coords[0].diff(t) * coefficient
    refused(classify_constraint, velocity, symbols, error=ConstraintError)


@MEDIUM
@given(
    constraint=st.one_of(
        junk,
        polynomials,
        st.sampled_from(
            [
                q1.diff(t) - q2 * q1.diff(t),
                q1.diff(t) ** 2 + q2.diff(t) ** 2 - 1,
                sp.Eq(q1.diff(t), t),
                q1 > q2,
                X - t,
            ]
        ),
    ),
    variables=st.one_of(junk, st.sampled_from([[X, Y], [q1, q2], [q1], [X, q1]])),
)
@example(constraint=X, variables=5)
def test_classify_constraint_of_arbitrary_input(constraint, variables):
    succeeds_or_refuses(classify_constraint, constraint, variables)


coefficients = st.one_of(st.integers(-2, 2), st.sampled_from([X, Y, Z, sp.sin(Z), -X]))


@FAST
@given(
    m_vars=st.integers(1, 3),
    forms=st.lists(st.lists(coefficients, max_size=5), min_size=1, max_size=3),
)
def test_is_integrable_says_when_a_form_does_not_match_the_variables(m_vars, forms):
    variables = [X, Y, Z][:m_vars]
    lengths = [len(form) for form in forms]
    if all(n == m_vars for n in lengths):
        forms[0] = forms[0] + [1]
        lengths[0] += 1
    k = next(i for i, n in enumerate(lengths) if n != m_vars)
    error = refused(is_integrable, forms, variables, error=ConstraintError)
    expected = f"form {k} has {lengths[k]} coefficients for {m_vars} variables"
    assert expected in str(error), str(error)


@FAST
@given(
    text=st.text(max_size=4),
    where=st.integers(0, 1),
    as_variable=st.booleans(),
)
@example(text="x", where=0, as_variable=False)
def test_is_integrable_refuses_strings(text, where, as_variable):
    if as_variable:
        variables = [X, Y]
        variables[where] = text
        refused(is_integrable, [[Y, -X]], variables, names=[repr(text)])
    else:
        form = [Y, -X]
        form[where] = text
        refused(is_integrable, [form], [X, Y], names=[repr(text)], error=LagrangeTypeError)


@FAST
@given(names=names_lists, data=st.data())
def test_is_integrable_refuses_empty_and_repeated(names, data):
    symbols = [sp.Symbol(n) for n in names]
    refused(is_integrable, [], symbols, error=ConstraintError)
    refused(is_integrable, [[1]], [], error=ConstraintError)
    refused(is_integrable, [[0] * len(symbols)], symbols, error=ConstraintError)
    repeated = data.draw(st.sampled_from(symbols), label="repeated")
    listed = data.draw(st.permutations([*symbols, repeated]), label="listed")
    refused(is_integrable, [[1] * len(listed)], listed, names=[repeated], error=ConstraintError)


@FAST
@given(
    forms=st.one_of(
        junk,
        st.lists(coefficients, min_size=1, max_size=3),  # one form, not a list of forms
        st.lists(st.lists(st.one_of(coefficients, junk_atoms), max_size=3), max_size=2),
    ),
    variables=st.one_of(junk, st.sampled_from([[X, Y], [X, Y, Z], [X], [q1, q2], [[X], Y]])),
)
@example(forms=[Y, -X], variables=[X, Y])
@example(forms=[[None, 1]], variables=[X, Y])
@example(forms=[[Opaque(), 1]], variables=[X, Y])
@example(forms=[[1]], variables=[[X]])
@example(forms=[[1]], variables=None)
@example(forms=5, variables=[X])
def test_is_integrable_of_arbitrary_input(forms, variables):
    result = succeeds_or_refuses(is_integrable, forms, variables)
    if not isinstance(result, Exception):
        assert isinstance(result, bool)


# --- System.positions_at(parameters, q) ---------------------------------------------------


def _parses_as_float(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


PENDULUM = simple_pendulum()
DRIVEN = driven_support_pendulum()
GOOD = {"m": 1.0, "l": 1.5, "g": 9.81}
DRIVEN_GOOD = {"m": 1.0, "l": 1.5, "g": 9.81, "a": 0.2, "omega": 2.0}


def test_the_pendulum_has_the_parameters_these_tests_assume():
    assert [str(p) for p in PENDULUM.parameters] == sorted(GOOD)
    assert [str(p) for p in DRIVEN.parameters] == sorted(DRIVEN_GOOD)
    assert PENDULUM.positions_at(GOOD, [0.0]).shape == (1, 2)


@FAST
@given(missing=st.sets(st.sampled_from(sorted(GOOD)), min_size=1), symbols=st.booleans())
def test_positions_at_names_a_missing_parameter(missing, symbols):
    given_values = {k: v for k, v in GOOD.items() if k not in missing}
    if symbols:
        given_values = {sp.Symbol(k, positive=True): v for k, v in given_values.items()}
    error = refused(PENDULUM.positions_at, given_values, [0.1], error=ParameterError)
    assert any(f"parameter {p} " in str(error) for p in missing), str(error)


@FAST
@given(unknown=st.sets(identifiers.map(lambda s: "zz_" + s), min_size=1, max_size=3))
def test_positions_at_names_unknown_parameters(unknown):
    values = {**GOOD, **dict.fromkeys(unknown, 1.0)}
    refused(PENDULUM.positions_at, values, [0.1], names=sorted(unknown), error=ParameterError)


@FAST
@given(
    name=st.sampled_from(sorted(GOOD)),
    value=st.one_of(
        st.sampled_from([math.nan, math.inf, -math.inf, np.nan, np.inf, sp.nan, sp.oo]),
        st.sampled_from(["nan", "inf", "-inf", "NaN"]),
        st.text(max_size=5).filter(lambda s: not _parses_as_float(s)),
        st.sampled_from([None, [1.0], [1.0, 2.0], {}, 1j, sp.Symbol("m"), Opaque()]),
        st.integers(min_value=2**1024, max_value=2**1100),
    ),
)
@example(name="l", value=math.nan)
@example(name="g", value="abc")
@example(name="m", value=10**400)
def test_positions_at_names_a_parameter_that_is_not_a_finite_number(name, value):
    values = {**GOOD, name: value}
    refused(PENDULUM.positions_at, values, [0.1], names=[f"parameter {name}"], error=ParameterError)


@FAST
@given(
    q=st.one_of(
        st.lists(st.floats(-3, 3), min_size=2, max_size=4),
        st.just([]),
        st.tuples(st.integers(1, 3), st.integers(2, 3)).flatmap(  # a batch of k rows of n
            lambda kn: st.lists(
                st.lists(st.floats(-3, 3), min_size=kn[1], max_size=kn[1]),
                min_size=kn[0],
                max_size=kn[0],
            )
        ),
        st.just([[[0.1]]]),
    )
)
def test_positions_at_refuses_a_configuration_of_the_wrong_length(q):
    refused(PENDULUM.positions_at, GOOD, q, names=["phi(t)"], error=StateError)


@FAST
@given(
    q=st.one_of(
        st.lists(st.text(max_size=4).filter(lambda s: not _parses_as_float(s)), min_size=1),
        st.sampled_from([["a"], [1j], [None], [[0.1], [0.1, 0.2]], [Opaque()], "abc"]),
    )
)
@example(q=[None])
@example(q=["a"])
@example(q=[1j])
@example(q=[[0.1], [0.1, 0.2]])
def test_positions_at_refuses_a_configuration_that_is_not_numbers(q):
    refused(PENDULUM.positions_at, GOOD, q, error=StateError)


@FAST
@given(
    parameters=st.one_of(
        junk,
        st.dictionaries(
            st.one_of(st.sampled_from(sorted(GOOD)), identifiers, st.integers()),
            st.one_of(st.floats(), st.integers(), junk_atoms),
            max_size=4,
        ),
    ),
    q=st.one_of(junk, st.lists(st.one_of(st.floats(), junk_atoms), max_size=2)),
)
@example(parameters=True, q=[0.1])
@example(parameters=5, q=[0.1])
@example(parameters=[1, 2], q=[0.1])
@example(parameters="m=1", q=[0.1])
@example(parameters=GOOD, q=[math.nan])
def test_positions_at_of_arbitrary_input(parameters, q):
    result = succeeds_or_refuses(PENDULUM.positions_at, parameters, q)
    if not isinstance(result, Exception):
        assert isinstance(result, np.ndarray)


@FAST
@given(time=st.one_of(junk, st.floats()))
@example(time="abc")
@example(time=None)
@example(time=1j)
def test_positions_at_of_arbitrary_time(time):
    succeeds_or_refuses(DRIVEN.positions_at, DRIVEN_GOOD, [0.1], time)


# --- System(..., constraints=...) and the modes ----------------------------------------------

#: Pieces of a constraint in q1, q2: positions, velocities, accelerations, junk.
constraint_pieces = st.sampled_from(
    [q1, q2, q1 - 1, sp.sin(q1), q1.diff(t), q2.diff(t), q1 * q2.diff(t), t, m, 1, 0]
)


@MEDIUM
@given(st.one_of(junk, st.lists(junk, max_size=3)))
def test_system_of_arbitrary_constraints(constraints):
    """Whatever is passed as constraints, the system is built or a library error says why."""
    body = Particle(m, sp.Matrix([q1, q2]))
    succeeds_or_refuses(System, body, (q1, q2), constraints=constraints)


@MEDIUM
@given(st.lists(constraint_pieces, min_size=1, max_size=3), st.integers(2, 3))
def test_a_constraint_not_linear_in_the_velocities_is_named(pieces, power):
    """A velocity raised to a power ≥ 2 (or times another velocity) is refused, by number."""
    body = Particle(m, sp.Matrix([q1, q2]))
    constraint = sp.Add(*pieces) + q1.diff(t) ** power
    error = refused(System, body, (q1, q2), constraints=[constraint], error=ConstraintError)
    assert "not linear in the velocities" in str(error) and "constraint 0" in str(error)


@MEDIUM
@given(st.lists(constraint_pieces, min_size=1, max_size=3), st.floats(-3, 3).filter(bool))
def test_a_constraint_repeated_with_a_factor_is_named_as_dependent(pieces, factor):
    """f and c·f (or a·q̇ and c·a·q̇) have proportional rows: the second one is named."""
    body = Particle(m, sp.Matrix([q1, q2]))
    first = sp.Add(*pieces)
    if not first.has(q1, q2):  # no coordinate and no velocity in it: give it one
        first = first + q1
    second = sp.Float(factor) * first  # a position constraint or a velocity form, scaled
    error = refused(System, body, (q1, q2), constraints=[first, second], error=ConstraintError)
    assert "constraint 1" in str(error) and "not independent" in str(error)


@SLOW
@given(
    st.one_of(
        junk,
        st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=6),
        st.lists(st.lists(st.floats(-4, 4), max_size=3), max_size=3),
    )
)
def test_modes_and_equilibria_of_arbitrary_configurations(value):
    pendulum = _pendulum_for_modes
    values = {"m": 1.0, "l": 1.0, "g": 9.81}
    succeeds_or_refuses(pendulum.normal_modes, values, value)
    succeeds_or_refuses(pendulum.equilibria, values, value)


_pendulum_for_modes = simple_pendulum()
