"""The systems the book uses, each built from its transformation relations.

Every function returns a fresh :class:`~lagrange_lib.system.System`. Parameters are real,
positive symbols (so that sympy knows √(l²) = l), named as in the text. In the plane
pendulums the y axis points *down*, as in the source (x = l sin φ, y = l cos φ), so
gravity's potential is U = −Σ m g y; elsewhere z (or y) points up and U = Σ m g z.
Each system also carries a sketch for the figures (see :mod:`lagrange_lib.sketch`).
"""

from __future__ import annotations

import sympy as sp

from .coordinates import coordinates, polar, spherical, t
from .errors import CoordinateError, LagrangeTypeError
from .sketch import Circle, Pulley, Rod, Rope, Spring, Support, Track, View, chain
from .system import Particle, System

__all__ = [
    "simple_pendulum",
    "double_pendulum",
    "n_link_pendulum",
    "damped_pendulum",
    "driven_support_pendulum",
    "pendulum_on_cart",
    "spherical_pendulum",
    "bead_on_rotating_hoop",
    "particle_in_gravity",
    "particle_in_spherical_coordinates",
    "central_force",
    "vertical_spring",
    "two_body",
    "atwood_machine",
    "particle_on_cone",
]

_Y_DOWN = View(axes=(0, 1), y_down=True)
_XZ = View(axes=(0, 2))


def _positive(names: str):
    return sp.symbols(names, positive=True)


def simple_pendulum() -> System:
    """Mass m on a massless rod of length l; angle φ from the downward vertical  (§2-1).

    x = l sin φ, y = l cos φ (y downward); U = −m g y.
    """
    m, l, g = _positive("m l g")
    (phi,) = coordinates("phi")
    r = sp.Matrix([l * sp.sin(phi), l * sp.cos(phi)])
    return System([Particle(m, r)], (phi,), potential=-m * g * r[1], sketch=chain(1), view=_Y_DOWN)


def double_pendulum() -> System:
    """Masses m1, m2 on rods l1, l2; angles φ1, φ2 each from the downward vertical  (§2-1).

    x1 = l1 sin φ1, y1 = l1 cos φ1, x2 = x1 + l2 sin φ2, y2 = y1 + l2 cos φ2.
    """
    return n_link_pendulum(2, names="phi")


def n_link_pendulum(n: int, names: str = "phi") -> System:
    """A chain of n masses m1…mn on rods l1…ln, angles phi1…phin from the downward vertical."""
    if not isinstance(n, int) or isinstance(n, bool):
        raise LagrangeTypeError(f"n_link_pendulum needs a whole number of links, got {n!r}.")
    if n < 1:
        raise CoordinateError(
            f"n_link_pendulum needs at least one link (one angle per link), got {n}."
        )
    masses = sp.symbols(f"m1:{n + 1}", positive=True)
    lengths = sp.symbols(f"l1:{n + 1}", positive=True)
    g = sp.Symbol("g", positive=True)
    angles = coordinates(" ".join(f"{names}{i}" for i in range(1, n + 1)))
    particles, r, potential = [], sp.zeros(2, 1), 0
    for m, l, a in zip(masses, lengths, angles, strict=True):
        r = r + sp.Matrix([l * sp.sin(a), l * sp.cos(a)])
        particles.append(Particle(m, r))
        potential -= m * g * r[1]
    return System(particles, angles, potential=potential, sketch=chain(n), view=_Y_DOWN)


def damped_pendulum() -> System:
    """The simple pendulum with a drag force −b v on the mass: Φ_φ = −b l² φ̇  (§2-2)."""
    m, l, g, b = _positive("m l g b")
    (phi,) = coordinates("phi")
    r = sp.Matrix([l * sp.sin(phi), l * sp.cos(phi)])
    drag = -b * r.diff(t)
    return System(
        [Particle(m, r)],
        (phi,),
        potential=-m * g * r[1],
        forces=[drag],
        sketch=chain(1),
        view=_Y_DOWN,
    )


