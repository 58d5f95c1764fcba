"""Sketch primitives are plain data: flattened once, drawn by any pen, refused when malformed."""

from __future__ import annotations

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy as sp

from lagrange_lib import (
    LagrangeError,
    LagrangeTypeError,
    Particle,
    PositionError,
    Pulley,
    Rod,
    Spring,
    Support,
    System,
    Track,
    View,
    coordinates,
    t,
)
from lagrange_lib import catalogue as cat
from lagrange_lib.plotting import draw_configuration
from lagrange_lib.sketch import chain, layout, spring_path

mpl.use("Agg")


class RecordingPen:
    """A pen that records what a primitive draws, to test the primitives without matplotlib."""

    def __init__(self):
        self.calls = []

    def line(self, style, points):
        self.calls.append(("line", style, np.asarray(points)))

    def circle(self, style, centre, radius):
        self.calls.append(("circle", style, np.asarray(centre), radius))

    def marker(self, style, point):
        self.calls.append(("marker", style, np.asarray(point)))


def test_each_primitive_draws_itself_on_any_pen():
    pen = RecordingPen()
    a, b = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    Rod(0, 1).draw(pen, [a, b], [])
    Spring(0, 1, coils=5).draw(pen, [a, b], [])
    Support(0).draw(pen, [a], [])
    Pulley(0, 1).draw(pen, [b], [0.5])
    kinds = [(c[0], c[1]) for c in pen.calls]
    assert kinds == [
        ("line", "rod"),
        ("line", "spring"),
        ("marker", "support"),
        ("circle", "pulley"),
    ]
    spring = pen.calls[1][2]
    assert np.allclose(spring[0], a) and np.allclose(spring[-1], b)
    assert len(spring) == 2 * 5 + 3 and np.max(np.abs(spring[:, 1])) > 0  # a zig-zag
    assert pen.calls[3][3] == 0.5


def test_spring_path_runs_from_end_to_end():
    path = spring_path([0, 0], [0, -2], coils=8)
    assert np.allclose(path[0], [0, 0]) and np.allclose(path[-1], [0, -2])
    assert len(path) == 19
    assert np.allclose(spring_path([1, 1], [1, 1]), [[1, 1], [1, 1]])  # zero length


def test_layout_flattens_points_once_and_keeps_particles_first():
    s = cat.atwood_machine()
    flat = layout(s.sketch, s.view, len(s.particles), s.dimension)
    assert flat.particles == (0, 1, 2, 3)
    assert len(set(map(tuple, map(tuple, flat.moving)))) == len(flat.moving)  # no duplicates
    for _, points, sizes in flat.items:
        assert all(0 <= p < len(s.particles) + len(flat.moving) for p in points)
        assert all(0 <= k < len(flat.sizes) for k in sizes)
    data = [primitive.to_data(points, sizes) for primitive, points, sizes in flat.items]
    assert {d["kind"] for d in data} == {"support", "rod", "pulley", "rope"}
    assert all("sizes" in d for d in data if d["kind"] == "pulley")


def test_the_view_can_draw_particles_elsewhere():
    hoop = cat.bead_on_rotating_hoop()
    flat = layout(hoop.sketch, hoop.view, 1, 3)
    assert flat.particles[0] >= 1  # drawn at a point of its own, the turning plane
    layout_, points, radii = hoop.drawing({"m": 1, "R": 2, "g": 9.81, "omega": 3})
    q = np.array([[0.4]])
    drawn = points(q, np.array([1.0]))[0, flat.particles[0]]
    assert np.allclose(drawn, [2 * np.sin(0.4), 0, -2 * np.cos(0.4)])
    assert radii.tolist() == [2.0]


def test_a_three_dimensional_system_without_a_sketch_draws_its_particles():
    cone = cat.particle_on_cone()
    ax = draw_configuration(cone, {"m": 1, "g": 9.81, "alpha": 0.5}, [1.0, 0.3])
    (x, z) = ax.collections[0].get_offsets()[0]
    assert np.isclose(x, np.cos(0.3)) and np.isclose(z, 1.0 / np.tan(0.5))
    plt.close("all")


def test_malformed_sketches_are_refused_when_the_system_is_built():
    (x,) = coordinates("x")
    m, a = sp.symbols("m a", positive=True)
    particle = Particle(m, sp.Matrix([x, 0]))
    with pytest.raises(LagrangeTypeError, match="not a sketch primitive"):
        System([particle], [x], sketch=[("rod", (0, 0), 0)])
    with pytest.raises(LagrangeError, match="names particle 3"):
        System([particle], [x], sketch=[Rod((0, 0), 3)])
    with pytest.raises(LagrangeError, match="3 components"):
        System([particle], [x], sketch=[Support((0, 0, 1))])
    with pytest.raises(PositionError, match="neither a coordinate nor a parameter"):
        System([particle], [x], sketch=[Track((-a, 0), (a, 0))])
    with pytest.raises(LagrangeTypeError, match="View"):
        System([particle], [x], view={"axes": (0, 1)})
    moving = sp.Matrix([sp.cos(t), 0])  # a point moving with t is allowed
    assert System([particle], [x], sketch=[Rod(moving, 0)]).sketch[0].a == moving


def test_the_default_plane_sketch_is_a_chain_from_the_origin():
    assert chain(2) == [Support((0, 0)), Rod((0, 0), 0), Rod(0, 1)]
    assert cat.double_pendulum().sketch == tuple(chain(2))
    assert View().axes_for(2) == (0, 1) and View().axes_for(3) == (0, 2)
