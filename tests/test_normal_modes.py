"""Equilibria and small oscillations: M₀ δq̈ + K δq = 0 about a configuration at rest.

Oracles: the double pendulum's closed form ω² = (2 ∓ √2) g/l, the triple pendulum against
``LagrangesMethod.linearize`` (a first-order system whose eigenvalues are ±iω), the cart's
ω² = g (M + m)/(M l), and the bead on the turning hoop with its bifurcation at ω² = g/R.
"""

from __future__ import annotations

import contextlib

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from oracles import mechanics_n_link_method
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
    SingularMassMatrixError,
    StateError,
)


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
