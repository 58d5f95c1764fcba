"""Behaviour of lagrange_lib.system that the mutation run showed no other test checked.

Positions and drawings of a driven system at times other than 0, the messages of refused
configurations and initial states, the solver settings that reach scipy, the repr, the
default sketch, and what System says of particles, positions, forces, constraints and
sketches it refuses.
"""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from lagrange_lib import Particle, System, coordinates, t
from lagrange_lib.errors import (
    ConstraintError,
    LagrangeTypeError,
    MassError,
    PositionError,
    StateError,
)
from lagrange_lib.sketch import Circle, Pulley, Rod, Support, chain

M, L, G, A, NU = sp.symbols("m l g a nu", positive=True)
DRIVEN = {"m": 1.0, "l": 0.8, "g": 9.81, "a": 0.3, "nu": 2.0}


def driven_pendulum() -> System:
    """A pendulum (y up) whose support moves as S(t) = (a cos νt, 0), drawn from the support."""
    (phi,) = coordinates("phi")
    support = sp.Matrix([A * sp.cos(NU * t), 0])
    r = support + L * sp.Matrix([sp.sin(phi), -sp.cos(phi)])
    return System(
        [Particle(M, r)], [phi], potential=M * G * r[1], sketch=[Support(support), Rod(support, 0)]
    )


def support_by_hand(time):
    """S(t) with the numbers of DRIVEN, worked directly."""
    time = np.asarray(time, dtype=float)
    return np.stack([DRIVEN["a"] * np.cos(DRIVEN["nu"] * time), np.zeros_like(time)], axis=-1)


def bob_by_hand(phi, time):
    """r(φ, t) = S(t) + l (sin φ, −cos φ) with the numbers of DRIVEN."""
    phi = np.asarray(phi, dtype=float)
    swing = DRIVEN["l"] * np.stack([np.sin(phi), -np.cos(phi)], axis=-1)
    return support_by_hand(time) + swing


def oscillator() -> System:
    """A mass m on a spring k along x: ẍ = −(k/m) x."""
    (x,) = coordinates("x")
    m, k = sp.symbols("m k", positive=True)
    return System([Particle(m, sp.Matrix([x, 0]))], [x], potential=k * x**2 / 2)


SPRING = {"m": 2.0, "k": 8.0}  # ω = 2


def oscillator_rhs(time, y):
    """The oscillator's first-order system, written by hand (works on (2,) and (2, k) states)."""
    omega2 = SPRING["k"] / SPRING["m"]
    return np.array([y[1], -omega2 * y[0]])


# --- a driven system is placed at the time asked for ---------------------------------------------


def test_positions_at_a_later_time_follow_the_moving_support():
    s = driven_pendulum()
    at = s.positions_at(DRIVEN, [0.4], time=1.3)
    np.testing.assert_allclose(at, [bob_by_hand(0.4, 1.3)], atol=1e-12)
    batch = s.positions_at(DRIVEN, [[0.4], [-0.2]], time=1.3)
    np.testing.assert_allclose(batch, [[bob_by_hand(0.4, 1.3)], [bob_by_hand(-0.2, 1.3)]])


def test_drawing_points_put_the_particle_and_the_driven_support_where_they_are_at_each_time():
    s = driven_pendulum()
    drawn_layout, points, sizes = s.drawing(DRIVEN)
    phis = np.array([0.4, -0.2, 1.0])
    times = np.array([0.0, 0.7, 1.3])
    drawn = points([phis], times)
    assert drawn.shape == (3, 2, 2)
    np.testing.assert_allclose(drawn[:, 0], bob_by_hand(phis, times), atol=1e-12)
    np.testing.assert_allclose(drawn[:, 1], support_by_hand(times), atol=1e-12)
    assert drawn_layout.particles == (0,)
    assert sizes.shape == (0,)


def test_drawing_points_refuse_a_complex_configuration_rather_than_drop_its_imaginary_part():
    _, points, _ = driven_pendulum().drawing(DRIVEN)
    with pytest.raises(TypeError, match="complex"):
        points([[0.4 + 0.1j]], [0.0])


