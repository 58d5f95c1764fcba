"""Particles and systems built from transformation relations (§2-1)."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from lagrange_lib import (
    CoordinateError,
    LagrangeTypeError,
    MassError,
    ParameterError,
    Particle,
    PositionError,
    StateError,
    System,
    coordinates,
    lagrange_equations,
    solve_accelerations,
)
from lagrange_lib.catalogue import (
    double_pendulum,
    n_link_pendulum,
    pendulum_on_cart,
    simple_pendulum,
)


def test_pendulum_positions_follow_the_transformation_relations():
    dp = double_pendulum()
    params = {"m1": 1, "m2": 2, "l1": 1.5, "l2": 0.5, "g": 9.81}
    p = dp.positions_at(params, [0.3, -1.2])
    assert p.shape == (2, 2)
    assert np.allclose(p[0], [1.5 * np.sin(0.3), 1.5 * np.cos(0.3)])
    assert np.allclose(p[1] - p[0], [0.5 * np.sin(-1.2), 0.5 * np.cos(-1.2)])
    batch = dp.positions_at(params, [[0.3, -1.2], [0.0, 0.0]])
    assert batch.shape == (2, 2, 2) and np.allclose(batch[0], p)
    assert np.allclose(batch[1], [[0, 1.5], [0, 2.0]])


def test_system_knows_its_parameters_and_dof():
    s = simple_pendulum()
    assert s.dof == 1
    assert [str(p) for p in s.parameters] == ["g", "l", "m"]


def test_bad_systems_are_refused_with_a_reason():
    (q,) = coordinates("q")
    (w,) = coordinates("w")
    m = sp.Symbol("m", positive=True)
    with pytest.raises(PositionError, match="w\\(t\\)"):
        System([Particle(m, sp.Matrix([q, w]))], [q])
    with pytest.raises(PositionError, match="2 or 3"):
        Particle(m, sp.Matrix([q]))
    with pytest.raises(LagrangeTypeError, match="string"):
        Particle("m", sp.Matrix([q, 0]))
    with pytest.raises(MassError, match="positive"):
        Particle(-1, sp.Matrix([q, 0]))
    with pytest.raises(PositionError, match="same number of components"):
        System([Particle(m, sp.Matrix([q, 0])), Particle(m, sp.Matrix([q, 0, 0]))], [q])
    with pytest.raises(PositionError, match="one force vector per particle"):
        System([Particle(m, sp.Matrix([q, 0]))], [q], forces=[sp.Matrix([1, 0]), 0])
    with pytest.raises(CoordinateError):
        System([Particle(m, sp.Matrix([q, 0]))], [sp.Symbol("q")])


def test_bad_parameters_are_named():
    s = simple_pendulum()
    with pytest.raises(ParameterError, match="parameter g has no numeric value"):
        s.positions_at({"m": 1, "l": 1}, [0.1])
    with pytest.raises(ParameterError, match="unknown parameter"):
        s.positions_at({"m": 1, "l": 1, "g": 1, "k": 2}, [0.1])
    with pytest.raises(ParameterError, match="not finite"):
        s.positions_at({"m": 1, "l": float("nan"), "g": 1}, [0.1])
    with pytest.raises(StateError, match="1 coordinate value"):
        s.positions_at({"m": 1, "l": 1, "g": 1}, [0.1, 0.2])


# --- two routes through the library agree (consistency, not an independent oracle) ------------
# The oracles are in test_oracles_mechanics.py and test_oracles_closed_form.py; these two only
# check that the generic operator on L and the Christoffel-symbol route of System, and the
# two ways of solving for q̈, give the same equations.


def test_lagrange_equations_of_the_lagrangian_equal_the_systems_equations():
    # The generic operator on L and the Christoffel-symbol route of System agree exactly.
    for system in (double_pendulum(), pendulum_on_cart(), n_link_pendulum(3)):
        generic = lagrange_equations(system.lagrangian, system.coordinates)
        for ours, theirs in zip(system.equations, generic, strict=True):
            assert sp.simplify(sp.expand_trig(sp.expand(ours - theirs))) == 0


def test_solve_accelerations_on_the_generic_equations():
    system = pendulum_on_cart()
    acc = solve_accelerations(
        lagrange_equations(system.lagrangian, system.coordinates), system.coordinates
    )
    for key, value in system.accelerations.items():
        assert sp.simplify(acc[key] - value) == 0
