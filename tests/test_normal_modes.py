"""Equilibria and small oscillations: M₀ δq̈ + K δq = 0 about a configuration at rest.

Oracles: the double pendulum's closed form ω² = (2 ∓ √2) g/l, the triple pendulum against
``LagrangesMethod.linearize`` (a first-order system whose eigenvalues are ±iω), the cart's
ω² = g (M + m)/(M l), and the bead on the turning hoop with its bifurcation at ω² = g/R,
followed through a sweep of ω as branches of equilibria.
"""

from __future__ import annotations

import contextlib
import itertools

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import mechanics_n_link_method
from scipy.optimize import brentq
from systems import double_pendulum, particle_in_turning_plane

from lagrange_lib import Particle, System, coordinates
from lagrange_lib.catalogue import (
    bead_on_rotating_hoop,
    damped_pendulum,
    driven_support_pendulum,
    n_link_pendulum,
    pendulum_on_cart,
    spherical_pendulum,
)
from lagrange_lib.errors import (
    ConstraintError,
    LagrangeError,
    ParameterError,
    SingularMassMatrixError,
    StateError,
)
from lagrange_lib.oscillations import NormalModes, follow_branches, join_branches


def test_double_pendulum_frequencies_and_shapes_in_closed_form():
    values = {"m1": 1.0, "m2": 1.0, "l1": 0.8, "l2": 0.8, "g": 9.81}
    modes = double_pendulum().normal_modes(values, [0.0, 0.0])
    expected = np.array([2 - np.sqrt(2), 2 + np.sqrt(2)]) * 9.81 / 0.8
    assert np.allclose(modes.squared_frequencies, expected, rtol=1e-12)
    assert np.allclose(modes.frequencies, np.sqrt(expected), rtol=1e-12)
    assert modes.stable and modes.growth_rates.size == 0
    # In phase (1, √2) for the slow mode, in opposition (−1, √2) for the fast one (y down).
    slow, fast = modes.shapes.T
    assert np.allclose(slow / slow[0], [1, np.sqrt(2)], rtol=1e-10)
    assert np.allclose(fast / fast[0], [1, -np.sqrt(2)], rtol=1e-10)
    # A start along a mode oscillates at its frequency alone: back after one period.
    period = modes.periods[0]
    small = 1e-4 * slow
    run = double_pendulum().simulate(values, [*small, 0, 0], (0, period), t_eval=[period])
    assert np.allclose(run.q[:, -1], small, rtol=0, atol=1e-11)


def test_double_pendulum_equilibria_and_their_instability():
    values = {"m1": 1.0, "m2": 2.0, "l1": 1.0, "l2": 0.5, "g": 9.81}
    system = double_pendulum()
    found = system.equilibria(values)
    assert np.allclose(found, [[0, 0], [0, np.pi], [np.pi, 0], [np.pi, np.pi]], atol=1e-9)
    verdicts = [system.normal_modes(values, q).stable for q in found]
    assert verdicts == [True, False, False, False]
    top = system.normal_modes(values, [np.pi, np.pi])
    # Upside down every direction grows: the eigenvalues of the bottom with g → −g.
    bottom = system.normal_modes(values, [0, 0])
    assert np.allclose(np.sort(top.growth_rates), bottom.frequencies, rtol=1e-10)


@pytest.mark.parametrize(
    ("masses", "lengths"),
    [([1.0, 1.0, 1.0], [0.7, 0.7, 0.7]), ([1.0, 0.7, 0.4], [0.9, 0.6, 0.5])],
    ids=["equal", "unequal"],
)
def test_triple_pendulum_against_lagranges_method_linearize(masses, lengths):
    n = 3
    lm, q = mechanics_n_link_method(n)
    qd = [c.diff() for c in q]
    values = {"g": 9.81, **{f"m{i + 1}": v for i, v in enumerate(masses)}}
    values |= {f"l{i + 1}": v for i, v in enumerate(lengths)}
    op = {c: 0 for c in q} | {c: 0 for c in qd}
    A, _, _ = lm.linearize(q_ind=q, qd_ind=qd, op_point=op, A_and_B=True)
    symbols = {s: values[str(s)] for s in A.free_symbols}
    eig = np.linalg.eigvals(np.array(A.subs(symbols).evalf(), dtype=float))
    assert np.allclose(eig.real, 0, atol=1e-9)
    theirs = np.sort(np.abs(eig.imag))[::2]
    system = n_link_pendulum(n)
    ours = system.normal_modes({str(p): values[str(p)] for p in system.parameters}, np.zeros(n))
    assert np.allclose(ours.frequencies, theirs, rtol=1e-10)