@pytest.mark.parametrize(
    ("radius", "names"), [(L * (1 + t), "t"), (L * sp.Symbol("phi"), "phi(t)")], ids=["t", "phi"]
)
def test_a_drawn_radius_that_changes_with_time_or_a_coordinate_is_refused(radius, names):
    # A radius is evaluated once, when the values are bound: one that moves would be drawn
    # frozen at t = 0, q = 0.
    (phi,) = coordinates("phi")
    radius = radius.subs(sp.Symbol("phi"), phi)
    bob = L * sp.Matrix([sp.sin(phi), -sp.cos(phi)])
    message = (
        f"the sketch draws a radius {radius} that changes with {names}; a radius is drawn once"
    )
    with pytest.raises(PositionError, match=re.escape(message)):
        System([Particle(M, bob)], [phi], potential=0, sketch=[Circle(sp.Matrix([0, 0]), radius)])
    s = System([Particle(M, bob)], [phi], potential=0, sketch=[Pulley(sp.Matrix([0, 0]), L / 2)])
    _, _, sizes = s.drawing({"l": 0.8, "m": 1.0})
    assert sizes.tolist() == [0.4]


# --- refused configurations say what was given ------------------------------------------------


def test_a_configuration_that_is_not_numbers_is_refused_naming_the_coordinates_and_the_input():
    s = driven_pendulum()
    with pytest.raises(StateError, match=re.escape("one per coordinate phi(t))") + ".*q=\\['a'\\]"):
        s.positions_at(DRIVEN, ["a"])
    with pytest.raises(StateError, match=re.escape("time='soon'")):
        s.positions_at(DRIVEN, [0.1], time="soon")


def test_a_configuration_that_is_not_finite_is_refused_showing_the_values():
    s = driven_pendulum()
    with pytest.raises(StateError, match=re.escape("q=[nan] at time 0.0 is not finite")):
        s.positions_at(DRIVEN, [float("nan")])
    with pytest.raises(StateError, match=re.escape("q=[0.1] at time inf is not finite")):
        s.positions_at(DRIVEN, [0.1], time=float("inf"))


# --- initial states keyed by something else than a coordinate ----------------------------------


def test_a_key_that_is_neither_coordinate_nor_velocity_keeps_its_own_name():
    s = driven_pendulum()
    (phi,) = s.coordinates
    theta = sp.Symbol("theta")
    assert s.state_name(theta) == "theta"
    assert s.state_name(sp.Function("psi")(t).diff(t)) == "Derivative(psi(t), t)"
    with pytest.raises(StateError, match=r"unknown initial value\(s\) for theta; .*phi, phi_dot"):
        s.initial_state({phi: 0.1, theta: 2.0})


@pytest.mark.parametrize("initial", ["0.1, 0.0", None], ids=["text", "none"])
def test_an_initial_state_given_as_text_or_none_is_refused_as_neither_dict_nor_sequence(initial):
    s = driven_pendulum()
    message = f"initial must be a dict or a sequence of numbers, got {initial!r}."
    with pytest.raises(StateError, match=re.escape(message)):
        s.initial_state(initial)


def test_an_initial_state_of_words_is_refused_and_one_of_sympy_numbers_is_floats():
    s = driven_pendulum()
    with pytest.raises(
        StateError, match=re.escape("the initial state ['up', 'still'] is not made")
    ):
        s.initial_state(["up", "still"])
    state = s.initial_state([sp.pi / 6, sp.Rational(1, 2)])
    assert state.dtype == np.float64 and state.tolist() == [float(sp.pi / 6), 0.5]
    keyed = s.initial_state({"phi": sp.pi / 6})
    assert keyed.dtype == np.float64 and keyed.tolist() == [float(sp.pi / 6), 0.0]


# --- the solver settings reach scipy ------------------------------------------------------------


