"""Figures, animations within their byte budget, and the widget explorer's update path."""

from __future__ import annotations

import re

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy as sp

from lagrange_lib import LagrangeError, ParameterError, StateError, t
from lagrange_lib import catalogue as cat
from lagrange_lib.plotting import (
    AnimationTooLarge,
    animate,
    animation_html,
    draw_configuration,
    plot_energy,
    plot_phase_portrait,
    plot_time_series,
)
from lagrange_lib.widgets import explore

mpl.use("Agg")
DOUBLE = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 0.8, "g": 9.81}


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_configuration_drawing_puts_the_masses_where_the_relations_do():
    s = cat.double_pendulum()
    ax = draw_configuration(s, DOUBLE, [0.5, 1.2])
    masses = ax.collections[0].get_offsets()
    assert np.allclose(masses, s.positions_at(DOUBLE, [0.5, 1.2]))
    rods = [line for line in ax.lines if len(line.get_xdata()) == 2]
    assert len(rods) == 2
    assert ax.yaxis_inverted()  # y points down, as in the text


def sketch_point(system, values, ref, q, time=0.0):
    """Where a sketch's point is, worked out here: a particle, a fixed point or r(q, t)."""
    if isinstance(ref, int):
        return system.positions_at(values, q, time)[ref]
    subs = {p: values[str(p)] for p in system.parameters}
    subs |= dict(zip(system.coordinates, q, strict=True)) | {t: time}
    point = np.zeros(system.dimension)
    components = list(ref)
    point[: len(components)] = [float(sp.sympify(c).subs(subs)) for c in components]
    return point


@pytest.mark.parametrize(
    ("make", "params", "q"),
    [
        (cat.vertical_spring, {"m": 1, "g": 9.81, "k": 10, "l0": 1}, [-1.4]),
        (
            cat.atwood_machine,
            {"m1": 3, "m2": 1, "m3": 1.5, "M": 0.5, "g": 9.81, "c1": 3, "c2": 3},
            [1.2, 2.5],
        ),
        (cat.bead_on_rotating_hoop, {"m": 1, "R": 1, "g": 9.81, "omega": 4}, [0.8]),
        (cat.driven_support_pendulum, {"m": 1, "l": 1, "g": 9.81, "a": 0.3, "omega": 2}, [0.4]),
        (cat.pendulum_on_cart, {"M": 2, "m": 1, "l": 1, "g": 9.81}, [0.3, 0.6]),
        (cat.spherical_pendulum, {"m": 1, "l": 1, "g": 9.81}, [0.6, 0.3]),
    ],
)
def test_every_sketch_draws(make, params, q):
    # Every primitive is drawn where the system's own relations put it, worked out here from
    # the sketch: rods, ropes and tracks end at their two points, a spring's coil starts and
    # ends at them, a support sits at its point, a wheel is centred on its point with its
    # radius, and each mass is at its position (the view's axes of it).
    s = make()
    ax = draw_configuration(s, params, q)
    axes = list(s.view.axes_for(s.dimension))
    drawn = s.view.positions
    if drawn is None:
        masses = s.positions_at(params, q)[:, axes]
    else:
        masses = np.array([sketch_point(s, params, r, q)[axes] for r in drawn])
    assert np.allclose(ax.collections[0].get_offsets(), masses)
    lines, patches = iter(ax.lines), iter(ax.patches)
    for item in s.sketch:
        kind, refs = item.kind, [*item.points(), *item.sizes()]
        if kind in ("pulley", "circle"):
            patch = next(patches)
            centre = sketch_point(s, params, refs[0], q)[axes]
            assert np.allclose(patch.center, centre)
            radius = sp.sympify(refs[1]).subs({p: params[str(p)] for p in s.parameters})
            assert patch.radius == pytest.approx(float(radius))
            continue
        line = next(lines)
        ends = np.array(
            [sketch_point(s, params, r, q)[axes] for r in refs[: 1 if kind == "support" else 2]]
        )
        data = np.column_stack([line.get_xdata(), line.get_ydata()])
        if kind == "spring":
            assert len(data) > 10 and np.allclose(data[[0, -1]], ends)
        else:
            assert np.allclose(data, ends), kind
    assert next(lines, None) is None and next(patches, None) is None  # nothing else drawn


