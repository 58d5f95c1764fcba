"""Lagrange's equations from lagrange_lib against sympy.physics.mechanics (LagrangesMethod)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from oracles import (
    by_name,
    mechanics_n_link,
    mechanics_pendulum_on_cart,
    numeric_accelerations,
    random_state,
)

from lagrange_lib.catalogue import (
    double_pendulum,
    n_link_pendulum,
    pendulum_on_cart,
    simple_pendulum,
)

RNG = np.random.default_rng(7)


def compare(system, oracle, values, states=4, spread=np.pi):
    M, F = system.equations_of_motion()
    M_o, F_o, q_o = oracle
    ours = by_name(values, system.parameters)
    theirs = by_name(values, (M_o.free_symbols | F_o.free_symbols) - {q_o[0].args[0]})
    for _ in range(states):
        q, v = random_state(RNG, system.dof, spread)
        a = numeric_accelerations(M, F, system.coordinates, ours, q, v)
        b = numeric_accelerations(M_o, F_o, q_o, theirs, q, v)
        assert np.allclose(a, b, rtol=1e-10, atol=1e-10), (a, b)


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