def test_simulate_hands_rtol_and_atol_to_the_solver():
    """The steps of a run equal those of solve_ivp on the hand-written equations, same settings.

    The amplitude is small, so the loose atol alone sets the step size: swapping or dropping
    either tolerance changes the steps.
    """
    y0 = [1e-3, 0.0]
    rtol, atol = 1e-10, 1e-4
    run = oscillator().simulate(SPRING, y0, (0.0, 3.0), method="DOP853", rtol=rtol, atol=atol)
    reference = solve_ivp(oscillator_rhs, (0.0, 3.0), y0, method="DOP853", rtol=rtol, atol=atol)
    assert len(run.t) == len(reference.t)
    np.testing.assert_allclose(run.t, reference.t, rtol=1e-9)
    np.testing.assert_allclose(run.q[0], 1e-3 * np.cos(2.0 * run.t), atol=1e-4)


def test_simulate_ensemble_hands_its_options_to_the_solver():
    s = oscillator()
    Y0 = np.array([[1.0, 0.0], [0.0, 2.0]])  # x = cos 2t and x = sin 2t
    times, Y = s.simulate_ensemble(SPRING, Y0, (0.0, 1.0), rtol=1e-11, atol=1e-11, max_step=0.05)
    assert np.all(np.diff(times) <= 0.05 + 1e-12)
    assert len(times) >= 21
    np.testing.assert_allclose(Y[0, 0], np.cos(2.0 * times), atol=1e-9)
    np.testing.assert_allclose(Y[1, 0], np.sin(2.0 * times), atol=1e-9)
    np.testing.assert_allclose(Y[1, 1], 2.0 * np.cos(2.0 * times), atol=1e-9)


# --- repr -----------------------------------------------------------------------------------


def test_repr_counts_the_particles_and_lists_the_coordinates():
    phi1, phi2 = coordinates("phi1 phi2")
    r1 = L * sp.Matrix([sp.sin(phi1), -sp.cos(phi1)])
    r2 = r1 + L * sp.Matrix([sp.sin(phi2), -sp.cos(phi2)])
    s = System([Particle(M, r1), Particle(M, r2)], [phi1, phi2])
    assert repr(s) == "System(2 particle(s), coordinates (phi1(t), phi2(t)))"


# --- a constrained start is checked only when its time and state are numbers -----------------


def pendulum_on_a_circle() -> System:
    """A mass in the plane (y up) held on x² + y² = l² by a multiplier."""
    x, y = coordinates("x y")
    return System(
        [Particle(M, sp.Matrix([x, y]))],
        (x, y),
        potential=M * G * y,
        constraints=[x**2 + y**2 - L**2],
    )


CIRCLE = {"m": 1.0, "l": 1.0, "g": 9.81}


def test_a_span_that_is_not_two_real_numbers_is_refused_before_the_start_is_checked():
    # The start (1.2, 0) is off the circle (residual 1.2² − 1 = 0.44), but a span whose start
    # is complex, or that is not numbers at all, has no start time to check it at: the span's
    # own refusal comes first, and the complex time is not read as its real part; nor is a
    # span of None read as a start at t = nan, or one too large for a float let through.
    s = pendulum_on_a_circle()
    off = [1.2, 0.0, 0.0, 0.0]
    for span in ((1 + 0j, 2.0), "soon", None, (10**400, 1.0)):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(
                StateError, match=re.escape(f"t_span must be two numbers (t0, t1), got {span!r}")
            ):
                s.simulate(CIRCLE, off, span)
    with pytest.raises(StateError, match=re.escape("t_span (nan, 1.0) must be two different")):
        s.simulate(CIRCLE, off, (float("nan"), 1.0))
    # A span of ints starts at 0: the start is checked there.
    with pytest.raises(StateError, match=r"off constraint 0 .*its residual is 0\.44 at t = 0\.0;"):
        s.simulate(CIRCLE, off, [0, 2])