def test_time_series_phase_and_energy_plots_show_the_trajectory():
    s = cat.double_pendulum()
    run = s.simulate(DOUBLE, [1.0, 0.5, 0, 0], (0, 3), t_eval=np.linspace(0, 3, 61))
    ax = plot_time_series(run)
    assert np.allclose(ax.lines[1].get_ydata(), run.q[1])
    ax = plot_phase_portrait(run, 0)
    assert np.allclose(ax.lines[0].get_xdata(), run.q[0])
    assert np.allclose(ax.lines[0].get_ydata(), run.qdot[0])
    ax = plot_energy(run)
    assert np.max(np.abs(ax.lines[0].get_ydata())) == pytest.approx(run.energy_drift, rel=1e-9)


def test_animation_plays_frames_within_its_budget():
    s = cat.double_pendulum()
    run = s.simulate(DOUBLE, [np.pi / 2, np.pi / 2, 0, 0], (0, 4))
    anim = animate(run, s, frames=40)
    html = animation_html(anim)
    assert len(re.findall(r"frames\[\d+\] = ", html)) == 40
    assert len(html) < 2_000_000
    assert "font-awesome" not in html and "https://" not in html  # nothing from other hosts


def test_animation_budget_and_embed_limit_are_never_exceeded_silently():
    s = cat.simple_pendulum()
    run = s.simulate({"m": 1, "l": 1, "g": 9.81}, [1.0, 0], (0, 2))
    with pytest.raises(AnimationTooLarge, match="over the budget"):
        animation_html(animate(run, s, frames=30), max_bytes=20_000)
    with mpl.rc_context({"animation.embed_limit": 0.05}), pytest.raises(AnimationTooLarge):
        animation_html(animate(run, s, frames=60))
    with pytest.raises(LagrangeError, match="at least 2 frames"):
        animate(run, s, frames=1)


def test_explorer_moves_the_plot_data_when_a_slider_moves(generate_calls):
    s = cat.double_pendulum()
    calls = generate_calls
    ex = explore(s, DOUBLE, {"phi1": 1.0, "phi2": 0.5}, t_span=(0, 5))
    assert set(ex.sliders) == {*DOUBLE, "phi1", "phi2"}
    before, image = ex.plotted()[0].copy(), ex.image.value
    ex.sliders["phi1"].value = 1.4
    after = ex.plotted()[0]
    assert after[0] == pytest.approx(1.4) and not np.allclose(before, after)
    assert np.array_equal(after, ex.trajectory.q[0])  # the curve is the new motion
    assert ex.image.value != image  # and the figure was rendered again
    assert ex.refreshes == 2
    ex.sliders["l2"].value = 0.5  # a parameter: re-bound, not re-derived
    assert ex.trajectory.model.parameter_values["l2"] == 0.5
    assert len(calls) == 1, "a slider move must not generate code again"


def test_explorer_overlays_and_refresh_callbacks_run_once_per_change():
    s = cat.simple_pendulum()
    ex = explore(s, {"m": 1, "l": 1, "g": 9.81}, {"phi": 0.5}, labels=[r"$\varphi$"], ylabel="rad")
    small = ex.overlay("small angle", ls="--")
    seen = []

    def follow(run):
        seen.append(run)
        small.set_data(run.t, 0.5 * np.cos(np.sqrt(9.81) * run.t))

    ex.on_refresh(follow)
    assert len(seen) == 1 and ex.refreshes == 2  # registering refreshes once
    ex.sliders["phi"].value = 0.3
    assert len(seen) == 2 and ex.refreshes == 3  # one integration per change, callback inside
    assert seen[-1] is ex.trajectory and np.allclose(small.get_xdata(), ex.trajectory.t)
    # An angle gets the range of an angle; a length does not.
    assert (ex.sliders["phi"].min, ex.sliders["phi"].max) == pytest.approx((-np.pi, np.pi))
    assert (ex.sliders["l"].min, ex.sliders["l"].max) == pytest.approx((0.25, 4.0))