def driven_support_pendulum() -> System:
    """A pendulum whose pivot is moved horizontally, x_P = a cos ωt (rheonomic)  (§2-7)."""
    m, l, g, a, w = _positive("m l g a omega")
    (phi,) = coordinates("phi")
    pivot = sp.Matrix([a * sp.cos(w * t), 0])
    r = pivot + sp.Matrix([l * sp.sin(phi), l * sp.cos(phi)])
    sketch = [Track((-a, 0), (a, 0)), Support(pivot), Rod(pivot, 0)]
    return System([Particle(m, r)], (phi,), potential=-m * g * r[1], sketch=sketch, view=_Y_DOWN)


def pendulum_on_cart() -> System:
    """A cart of mass M sliding on a horizontal line at x, with a pendulum (m, l) hung from it.

    Cart at (x, 0); bob at (x + l sin θ, −l cos θ) with y up; U = m g y_bob.
    """
    M, m, l, g = _positive("M m l g")
    x, theta = coordinates("x theta")
    cart = sp.Matrix([x, 0])
    bob = sp.Matrix([x + l * sp.sin(theta), -l * sp.cos(theta)])
    sketch = [Track((-2 * l, 0), (2 * l, 0)), Rod(0, 1)]
    return System(
        [Particle(M, cart), Particle(m, bob)], (x, theta), potential=m * g * bob[1], sketch=sketch
    )


def spherical_pendulum() -> System:
    """Mass m on a rod of length l free to swing in 3D; θ from the downward vertical, φ azimuth.

    r = (l sin θ cos φ, l sin θ sin φ, −l cos θ), z up, U = m g z. φ is cyclic.
    """
    m, l, g = _positive("m l g")
    theta, phi = coordinates("theta phi")
    r = sp.Matrix(
        [l * sp.sin(theta) * sp.cos(phi), l * sp.sin(theta) * sp.sin(phi), -l * sp.cos(theta)]
    )
    sketch = [Support((0, 0, 0)), Rod((0, 0, 0), 0)]
    return System([Particle(m, r)], (theta, phi), potential=m * g * r[2], sketch=sketch, view=_XZ)


def bead_on_rotating_hoop() -> System:
    """A bead sliding on a hoop of radius R turned about its vertical diameter at rate ω.

    θ from the bottom of the hoop: r = (R sin θ cos ωt, R sin θ sin ωt, −R cos θ).
    The constraint is rheonomic; the energy function h is conserved, E_c + U is not.
    The figure shows the hoop in its own turning plane (ρ = R sin θ, z).
    """
    m, R, g, w = _positive("m R g omega")
    (theta,) = coordinates("theta")
    r = sp.Matrix(
        [
            R * sp.sin(theta) * sp.cos(w * t),
            R * sp.sin(theta) * sp.sin(w * t),
            -R * sp.cos(theta),
        ]
    )
    # Drawn in the turning plane: the bead at (R sin θ, −R cos θ) on a circle of radius R.
    in_plane = sp.Matrix([R * sp.sin(theta), 0, -R * sp.cos(theta)])
    sketch = [
        Circle((0, 0, 0), R),
        Track((0, 0, -1.3 * R), (0, 0, 1.3 * R)),
        Rod((0, 0, 0), in_plane),
    ]
    view = View(axes=(0, 2), positions=(in_plane,))
    return System([Particle(m, r)], (theta,), potential=m * g * r[2], sketch=sketch, view=view)


def particle_in_gravity() -> System:
    """A free particle of mass m in a uniform field, U = m g z (Application 1)."""
    m, g = _positive("m g")
    x, y, z = coordinates("x y z")
    return System(
        [Particle(m, sp.Matrix([x, y, z]))], (x, y, z), potential=m * g * z, sketch=[], view=_XZ
    )


def particle_in_spherical_coordinates(potential=None) -> System:
    """A particle in spherical coordinates (r, θ, φ) with a potential U(r, θ, φ)  (§2-7)."""
    (m,) = _positive("m,")
    r, theta, phi = coordinates("r theta phi")
    U = sp.Function("U")(r, theta, phi) if potential is None else potential
    return System([Particle(m, spherical(r, theta, phi))], (r, theta, phi), potential=U)


def central_force(potential=None) -> System:
    """A particle in the plane in polar coordinates (r, φ) with a central potential U(r)."""
    (m,) = _positive("m,")
    r, phi = coordinates("r phi")
    U = sp.Function("U")(r) if potential is None else potential
    return System([Particle(m, polar(r, phi))], (r, phi), potential=U, sketch=[Support((0, 0))])


