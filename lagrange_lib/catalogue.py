"""The systems the book uses, each built from its transformation relations.

Every function returns a fresh :class:`~lagrange_lib.System`; the symbols it uses
are real and positive, so that sympy simplifies √(l²) to l. In the plane systems the
y axis points *down*, as in the source's pendulums (x = l sin φ, y = l cos φ), so
the potential of gravity is U = −Σ m g y.
"""

from __future__ import annotations

import sympy as sp

from .coordinates import coordinates
from .system import Particle, System

__all__ = ["simple_pendulum", "double_pendulum"]


def _positive(names: str):
    return sp.symbols(names, positive=True)


def simple_pendulum() -> System:
    """Mass m on a massless rod of length l from a fixed pivot; angle φ from the downward vertical.

    Transformation relations (§2-1): x = l sin φ, y = l cos φ (y downward).
    """
    m, l, g = _positive("m l g")
    (phi,) = coordinates("phi")
    r = sp.Matrix([l * sp.sin(phi), l * sp.cos(phi)])
    return System([Particle(m, r)], (phi,), potential=-m * g * r[1])


def double_pendulum() -> System:
    """Masses m1, m2 on rods l1, l2; angles φ1, φ2 each from the downward vertical  (§2-1).

    x1 = l1 sin φ1, y1 = l1 cos φ1, x2 = x1 + l2 sin φ2, y2 = y1 + l2 cos φ2.
    """
    m1, m2, l1, l2, g = _positive("m1 m2 l1 l2 g")
    phi1, phi2 = coordinates("phi1 phi2")
    r1 = sp.Matrix([l1 * sp.sin(phi1), l1 * sp.cos(phi1)])
    r2 = r1 + sp.Matrix([l2 * sp.sin(phi2), l2 * sp.cos(phi2)])
    potential = -g * (m1 * r1[1] + m2 * r2[1])
    return System([Particle(m1, r1), Particle(m2, r2)], (phi1, phi2), potential=potential)
