"""Independent oracles for the library tests: sympy.physics.mechanics and numeric helpers.

Nothing here imports lagrange_lib's derivation code; systems are rebuilt from scratch
with sympy.physics.mechanics, so that agreement means something.
"""

from __future__ import annotations

import numpy as np
import sympy as sp
from sympy.physics.mechanics import (
    LagrangesMethod,
    Lagrangian,
    Point,
    ReferenceFrame,
    dynamicsymbols,
)
from sympy.physics.mechanics import Particle as MechanicsParticle

from lagrange_lib import t


def numeric_accelerations(M, F, coords, values: dict, q, qdot, at_time=0.0) -> np.ndarray:
    """Solve M q̈ = F numerically at one state and time; coords are functions of a time symbol."""
    subs = dict(values)
    time = coords[0].args[0]
    for c, v in zip(coords, qdot, strict=True):
        subs[c.diff(time)] = v
    # Derivatives first, then the coordinates themselves, then the time.
    Mn = sp.Matrix(M).subs(subs)
    Fn = sp.Matrix(F).subs(subs)
    back = {c: a for c, a in zip(coords, q, strict=True)}
    Mn = np.array(Mn.subs(back).subs(time, at_time).evalf(), dtype=float)
    Fn = np.array(Fn.subs(back).subs(time, at_time).evalf(), dtype=float).ravel()
    return np.linalg.solve(Mn, Fn)


def by_name(values: dict, symbols) -> dict:
    """Numeric values keyed by name, re-keyed onto the given symbols."""
    return {s: values[str(s)] for s in symbols if str(s) in values}


def mechanics_n_link(n: int):
    """The n-link pendulum with LagrangesMethod: (M, F, q) with y pointing down."""
    lm, q = mechanics_n_link_method(n)
    return lm.mass_matrix, lm.forcing, q


def mechanics_n_link_method(n: int):
    """The n-link pendulum's LagrangesMethod (equations formed) and its coordinates, y down."""
    q = dynamicsymbols(f"q1:{n + 1}")
    m = sp.symbols(f"m1:{n + 1}", positive=True)
    l = sp.symbols(f"l1:{n + 1}", positive=True)
    g = sp.Symbol("g", positive=True)
    N = ReferenceFrame("N")
    O = Point("O")
    O.set_vel(N, 0)
    prev, parts = O, []
    for i in range(n):
        P = prev.locatenew(f"P{i}", l[i] * sp.sin(q[i]) * N.x + l[i] * sp.cos(q[i]) * N.y)
        P.set_vel(N, P.pos_from(O).dt(N))
        particle = MechanicsParticle(f"p{i}", P, m[i])
        particle.potential_energy = -m[i] * g * P.pos_from(O).dot(N.y)
        parts.append(particle)
        prev = P
    lm = LagrangesMethod(Lagrangian(N, *parts), q)
    lm.form_lagranges_equations()
    return lm, q


def mechanics_pendulum_on_cart():
    """Cart (M) on a line at x, pendulum (m, l) hanging from it, y up."""
    x, th = dynamicsymbols("x theta")
    M, m, l, g = sp.symbols("M m l g", positive=True)
    N = ReferenceFrame("N")
    O = Point("O")
    O.set_vel(N, 0)
    C = O.locatenew("C", x * N.x)
    C.set_vel(N, C.pos_from(O).dt(N))
    B = C.locatenew("B", l * sp.sin(th) * N.x - l * sp.cos(th) * N.y)
    B.set_vel(N, B.pos_from(O).dt(N))
    cart = MechanicsParticle("cart", C, M)
    bob = MechanicsParticle("bob", B, m)
    bob.potential_energy = m * g * B.pos_from(O).dot(N.y)
    lm = LagrangesMethod(Lagrangian(N, cart, bob), [x, th])
    lm.form_lagranges_equations()
    return lm.mass_matrix, lm.forcing, [x, th]


def mechanics_particle_in_turning_plane():
    """A particle in a plane that turns about its normal by θ(t) = Ω t + A sin νt.

    The coordinates (x, y) are measured along axes B that turn with the plane; two springs
    along those axes hold the particle, U = ½ (k_x x² + k_y y²). The plane's angular
    velocity θ̇ and acceleration θ̈ both change in time, so the Coriolis, centrifugal and
    Euler forces all act on the particle seen from B.
    """
    x, y = dynamicsymbols("x y")
    m, kx, ky, W, A, nu = sp.symbols("m k_x k_y Omega A nu", positive=True)
    time = dynamicsymbols._t
    N = ReferenceFrame("N")
    B = N.orientnew("B", "Axis", [W * time + A * sp.sin(nu * time), N.z])
    O = Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", x * B.x + y * B.y)
    P.set_vel(N, P.pos_from(O).dt(N))
    particle = MechanicsParticle("p", P, m)
    particle.potential_energy = (kx * x**2 + ky * y**2) / 2
    lm = LagrangesMethod(Lagrangian(N, particle), [x, y])
    lm.form_lagranges_equations()
    return lm.mass_matrix, lm.forcing, [x, y]


def mechanics_double_pendulum_on_driven_support():
    """A double pendulum (y down) hung from a support driven round S(t) = (a cos νt, b sin νt)."""
    q = dynamicsymbols("phi1 phi2")
    m = sp.symbols("m1 m2", positive=True)
    l = sp.symbols("l1 l2", positive=True)
    g, a, b, nu = sp.symbols("g a b nu", positive=True)
    time = dynamicsymbols._t
    N = ReferenceFrame("N")
    O = Point("O")
    O.set_vel(N, 0)
    S = O.locatenew("S", a * sp.cos(nu * time) * N.x + b * sp.sin(nu * time) * N.y)
    S.set_vel(N, S.pos_from(O).dt(N))
    prev, parts = S, []
    for i in range(2):
        P = prev.locatenew(f"P{i}", l[i] * sp.sin(q[i]) * N.x + l[i] * sp.cos(q[i]) * N.y)
        P.set_vel(N, P.pos_from(O).dt(N))
        particle = MechanicsParticle(f"p{i}", P, m[i])
        particle.potential_energy = -m[i] * g * P.pos_from(O).dot(N.y)
        parts.append(particle)
        prev = P
    lm = LagrangesMethod(Lagrangian(N, *parts), q)
    lm.form_lagranges_equations()
    return lm.mass_matrix, lm.forcing, q


def random_state(rng, n, spread=np.pi):
    return rng.uniform(-spread, spread, n), rng.uniform(-2, 2, n)


__all__ = [
    "numeric_accelerations",
    "by_name",
    "mechanics_n_link",
    "mechanics_pendulum_on_cart",
    "mechanics_particle_in_turning_plane",
    "mechanics_double_pendulum_on_driven_support",
    "random_state",
    "t",
]