def test_a_start_that_is_not_finite_is_named_as_such_even_off_the_constraint():
    # x = 1.2 is off the circle, and ẋ is NaN: the NaN is what is wrong with the state.
    s = pendulum_on_a_circle()
    with pytest.raises(StateError, match=re.escape("the initial state is not finite in x_dot")):
        s.simulate(CIRCLE, [1.2, 0.0, float("nan"), 0.0], (0.0, 1.0))


# --- what System makes of its arguments, and the messages of those it refuses ----------------


def two_coordinates():
    """A particle in the plane at (q1, q2), and its coordinates."""
    q1, q2 = coordinates("q1 q2")
    return Particle(M, sp.Matrix([q1, q2])), (q1, q2)


def refusal(error, message):
    """pytest.raises for ``error`` whose message contains ``message`` word for word."""
    return pytest.raises(error, match=re.escape(message))


def test_a_mass_that_is_infinite_or_may_be_complex_is_refused_and_a_position_is_named():
    # oo is positive and real, and k + i (k a symbol without assumptions) is not known to be
    # complex: only the search for oo and i finds them.
    k = sp.Symbol("k")
    for mass in (sp.oo, k + sp.I, 3 * sp.I * k):
        with refusal(MassError, f"mass {mass} must be a positive, finite number or symbol."):
            Particle(mass, sp.Matrix([t, 0]))
    assert Particle(k, sp.Matrix([t, 0])).mass == k
    with refusal(PositionError, "particle position must have 2 or 3 Cartesian components, got 1."):
        Particle(M, [t])


def test_particles_that_are_not_a_list_or_an_empty_list_are_refused_by_name():
    body, coords = two_coordinates()
    with refusal(LagrangeTypeError, "particles must be a list, got int 5."):
        System(5, coords)
    with refusal(PositionError, "a system needs at least one Particle."):
        System([], coords)


def test_a_potential_given_as_text_is_refused_by_name():
    body, coords = two_coordinates()
    with refusal(LagrangeTypeError, "potential is the string 'g*q2'; pass a sympy expression."):
        System(body, coords, potential="g*q2")


def test_the_default_sketch_is_a_chain_in_the_plane_and_nothing_in_space():
    q1, q2 = coordinates("q1 q2")
    plane = System([Particle(M, sp.Matrix([q1, 0])), Particle(M, sp.Matrix([q1, q2]))], (q1, q2))
    assert plane.sketch == tuple(chain(2))
    assert plane.sketch == (Support((0, 0)), Rod((0, 0), 0), Rod(0, 1))
    space = System(Particle(M, sp.Matrix([q1, q2, 0])), (q1, q2))
    assert space.sketch == ()


def test_a_position_in_a_twin_of_a_coordinate_names_the_twin_and_the_particle():
    # phi(t) made without coordinates() prints as the coordinate phi(t), but it is another
    # function (not real): the position would not depend on the coordinate at all.
    (phi,) = coordinates("phi")
    twin = sp.Function("phi")(t)
    assert twin != phi and str(twin) == str(phi)
    good = Particle(M, L * sp.Matrix([sp.sin(phi), -sp.cos(phi)]))
    bad = Particle(M, L * sp.Matrix([sp.sin(twin), -sp.cos(phi)]))
    with refusal(
        PositionError,
        "position of particle 1 uses phi(t) with other assumptions than the coordinate of that "
        "name; make both with coordinates().",
    ):
        System([good, bad], [phi])
    stray = Particle(M, sp.Matrix([sp.Function("psi")(t), 0]))
    with refusal(
        PositionError,
        "position of particle 1 depends on psi(t), which is not among the coordinates phi(t);",
    ):
        System([good, stray], [phi])


def test_a_position_that_holds_a_velocity_is_refused():
    (x,) = coordinates("x")
    with refusal(
        PositionError,
        "position of particle 0 contains a velocity; a transformation relation r(q, t) depends "
        "on coordinates and time only.",
    ):
        System(Particle(M, sp.Matrix([x + x.diff(t), 0])), [x])


