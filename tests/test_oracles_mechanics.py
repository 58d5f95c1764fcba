"""Lagrange's equations from lagrange_lib against sympy.physics.mechanics (LagrangesMethod)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from oracles import (
    by_name,
    mechanics_double_pendulum_on_driven_support,
    mechanics_n_link,
    mechanics_particle_in_turning_plane,
    mechanics_pendulum_on_cart,
    numeric_accelerations,
    random_state,
)
from systems import double_pendulum_on_driven_support, particle_in_turning_plane

from lagrange_lib.catalogue import (
    double_pendulum,
    n_link_pendulum,
    pendulum_on_cart,
    simple_pendulum,
)

RNG = np.random.default_rng(7)


def compare(system, oracle, values, states=4, spread=np.pi):
    """q̈ of the library and of the oracle agree at random states (and random times)."""
    M, F = system.equations_of_motion
    M_o, F_o, q_o = oracle
    ours = by_name(values, system.parameters)
    theirs = by_name(values, (M_o.free_symbols | F_o.free_symbols) - {q_o[0].args[0]})
    for _ in range(states):
        q, v = random_state(RNG, system.dof, spread)
        time = RNG.uniform(0, 10)
        a = numeric_accelerations(M, F, system.coordinates, ours, q, v, time)
        b = numeric_accelerations(M_o, F_o, q_o, theirs, q, v, time)
        assert np.allclose(a, b, rtol=1e-10, atol=1e-10), f"q̈ = {a}, LagrangesMethod {b}"


def pendulum_values(n):
    values = {"g": 9.81}
    for i in range(1, n + 1):
        values[f"m{i}"] = RNG.uniform(0.5, 2)
        values[f"l{i}"] = RNG.uniform(0.5, 2)
    return values


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_n_link_pendulum_matches_lagranges_method(n):
    compare(n_link_pendulum(n), mechanics_n_link(n), pendulum_values(n))


def test_simple_and_double_pendulum_of_the_text_match():
    simple = simple_pendulum()
    values = {"m": 1.3, "l": 0.7, "g": 9.81}
    M_o, F_o, q_o = mechanics_n_link(1)
    rename = {
        s: sp.Symbol(str(s)[0], positive=True)
        for s in M_o.free_symbols | F_o.free_symbols
        if str(s) in ("m1", "l1")
    }
    renamed = (M_o.subs(rename), F_o.subs(rename), q_o)
    compare(simple, renamed, values)
    compare(double_pendulum(), mechanics_n_link(2), pendulum_values(2))


def test_pendulum_on_a_sliding_cart_matches():
    compare(
        pendulum_on_cart(),
        mechanics_pendulum_on_cart(),
        {"M": 2.5, "m": 0.8, "l": 1.1, "g": 9.81},
        spread=3,
    )


def test_particle_in_a_turning_plane_matches_lagranges_method():
    # Two coordinates, and a frame that turns at a varying rate: the velocity-linear part
    # of E_c gives the Coriolis force, which the one-coordinate rheonomic systems cannot show.
    system = particle_in_turning_plane()
    values = {"m": 1.3, "k_x": 2.0, "k_y": 0.7, "Omega": 1.7, "A": 0.4, "nu": 2.3}
    assert not system.is_scleronomic
    compare(system, mechanics_particle_in_turning_plane(), values, states=6, spread=2)


def test_double_pendulum_on_a_driven_support_matches_lagranges_method():
    system = double_pendulum_on_driven_support()
    values = {**pendulum_values(2), "a": 0.3, "b": 0.2, "nu": 2.5}
    assert not system.is_scleronomic
    compare(system, mechanics_double_pendulum_on_driven_support(), values, states=6)


def test_accelerations_are_solved_jointly_and_agree_with_the_oracle():
    dp = double_pendulum()
    values = pendulum_values(2)
    M_o, F_o, q_o = mechanics_n_link(2)
    acc = dp.accelerations
    ours = by_name(values, dp.parameters)
    for _ in range(3):
        q, v = random_state(RNG, 2)
        subs = dict(ours)
        for c, vv in zip(dp.coordinates, v, strict=True):
            subs[c.diff()] = vv
        at_q = dict(zip(dp.coordinates, q, strict=True))
        numeric = [float(acc[c.diff(c.args[0], 2)].subs(subs).subs(at_q)) for c in dp.coordinates]
        theirs = by_name(values, (M_o.free_symbols | F_o.free_symbols) - {q_o[0].args[0]})
        assert np.allclose(numeric, numeric_accelerations(M_o, F_o, q_o, theirs, q, v), rtol=1e-10)