def vertical_spring() -> System:
    """Mass m on a vertical spring (stiffness k, natural length l0) hung from z = 0 (Application 2).

    z is the height of the mass (z < 0 below the support). The potential holds both
    gravity and the spring: U = m g z + ½ k (−z − l0)².
    """
    m, g, k, l0 = _positive("m g k l0")
    (z,) = coordinates("z")
    U = m * g * z + k * (-z - l0) ** 2 / 2
    sketch = [
        Track((-0.3 * l0, 0, 0), (0.3 * l0, 0, 0)),
        Support((0, 0, 0)),
        Spring((0, 0, 0), 0),
    ]
    return System([Particle(m, sp.Matrix([0, 0, z]))], (z,), potential=U, sketch=sketch, view=_XZ)


def two_body(potential=None) -> System:
    """Two masses m1, m2 in the plane: centre of mass (X, Y), relative polar coordinates (r, φ).

    r1 = R + m2/(m1 + m2) r, r2 = R − m1/(m1 + m2) r with r = r1 − r2 (Application 3);
    U depends on the distance r between the bodies only.
    """
    m1, m2 = _positive("m1 m2")
    X, Y, r, phi = coordinates("X Y r phi")
    R = sp.Matrix([X, Y])
    rel = polar(r, phi)
    M = m1 + m2
    U = sp.Function("U")(r) if potential is None else potential
    sketch = [Rope(0, 1), Support(R)]
    return System(
        [Particle(m1, R + m2 / M * rel), Particle(m2, R - m1 / M * rel)],
        (X, Y, r, phi),
        potential=U,
        sketch=sketch,
    )


def atwood_machine(pulley_mass: bool = True) -> System:
    """The generalized Atwood machine, with y measured *downward* from the fixed pulley A.

    Rope 1 over A carries m1 (depth y1) and the movable pulley B (depth y_B = c1 − y1);
    rope 2 over B carries m2 (y2) and m3 (y3 = c2 + 2 y_B − y2). The pulley B is a point
    mass M (its rotation neglected) unless ``pulley_mass`` is False. U = −g Σ m y.
    """
    m1, m2, m3, g, c1, c2 = _positive("m1 m2 m3 g c1 c2")
    y1, y2 = coordinates("y1 y2")
    yB = c1 - y1
    y3 = c2 + 2 * yB - y2
    # Horizontal places are fixed (A of radius 1 at x = 0, B of radius 1/2 at x = 1);
    # only depths move.
    bodies = [(m1, -1, y1), (m2, sp.Rational(1, 2), y2), (m3, sp.Rational(3, 2), y3)]
    pulley_B = sp.Matrix([1, yB])
    if pulley_mass:
        (M,) = _positive("M,")
        bodies.append((M, 1, yB))
    particles = [Particle(m, sp.Matrix([x, y])) for m, x, y in bodies]
    potential = -g * sp.Add(*[m * y for m, _, y in bodies])
    half = sp.Rational(1, 2)
    sketch = [
        Support((0, -1)),
        Rod((0, -1), (0, 0)),
        Pulley((0, 0), 1),
        Pulley(pulley_B, half),
        Rope((-1, 0), 0),
        Rope((1, 0), pulley_B),
        Rope(pulley_B + sp.Matrix([-half, 0]), 1),
        Rope(pulley_B + sp.Matrix([half, 0]), 2),
    ]
    # The pulley's own mass is drawn as the pulley, not as a dot.
    view = View(axes=(0, 1), y_down=True, hide=(3,) if pulley_mass else ())
    return System(particles, (y1, y2), potential=potential, sketch=sketch, view=view)


def particle_on_cone() -> System:
    """A particle on the inside of a cone z = ρ cot α (vertex down), in (ρ, φ); U = m g z."""
    m, g, alpha = _positive("m g alpha")
    rho, phi = coordinates("rho phi")
    z = rho / sp.tan(alpha)
    r = sp.Matrix([rho * sp.cos(phi), rho * sp.sin(phi), z])
    return System([Particle(m, r)], (rho, phi), potential=m * g * z, view=_XZ)