def test_forces_or_a_sketch_that_are_not_a_list_are_refused_by_name():
    body, coords = two_coordinates()
    with refusal(LagrangeTypeError, "forces must be a list, got int 5."):
        System(body, coords, forces=5)
    with refusal(LagrangeTypeError, "sketch must be a list, got int 5."):
        System(body, coords, sketch=5)


def test_a_single_constraint_and_an_eq_are_kept_as_f_of_f_equal_zero():
    body, (q1, q2) = two_coordinates()
    assert System(body, (q1, q2), constraints=q1 - 2 * q2).constraints == (q1 - 2 * q2,)
    assert System(body, (q1, q2), constraints=sp.Eq(q1, 2 * q2)).constraints == (q1 - 2 * q2,)
    eq = System(body, (q1, q2), constraints=[q1 + q2, sp.Eq(q1**2, 2 * q2)])
    assert eq.constraints == (q1 + q2, q1**2 - 2 * q2)
    with refusal(LagrangeTypeError, "constraint 0 is the string 'q1 - q2'; write it as a sympy"):
        System(body, (q1, q2), constraints="q1 - q2")


@pytest.mark.parametrize(
    ("equation", "value"), [((1, 1), "True"), ((1, 2), "False")], ids=["true", "false"]
)
def test_an_eq_that_sympy_already_evaluated_is_refused(equation, value):
    body, (q1, q2) = two_coordinates()
    with refusal(
        ConstraintError,
        f"constraint 1 is {value}: an Eq that sympy already evaluated; pass the expression f of "
        "f = 0 itself.",
    ):
        System(body, (q1, q2), constraints=[q1 - q2, sp.Eq(*equation)])


def test_constraints_that_are_not_a_list_or_not_expressions_are_refused_by_name():
    body, (q1, q2) = two_coordinates()
    with refusal(LagrangeTypeError, "constraints must be a list, got int 5."):
        System(body, (q1, q2), constraints=5)
    with refusal(LagrangeTypeError, "constraint 1 must be a scalar expression, got list."):
        System(body, (q1, q2), constraints=[q1 - q2, [q1]])


def test_a_sketch_in_a_function_that_is_not_a_coordinate_names_it():
    # psi(t) has no free symbol but t: only the function itself shows that it is foreign.
    body, coords = two_coordinates()
    psi = sp.Function("psi")(t)
    with refusal(
        PositionError,
        "the sketch uses psi(t), which is neither a coordinate nor a parameter of the system;",
    ):
        System(body, coords, sketch=[Support((psi, 0)), Rod((psi, 0), 0)])
    with refusal(PositionError, "the sketch uses b, psi(t), which is neither"):
        System(body, coords, sketch=[Support((psi, sp.Symbol("b")))])


@pytest.mark.parametrize("alone", [True, False], ids=["alone", "first-of-two"])
def test_a_constraint_whose_row_vanishes_identically_is_refused_when_the_system_is_made(alone):
    # sin²q1 + cos²q1 − 1 involves q1 but is 0 everywhere: its row a = (0, 0) leaves its
    # multiplier undetermined. Alone or first, it is refused at once, not at the first solve.
    body, (q1, q2) = two_coordinates()
    empty = sp.sin(q1) ** 2 + sp.cos(q1) ** 2 - 1
    constraints = [empty] if alone else [empty, q1 - q2]
    with refusal(
        ConstraintError,
        f"constraint 0, {empty} = 0, is not independent of the coordinates: its row a = [0, 0]",
    ):
        System(body, (q1, q2), constraints=constraints)


def test_a_lone_pfaffian_with_vanishing_coefficients_is_refused_and_a_lone_good_one_kept():
    body, (q1, q2) = two_coordinates()
    pfaffian = (sp.sin(q2) ** 2 + sp.cos(q2) ** 2 - 1) * q1.diff(t)
    with refusal(ConstraintError, f"constraint 0, {pfaffian} = 0, is not independent of the"):
        System(body, (q1, q2), constraints=[pfaffian])
    kept = System(body, (q1, q2), constraints=[q1 - 2 * q2])
    assert kept.constraint_matrix[0] == sp.Matrix([[1, -2]])