def test_cart_has_a_free_translation_and_one_swing():
    values = {"M": 2.0, "m": 0.5, "l": 0.8, "g": 9.81}
    system = pendulum_on_cart()
    found = system.equilibria(values)
    assert np.allclose(found, [[0, 0], [0, np.pi]], atol=1e-9)  # x is kept where it starts
    modes = system.normal_modes(values, found[0])
    assert modes.frequencies[0] == 0.0  # the cart rolls freely
    assert np.isclose(modes.frequencies[1] ** 2, 9.81 * 2.5 / (2.0 * 0.8), rtol=1e-12)
    # The swing moves the cart against the bob: m l θ + (M + m) x = 0, so x/θ = −m l/(M + m).
    shape = modes.shapes[:, 1]
    assert np.isclose(shape[0] / shape[1], -0.5 * 0.8 / 2.5, rtol=1e-10)


@pytest.mark.parametrize("spin", [2.0, 3.0, 5.0])
def test_turning_hoop_bifurcates_at_omega_squared_g_over_r(spin):
    R, g = 0.5, 9.81
    values = {"R": R, "g": g, "m": 1.0, "omega": spin}
    system = bead_on_rotating_hoop()
    found = system.equilibria(values).ravel()
    bottom = system.normal_modes(values, [0.0])
    critical = g / R
    if spin**2 < critical:
        assert np.allclose(found, [0, np.pi], atol=1e-9)
        assert bottom.stable
        assert np.isclose(bottom.frequencies[0] ** 2, critical - spin**2, rtol=1e-10)
    else:
        side = np.arccos(critical / spin**2)
        assert np.allclose(found, [-side, 0, side, np.pi], atol=1e-8)
        assert not bottom.stable
        assert np.isclose(bottom.growth_rates[0], np.sqrt(spin**2 - critical), rtol=1e-10)
        ring = system.normal_modes(values, [side])
        assert ring.stable
        assert np.isclose(ring.frequencies[0], spin * np.sin(side), rtol=1e-8)
    top = system.normal_modes(values, [np.pi])
    assert np.isclose(top.growth_rates[0], np.sqrt(critical + spin**2), rtol=1e-10)


