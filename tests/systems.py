"""Systems the tests build themselves, from particle positions, with the public API only.

They are the cases the catalogue lacks and a wrong answer could hide in: a frame that turns
(the gyroscopic term of E_c needs two coordinates and a rheonomic relation that is not a
translation), a double pendulum whose support is driven, and a central force with a push.
Each mirrors an oracle of :mod:`oracles` symbol for symbol, so that the two can be compared.
"""

from __future__ import annotations

import sympy as sp

from lagrange_lib import Particle, System, coordinates, t


def turning_angle(uniform: bool = False):
    """θ(t) = Ω t + A sin νt, the angle of the turning plane (θ = Ω t if ``uniform``)."""
    W, A, nu = sp.symbols("Omega A nu", positive=True)
    return W * t if uniform else W * t + A * sp.sin(nu * t)


def particle_in_turning_plane(uniform: bool = False) -> System:
    """The particle of ``oracles.mechanics_particle_in_turning_plane``: r = R(θ(t)) (x, y).

    ``uniform``: the plane turns at the constant rate Ω (then L does not depend on t).
    """
    x, y = coordinates("x y")
    m, kx, ky = sp.symbols("m k_x k_y", positive=True)
    theta = turning_angle(uniform)
    turn = sp.Matrix([[sp.cos(theta), -sp.sin(theta)], [sp.sin(theta), sp.cos(theta)]])
    r = turn * sp.Matrix([x, y])
    return System([Particle(m, r)], (x, y), potential=(kx * x**2 + ky * y**2) / 2)


def support_path():
    """S(t) = (a cos νt, b sin νt): the driven support of the double pendulum (y down)."""
    a, b, nu = sp.symbols("a b nu", positive=True)
    return sp.Matrix([a * sp.cos(nu * t), b * sp.sin(nu * t)])


def double_pendulum_on_driven_support() -> System:
    """The pendulum of ``oracles.mechanics_double_pendulum_on_driven_support``."""
    phi1, phi2 = coordinates("phi1 phi2")
    m1, m2, l1, l2, g = sp.symbols("m1 m2 l1 l2 g", positive=True)
    r1 = support_path() + l1 * sp.Matrix([sp.sin(phi1), sp.cos(phi1)])
    r2 = r1 + l2 * sp.Matrix([sp.sin(phi2), sp.cos(phi2)])
    U = -g * (m1 * r1[1] + m2 * r2[1])
    return System([Particle(m1, r1), Particle(m2, r2)], (phi1, phi2), potential=U)


def double_pendulum() -> System:
    """The double pendulum on a fixed pivot, y down: x1 = l1 sin φ1, y1 = l1 cos φ1, …"""
    phi1, phi2 = coordinates("phi1 phi2")
    m1, m2, l1, l2, g = sp.symbols("m1 m2 l1 l2 g", positive=True)
    r1 = l1 * sp.Matrix([sp.sin(phi1), sp.cos(phi1)])
    r2 = r1 + l2 * sp.Matrix([sp.sin(phi2), sp.cos(phi2)])
    U = -g * (m1 * r1[1] + m2 * r2[1])
    return System([Particle(m1, r1), Particle(m2, r2)], (phi1, phi2), potential=U)


def pushed_central_force(push: str | None) -> System:
    """A particle in polar coordinates, U = −k/r, pushed by F0 along e_φ, along e_r, or not.

    ``push``: ``"tangential"`` (Φ_φ = F0 r: a torque, so p_φ changes although φ is cyclic),
    ``"radial"`` (Φ_r = F0, Φ_φ = 0: p_φ is still conserved, h is not), or ``None``.
    """
    r, phi = coordinates("r phi")
    m, k, F0 = sp.symbols("m k F0", positive=True)
    position = sp.Matrix([r * sp.cos(phi), r * sp.sin(phi)])
    directions = {
        "tangential": sp.Matrix([-sp.sin(phi), sp.cos(phi)]),
        "radial": sp.Matrix([sp.cos(phi), sp.sin(phi)]),
    }
    forces = None if push is None else [F0 * directions[push]]
    return System([Particle(m, position)], (r, phi), potential=-k / r, forces=forces)