def test_explorer_groups_changes_and_checks_its_input():
    s = cat.simple_pendulum()
    (phi,) = s.coordinates
    ex = explore(s, {"m": 1, "l": 1, "g": 9.81}, {"phi": 0.5})
    with ex.hold():
        ex.sliders["phi"].value = 1.0
        ex.sliders["l"].value = 2.0
        ex.sliders["g"].value = 5.0
    assert ex.refreshes == 2  # the first draw and one for the whole block
    assert ex.sliders["phi"].continuous_update is False
    # The same keys as System.initial_state: coordinates, velocities, names.
    ex = explore(s, {"m": 1, "l": 1, "g": 9.81}, {phi: 0.3, phi.diff(t): 0.1})
    assert set(ex.initial_sliders) == {"phi", "phi_dot"}
    assert ex.initial.tolist() == pytest.approx([0.3, 0.1])
    with pytest.raises(ParameterError, match="parameter g"):
        explore(s, {"m": 1, "l": 1}, {"phi": 0.5})
    with pytest.raises(ParameterError, match=r"unknown parameter.*zz"):
        explore(s, {"m": 1, "l": 1, "g": 9.81, "zz": 2}, {"phi": 0.5})
    with pytest.raises(StateError, match="unknown initial value"):
        explore(s, {"m": 1, "l": 1, "g": 9.81}, {"phi": 0.5, "psi": 1})
    with pytest.raises(StateError, match="no initial value"):
        explore(s, {"m": 1, "l": 1, "g": 9.81}, {"phi_dot": 0.5})
    with pytest.raises(LagrangeError, match="outside"):
        explore(s, {"m": 1, "l": 1, "g": (1, 2, 9.81)}, {"phi": 0.5})
    with pytest.raises(LagrangeError, match="one label per coordinate"):
        explore(s, {"m": 1, "l": 1, "g": 9.81}, {"phi": 0.5}, labels=["a", "b"])


def test_angles_are_told_by_periodicity_not_by_name():
    from lagrange_lib.widgets import is_angle

    s = cat.two_body(potential=sp.Symbol("k", positive=True) * cat.two_body().coordinates[2] ** 2)
    X, Y, r, phi = s.coordinates
    assert [is_angle(s, c) for c in s.coordinates] == [False, False, False, True]
    cone = cat.particle_on_cone()
    assert [is_angle(cone, c) for c in cone.coordinates] == [False, True]  # rho is not


def test_animation_player_names_its_controls_and_describes_its_frame():
    s = cat.simple_pendulum()
    run = s.simulate({"m": 1, "l": 1, "g": 9.81}, [1.0, 0], (0, 2))
    said = "Animation of the pendulum swinging <twice> & back."
    html = animation_html(animate(run, s, frames=6, description=said))
    assert 'alt="Animation of the pendulum swinging &lt;twice&gt; &amp; back."' in html
    buttons = re.findall(r"<button[^>]*>(.*?)</button>", html)
    names = re.findall(r'<button[^>]*aria-label="([^"]+)"', html)
    assert len(buttons) == len(names) == 9 and "Play" in names and "Pause" in names
    # each button is an inline SVG icon only: no symbol that needs a font
    assert all(re.fullmatch(r"<svg [^>]*><path d=\"[^\"]+\"/></svg>", b) for b in buttons)
    slider = re.search(r'<input type="range" id="([^"]+)"', html)
    assert slider and f'<label for="{slider.group(1)}">' in html
    assert "flex-wrap: wrap" in html and "width: 100%" in html and "height: auto" in html
    # without a description, the title makes the sentence
    titled = animation_html(animate(run, s, frames=3, title="the $m$ pendulum"))
    alt = re.search(r'<img [^>]*alt="([^"]+)"', titled).group(1)
    assert alt.startswith("Animation of the m pendulum") and "$" not in alt