def test_refusals_name_the_problem():
    values = {"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 9.81}
    with pytest.raises(StateError, match=r"not an equilibrium.*phi1.*System.equilibria"):
        double_pendulum().normal_modes(values, [0.3, 0.0])
    sph = spherical_pendulum()
    with pytest.raises(SingularMassMatrixError, match="singular"):
        sph.normal_modes({str(p): 1.0 for p in sph.parameters}, [0.0, 0.0])
    turning = particle_in_turning_plane(uniform=True)
    with pytest.raises(LagrangeError, match="gyroscopic"):
        turning.normal_modes({"m": 1, "k_x": 1, "k_y": 2, "Omega": 0.5}, [0.0, 0.0])
    with pytest.raises(LagrangeError, match="damping"):
        damped = damped_pendulum()
        damped.normal_modes({str(p): 1.0 for p in damped.parameters}, [0.0])
    driven = driven_support_pendulum()
    with pytest.raises(LagrangeError, match="depend on t explicitly"):
        driven.equilibria({str(p): 1.0 for p in driven.parameters})
    r, phi = coordinates("r phi")
    m, l = sp.symbols("m l", positive=True)
    kept = System(
        Particle(m, sp.Matrix([r * sp.cos(phi), r * sp.sin(phi)])), (r, phi), constraints=[r - l]
    )
    with pytest.raises(ConstraintError, match="without constraints"):
        kept.normal_modes({"m": 1, "l": 1}, [1, 0])
    with pytest.raises(StateError, match="no equilibrium value for phi2"):
        double_pendulum().normal_modes(values, {"phi1": 0.0})


@settings(max_examples=60, deadline=None)
@given(
    st.one_of(
        st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
        st.text(max_size=3),
        st.none(),
        st.lists(st.lists(st.floats(-4, 4), min_size=1, max_size=3), min_size=1, max_size=3),
    )
)
def test_malformed_equilibria_and_guesses_get_a_state_error(value):
    values = {"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 9.81}
    system = _double
    for call in (
        lambda: system.normal_modes(values, value),
        lambda: system.equilibria(values, guesses=value),
    ):
        # The library's message for a malformed or non-equilibrium configuration, or a result.
        with contextlib.suppress(StateError):
            call()


_double = double_pendulum()


def test_hoop_equilibria_hold_the_top_once_at_every_rate():
    # A root found just past π was reported as −π + ε beside π: two tops.
    system = bead_on_rotating_hoop()
    for spin in np.linspace(0.05, 3.0, 119):
        found = system.equilibria({"m": 1.0, "R": 1.0, "g": 9.81, "omega": spin}).ravel()
        assert np.allclose(found, [0.0, np.pi], atol=1e-9), (spin, found)


def test_hoop_branches_make_the_pitchfork_of_the_closed_forms():
    R, g = 1.0, 9.81
    critical = np.sqrt(g / R)
    sweep = np.linspace(0.5, 6.0, 56)
    branches = bead_on_rotating_hoop().equilibrium_branches(
        {"m": 1.0, "R": R, "g": g}, "omega", sweep
    )
    assert [b.parameter for b in branches] == ["omega"] * 4
    bottom, top, *sides = branches
    assert np.array_equal(bottom.values, sweep) and np.array_equal(top.values, sweep)
    assert np.allclose(bottom.configurations, 0, atol=1e-9)
    assert np.allclose(top.configurations, np.pi, atol=1e-9)
    # The bottom is stable below ω² = g/R with Ω² = g/R − ω², unstable above with
    # γ² = ω² − g/R; the top always unstable with γ² = ω² + g/R.
    assert np.array_equal(bottom.stable, sweep < critical)
    assert np.allclose(bottom.squared_frequencies[:, 0], g / R - sweep**2, rtol=1e-9)
    assert not top.stable.any()
    assert np.allclose(top.squared_frequencies[:, 0], -(g / R + sweep**2), rtol=1e-9)
    # The two sides are born from the bottom at the last rate below the bifurcation.
    born = sweep[sweep < critical][-1]
    for side, sign in zip(sides, (-1, 1), strict=True):
        assert (
            side.values[0] == born
            and side.configurations[0, 0] == bottom.configurations[list(sweep).index(born), 0]
        )
        rates, angles = side.values[1:], side.configurations[1:, 0]
        assert np.array_equal(rates, sweep[sweep > critical])
        assert np.allclose(angles, sign * np.arccos(g / (R * rates**2)), atol=1e-8)
        assert side.stable.all()
        assert np.allclose(
            side.squared_frequencies[1:, 0], (rates * np.sin(angles)) ** 2, rtol=1e-8
        )
    # Cut by stability: the bottom in two pieces that share the point where they meet.
    stable_piece, unstable_piece = bottom.pieces()
    assert stable_piece.stable.all() and not unstable_piece.stable[1:].any()
    assert stable_piece.values[-1] == unstable_piece.values[0] == born
    assert "stable, unstable" in repr(bottom)


def test_join_branches_follows_ends_births_and_angles():
    # Two equilibria merge and vanish (a fold): both branches end; one far from any point
    # appears on its own, without a start at the previous value.
    found = [np.array([[0.0], [0.3]]), np.array([[0.05], [0.2]]), np.array([[2.0]])]
    assert join_branches(found) == [[(0, 0), (1, 0)], [(0, 1), (1, 1)], [(2, 0)]]
    # The closest pairs first: 0.18 continues the branch at 0.2, not the one at 0.05.
    found = [np.array([[0.05], [0.2]]), np.array([[0.18], [0.1]])]
    assert join_branches(found) == [[(0, 0), (1, 1)], [(0, 1), (1, 0)]]
    # An angle passing −π continues the branch at π when the coordinate is periodic.
    found = [np.array([[np.pi - 0.01]]), np.array([[-np.pi + 0.01]])]
    assert join_branches(found, periodic=[0]) == [[(0, 0), (1, 0)]]
    assert join_branches(found) == [[(0, 0)], [(1, 0)]]
    assert join_branches(found, reach=0.001, periodic=[0]) == [[(0, 0)], [(1, 0)]]


def test_branch_angles_are_continued_and_pieces_cover_every_point():
    def modes(w2):
        return NormalModes(
            ("q",), np.zeros(1), np.eye(1), w2 * np.eye(1), np.array([w2]), np.eye(1)
        )

    found = [np.array([[np.pi - 0.01]]), np.array([[-np.pi + 0.01]]), np.array([[-np.pi + 0.03]])]
    (branch,) = follow_branches(
        "a", [1, 2, 3], found, [[modes(1.0)], [modes(-1.0)], [modes(1.0)]], [0]
    )
    assert np.allclose(branch.configurations.ravel(), [np.pi - 0.01, np.pi + 0.01, np.pi + 0.03])
    pieces = branch.pieces()
    assert [p.values.tolist() for p in pieces] == [[1.0], [1.0, 2.0], [2.0, 3.0]]
    assert [bool(p.stable[-1]) for p in pieces] == [True, False, True]


def test_equilibrium_branches_refuse_a_bad_sweep():
    system = bead_on_rotating_hoop()
    fixed = {"m": 1.0, "R": 1.0, "g": 9.81}
    with pytest.raises(ParameterError, match=r"cannot sweep 'Omega'.*R, g, m, omega"):
        system.equilibrium_branches(fixed, "Omega", [1.0, 2.0])
    for bad in ([], [[1.0, 2.0]], [1.0, np.nan], "fast"):
        with pytest.raises(ParameterError, match="the values of omega"):
            system.equilibrium_branches(fixed, "omega", bad)
    with pytest.raises(ParameterError, match="dict of numbers"):
        system.equilibrium_branches([1.0, 1.0, 9.81], "omega", [1.0])
    with pytest.raises(ParameterError, match="parameter g has no numeric value"):
        system.equilibrium_branches({"m": 1.0, "R": 1.0}, "omega", [1.0])


def test_guesses_choose_the_equilibria_found():
    system = _double
    values = {"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 9.81}
    assert np.allclose(system.equilibria(values, guesses=[[0.2, -0.1]]), [[0.0, 0.0]], atol=1e-9)
    both = system.equilibria(values, guesses=[[0.2, 3.0], [3.0, 0.1]])
    assert np.allclose(both, [[0.0, np.pi], [np.pi, 0.0]], atol=1e-9)
    # One row of n numbers is one guess.
    assert np.allclose(system.equilibria(values, guesses=[3.1, 3.1]), [[np.pi, np.pi]], atol=1e-9)


@pytest.mark.parametrize(
    ("guesses", "message"),
    [
        ("far", r"guesses must be numbers, shape \(k, 2\); got 'far'"),
        (
            [[0.0, 1.0, 2.0]],
            r"of 2 number\(s\) per row \(phi1\(t\), phi2\(t\)\); got shape \(1, 3\)",
        ),
        ([[0.0, np.nan]], r"one finite configuration of 2 number\(s\).*got shape \(1, 2\)"),
        (np.zeros((2, 2, 2)), r"one finite configuration of 2 number\(s\).*got shape \(2, 2, 2\)"),
    ],
)
def test_malformed_guesses_are_named(guesses, message):
    values = {"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 9.81}
    with pytest.raises(StateError, match=message):
        _double.equilibria(values, guesses=guesses)


def test_default_starts_find_every_equilibrium_of_a_chain():
    # Up to three coordinates the starts are a grid over [−π, π]; beyond, random starts and the
    # zero configuration. A chain of n links rests with each link up or down: 2ⁿ equilibria.
    for n in (3, 4):
        chain = n_link_pendulum(n)
        values = {str(p): 1.0 for p in chain.parameters} | {"g": 9.81}
        found = chain.equilibria(values)
        assert len(found) == 2**n, (n, found)
        absolute = np.cumsum(found, axis=1)  # each link's angle from the vertical
        assert np.allclose(np.cos(absolute) ** 2, 1, atol=1e-9)


def test_only_angles_are_reported_in_minus_pi_to_pi():
    # A spring pendulum on a rail: the mass rests at x = 4 (a length, not wrapped into
    # (−π, π]) with the rod hanging, an angle found at 2π and reported as 0.
    x, phi = coordinates("x phi")
    m, k, g = sp.symbols("m k g", positive=True)
    cart = sp.Matrix([x, 0])
    bob = cart + sp.Matrix([sp.sin(phi), -sp.cos(phi)])
    system = System(
        [Particle(m, cart), Particle(m, bob)], (x, phi), k / 2 * (x - 4) ** 2 + m * g * bob[1]
    )
    values = {"m": 1.0, "k": 10.0, "g": 9.81}
    found = system.equilibria(values, guesses=[[4.5, 2 * np.pi + 0.1]])
    assert np.allclose(found, [[4.0, 0.0]], atol=1e-9)
    assert np.allclose(system.equilibria(values, guesses=[[3.5, 3.0]]), [[4.0, np.pi]], atol=1e-9)


def test_branches_follow_the_guesses_and_join_within_reach():
    system = bead_on_rotating_hoop()
    fixed = {"m": 1.0, "R": 1.0, "g": 9.81}
    # From the bottom alone only the bottom is found, at every rate.
    (bottom,) = system.equilibrium_branches(fixed, "omega", [1.0, 2.0], guesses=[[0.1]])
    assert np.allclose(bottom.configurations, 0, atol=1e-9)
    # The side equilibrium arccos(g/(R ω²)) moves from 0.29 to 0.91 between ω = 3.2 and 4:
    # farther than the default reach (0.5), so two branches; with reach=1, one.
    sides = [[0.5], [-0.5]]
    apart = system.equilibrium_branches(fixed, "omega", [3.2, 4.0], guesses=sides)
    joined = system.equilibrium_branches(fixed, "omega", [3.2, 4.0], guesses=sides, reach=1.0)
    assert [len(b.values) for b in apart] == [1, 1, 1, 1]
    assert [len(b.values) for b in joined] == [2, 2]
    assert np.allclose(
        sorted(np.abs(b.configurations[-1, 0]) for b in joined), [np.arccos(9.81 / 16)] * 2
    )
    # A sweep of one value is a branch of one point per equilibrium.
    single = system.equilibrium_branches(fixed, "omega", [5.0])
    assert sorted(len(b.values) for b in single) == [1, 1, 1, 1]


def test_a_pendulum_in_a_wind_rests_where_tan_phi_is_the_force_over_the_weight():
    # Not symmetric about 0: the rests are φ* = arctan(F/(m g)) and φ* − π, each reported in
    # (−π, π] whatever turn the guess is on, and φ* − π is not taken for the top.
    (phi,) = coordinates("phi")
    m, g, F = sp.symbols("m g F", positive=True)
    bob = sp.Matrix([sp.sin(phi), -sp.cos(phi)])
    system = System([Particle(m, bob)], (phi,), m * g * bob[1], forces=[sp.Matrix([F, 0])])
    values = {"m": 1.0, "g": 9.81, "F": 9.81 * np.tan(0.5)}
    assert np.allclose(system.equilibria(values).ravel(), [0.5 - np.pi, 0.5], atol=1e-9)
    for turns in (-1, 1, 2):
        again = system.equilibria(
            values, guesses=[[0.4 + 2 * np.pi * turns], [-2.5 + 2 * np.pi * turns]]
        )
        assert np.allclose(again.ravel(), [0.5 - np.pi, 0.5], atol=1e-9), turns


def test_normal_modes_take_the_equilibrium_keyed_by_coordinate_or_by_name():
    values = {"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 9.81}
    phi1, phi2 = _double.coordinates
    listed = _double.normal_modes(values, [0.0, 0.0])
    assert listed.coordinates == ("phi1", "phi2")
    assert np.array_equal(listed.equilibrium, [0.0, 0.0])
    for keyed in ({phi1: 0.0, phi2: 0.0}, {"phi1": 0.0, "phi2": 0.0}, {phi1: 0.0, "phi2": 0.0}):
        modes = _double.normal_modes(values, keyed)
        assert np.allclose(modes.squared_frequencies, listed.squared_frequencies, rtol=1e-12)
    top = _double.normal_modes(values, {"phi1": np.pi, phi2: np.pi})
    assert np.array_equal(top.equilibrium, [np.pi, np.pi])
    with pytest.raises(StateError, match=r"no equilibrium value for phi2\(t\)"):
        _double.normal_modes(values, {phi1: 0.0})


def test_normal_modes_name_what_is_wrong_with_the_configuration():
    values = {"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 9.81}
    with pytest.raises(StateError, match=r"one configuration of 2 number\(s\)"):
        _double.normal_modes(values, [[0.0, 0.0], [0.0, 0.0]])
    # Off rest in φ₂ alone: the force at rest is on φ₂, −m₂ g l₂ sin 0.5 = −4.70.
    with pytest.raises(StateError, match=r"on phi2\(t\) is -4\.7, not 0"):
        _double.normal_modes(values, [0.0, 0.5])


def test_rest_is_judged_within_1e_8_of_the_stiffness_times_the_configuration():
    # A spring k (x − 4)²/2: K = k, the rest at x = 4, and the force at rest k (4 − x). The
    # tolerance is 1e-8 · max(1, |K|·max(1, |q|)): here 4e-8 about x = 4, so a configuration
    # 2e-8 off rest is accepted and one 6e-8 off is refused; about x = 0 (a spring resting
    # at 0) the tolerance is 1e-8, and 1.5e-8 is refused.
    (x,) = coordinates("x")
    k, x0 = sp.symbols("k x0", real=True)
    spring = System([Particle(1, sp.Matrix([x, 0]))], (x,), k / 2 * (x - x0) ** 2)
    far = {"k": 1.0, "x0": 4.0}
    assert np.allclose(spring.normal_modes(far, [4.0 + 2e-8]).squared_frequencies, [1.0])
    with pytest.raises(StateError, match="is not an equilibrium"):
        spring.normal_modes(far, [4.0 + 6e-8])
    near = {"k": 1.0, "x0": 0.0}
    assert np.allclose(spring.normal_modes(near, [0.5e-8]).squared_frequencies, [1.0])
    with pytest.raises(StateError, match="is not an equilibrium"):
        spring.normal_modes(near, [1.5e-8])


def test_damping_is_refused_from_1e_9_of_the_mass_matrix_scale():
    # The damped pendulum's linearised equation has C = b l² in δq̇; M₀ = m l².
    system = damped_pendulum()
    light = {"m": 1.0, "l": 1.0, "g": 9.81}
    assert system.normal_modes(light | {"b": 0.5e-9}, [0.0]).stable
    with pytest.raises(LagrangeError, match="terms in δq̇"):
        system.normal_modes(light | {"b": 1.5e-9}, [0.0])
    # Relative to M₀: for m = 10⁴ a drag of 10⁻⁸ is far below 1e-9 · 10⁴.
    assert system.normal_modes({"m": 1e4, "l": 1.0, "g": 9.81, "b": 1e-8}, [0.0]).stable


def test_a_singular_configuration_is_not_an_equilibrium_and_warns_of_nothing():
    # U = k/r at r = 0: the force there is infinite. Refused with the library's message, not
    # with numpy's warnings or scipy's error about infinities.
    import warnings

    (r,) = coordinates("r")
    k = sp.Symbol("k", positive=True)
    system = System([Particle(1, sp.Matrix([r, 0]))], (r,), k / r)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(StateError, match="is not an equilibrium"):
            system.normal_modes({"k": 1.0}, [0.0])


def _spring_on_a_line(potential) -> System:
    """A unit mass on the x axis with the potential ``potential(x)``: M = 1, F = −U′(x)."""
    (x,) = coordinates("x")
    return System([Particle(1, sp.Matrix([x, 0]))], (x,), potential(x))


def test_a_guess_that_fails_does_not_end_the_search():
    # U = k/r + s r²/2 rests where k/r² = s r: r³ = k/s = 1/8, r = 1/2. From r = 0 the root
    # search fails (the force is infinite there); from r = 1e-300 it stops at once (k/r²
    # overflows to inf), a point that is not a rest. Either way the next guess still counts.
    k, s = sp.symbols("k s", positive=True)
    system = _spring_on_a_line(lambda r: k / r + s * r**2 / 2)
    values = {"k": 1.0, "s": 8.0}
    for first in (0.0, 1e-300):
        found = system.equilibria(values, guesses=[[first], [1.0]])
        assert found.shape == (1, 1) and np.allclose(found, 0.5, rtol=0, atol=1e-9), first


def test_two_rests_far_out_are_told_apart_to_1e_7_whatever_their_size():
    # U′ = (x − a)(x − b): rests at a = 1000 and b = 1000.001, 1e-3 apart: farther than 1e-7,
    # though within a relative 1e-5 of their size (1e-2), so two equilibria.
    a, b = 1000.0, 1000.001
    A, B = sp.symbols("a b", real=True)
    system = _spring_on_a_line(lambda x: (x - A) ** 2 * (2 * x - 3 * B + A) / 6)
    x = sp.Symbol("x")
    assert sp.expand(sp.diff((x - A) ** 2 * (2 * x - 3 * B + A) / 6, x) - (x - A) * (x - B)) == 0
    found = system.equilibria({"a": a, "b": b}, guesses=[[a - 0.1], [b + 0.1]])
    assert found.shape == (2, 1) and np.allclose(found, [[a], [b]], rtol=0, atol=1e-7)


def test_rests_closer_than_1e_7_are_reported_once():
    # U′ = x (x − b) with b = 5e-8: the rests 0 and b, 5e-8 apart, are one equilibrium,
    # reported at either of them.
    B = sp.Symbol("b", real=True)
    system = _spring_on_a_line(lambda x: x**3 / 3 - B * x**2 / 2)
    found = system.equilibria({"b": 5e-8}, guesses=[[-0.1], [0.1]])
    assert found.shape == (1, 1)
    assert abs(found[0, 0] - 2.5e-8) <= 2.5e-8 + 1e-9


def _lattice(n: int) -> System:
    """Unit masses at (q₁, q₂), (q₃, q₄ or 0) in U = −Σ cos(3 qᵢ)/3: M = 1, F = −sin 3qᵢ."""
    q = coordinates(" ".join(f"q{i + 1}" for i in range(n)))
    padded = [*q, 0] if n % 2 else list(q)
    particles = [Particle(1, sp.Matrix(padded[i : i + 2])) for i in range(0, n, 2)]
    return System(particles, q, -sum(sp.cos(3 * c) for c in q) / 3)


def test_three_coordinates_are_searched_on_the_grid_of_sevenths_of_two_pi():
    # The rests are qᵢ = jπ/3, j = −2, …, 3 in (−π, π]: 6³ = 216, and the grid of
    # starts −π, −2π/3, …, π in each coordinate lands on every one of them.
    found = _lattice(3).equilibria({})
    lattice = np.array(list(itertools.product(np.arange(-2, 4) * np.pi / 3, repeat=3)))
    assert found.shape == (216, 3)
    assert np.allclose(found, lattice, rtol=0, atol=1e-9)


def test_four_coordinates_are_searched_from_the_zero_configuration_and_200_random_starts():
    # 7⁴ = 2401 grid points would be too many root searches: 201 starts, so of the
    # 6⁴ = 1296 rests of the lattice at most 201 are found, each a rest and 0 among them.
    found = _lattice(4).equilibria({})
    assert 1 < len(found) <= 201
    assert np.allclose(np.sin(3 * found), 0, atol=1e-7)
    assert np.all((found > -np.pi) & (found <= np.pi + 1e-12))
    assert np.any(np.all(np.abs(found) < 1e-12, axis=1))


def test_a_coordinate_off_periodic_by_a_millionth_is_not_taken_for_an_angle():
    # U = −cos x + ε x²/2, ε = 1e-6: F = −sin x − ε x changes by 2π ε = 6.3e-6 under a
    # 2π shift, so x is not an angle and its rest beyond π, where sin x = −ε x, is kept there
    # (x = π + δ with δ = επ/(1 − ε)), not wrapped to −π + δ.
    eps = 1e-6
    system = _spring_on_a_line(lambda x: -sp.cos(x) + eps * x**2 / 2)
    beyond = brentq(lambda x: np.sin(x) + eps * x, 3.0, 3.3)
    assert np.isclose(beyond, np.pi + eps * np.pi / (1 - eps), rtol=0, atol=1e-12)
    found = system.equilibria({}, guesses=[[3.0]])
    assert found.shape == (1, 1) and np.allclose(found, beyond, rtol=0, atol=1e-9)


def test_a_soft_spring_far_out_is_judged_on_its_stiffness_times_the_configuration():
    # k = 0.01, rest at x = 100: the tolerance 1e-8 · max(1, |K|·max(1, |q|)) is
    # 1e-8 · max(1, 0.01 · 100) = 1e-8, so 5e-7 off rest (a force of 5e-9) is accepted and
    # 1e-5 off (a force of 1e-7) refused: |q| alone (1e-6) would accept both.
    k, x0 = sp.symbols("k x0", real=True)
    spring = _spring_on_a_line(lambda x: k / 2 * (x - x0) ** 2)
    soft = {"k": 0.01, "x0": 100.0}
    assert np.allclose(spring.normal_modes(soft, [100.0 + 5e-7]).squared_frequencies, [0.01])
    with pytest.raises(StateError, match="is not an equilibrium"):
        spring.normal_modes(soft, [100.0 + 1e-5])