def _png_text(data: bytes) -> dict:
    import io

    from PIL import Image

    return {k: v for k, v in Image.open(io.BytesIO(data)).info.items() if isinstance(v, str)}


def test_text_metadata_gives_the_smallest_drawn_text_and_the_dpi():
    from lagrange_lib.plotting import DPI_KEY, TEXT_KEY, text_metadata

    fig, ax = plt.subplots(figsize=(3, 2), dpi=90)
    ax.set_title("title", fontsize=14)
    ax.set_xlabel("x", fontsize=11)
    ax.tick_params(labelsize=7.5)
    ax.text(0.5, 0.5, "", fontsize=3)  # empty: not drawn, does not count
    hidden = ax.text(0.2, 0.2, "hidden", fontsize=4)
    hidden.set_visible(False)
    assert text_metadata(fig) == {TEXT_KEY: "7.5", DPI_KEY: "90"}
    assert text_metadata(fig, dpi=150)[DPI_KEY] == "150"
    plt.close(fig)


def test_animation_frames_record_their_text_size():
    from lagrange_lib.plotting import DPI_KEY, TEXT_KEY

    pendulum = cat.simple_pendulum()
    run = pendulum.simulate({"m": 1, "l": 1, "g": 9.81}, [0.5, 0], (0, 1))
    html = animation_html(animate(run, pendulum, frames=3, dpi=72))
    frames = re.findall(r'frames\[\d+\] = "data:image/png;base64,([^"]+)"', html)
    assert len(frames) == 3
    import base64

    info = _png_text(base64.b64decode(frames[0]))
    assert info[DPI_KEY] == "72"
    assert float(info[TEXT_KEY]) == 9  # the clock, the smallest text of the frame


def test_animation_frames_are_the_pictures_matplotlib_saves():
    """Each frame of the player is the figure as ``savefig`` renders it at that frame.

    The oracle is matplotlib's own PNG of the figure, put through the same 32-colour palette.
    """
    import base64
    import io

    from PIL import Image

    from lagrange_lib.plotting import _palette_png

    s = cat.double_pendulum()
    run = s.simulate(DOUBLE, [2.0, 2.0, 0, 0], (0, 3))
    anim = animate(run, s, frames=6, title="Frames")
    html = animation_html(anim)
    shown = re.findall(r'frames\[\d+\] = "data:image/png;base64,([^"]+)"', html)
    assert len(shown) == 6

    def pixels(data: bytes) -> np.ndarray:
        return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))

    for i in (0, 3, 5):
        anim._func(i)
        buffer = io.BytesIO()
        anim._fig.savefig(buffer, format="png", dpi=anim._fig.dpi)
        saved = Image.open(io.BytesIO(buffer.getvalue()))
        oracle = _palette_png(saved, {}).split(",", 1)[1]
        assert np.array_equal(pixels(base64.b64decode(shown[i])), pixels(base64.b64decode(oracle)))
    # and the frames differ: the sketch moves
    assert not np.array_equal(
        pixels(base64.b64decode(shown[0])), pixels(base64.b64decode(shown[5]))
    )


def test_explorer_draws_its_figure_once_per_slider_move_and_records_its_text_size():
    from lagrange_lib.plotting import DPI_KEY, TEXT_KEY

    ex = explore(cat.simple_pendulum(), {"m": 1, "l": 1, "g": 9.81}, {"phi": 0.5}, t_span=(0, 2))
    draws = []
    ex._figure.canvas.mpl_connect("draw_event", lambda event: draws.append(1))
    for k, value in enumerate((0.6, 0.7, 0.8), start=1):
        ex.sliders["phi"].value = value
        assert len(draws) == k, f"{len(draws)} draws of the figure for {k} slider moves"
    info = _png_text(ex.image.value)
    assert info[DPI_KEY] == f"{ex.dpi:g}" and float(info[TEXT_KEY]) > 0
