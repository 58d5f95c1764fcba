"""Compiled models and simulations against closed forms, conservation laws and the work of Φ."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from scipy.special import ellipk
from systems import (
    double_pendulum,
    double_pendulum_on_driven_support,
    particle_in_turning_plane,
    pushed_central_force,
)

import lagrange_lib.numerics as numerics
from lagrange_lib import (
    ParameterError,
    Particle,
    SingularMassMatrixError,
    StateError,
    System,
    coordinates,
    t,
)
from lagrange_lib import catalogue as cat

PENDULUM = {"m": 1.0, "l": 1.0, "g": 9.81}
DOUBLE = {"m1": 1.0, "m2": 1.0, "l1": 1.0, "l2": 1.0, "g": 9.81}
RNG = np.random.default_rng(3)


def links(n):
    return {
        **{f"m{i}": 1.0 + 0.1 * i for i in range(1, n + 1)},
        **{f"l{i}": 1.0 - 0.05 * i for i in range(1, n + 1)},
        "g": 9.81,
    }


# --- compile ----------------------------------------------------------------------------


def test_rhs_is_the_pendulum_equation_and_takes_names_or_symbols():
    s = cat.simple_pendulum()
    by_symbol = {p: PENDULUM[str(p)] for p in s.parameters}
    for params in (PENDULUM, by_symbol):
        model = s.compile(params)
        dy = model.rhs(0.0, np.array([0.7, 0.2]))
        assert isinstance(dy, np.ndarray) and dy.dtype == float and dy.shape == (2,)
        assert np.allclose(dy, [0.2, -9.81 * np.sin(0.7)], rtol=1e-14)


def test_rhs_agrees_with_the_symbolic_accelerations():
    s = cat.double_pendulum()
    model = s.compile(DOUBLE)
    acc = s.accelerations
    for _ in range(5):
        y = RNG.uniform(-3, 3, 4)
        subs = {p: DOUBLE[str(p)] for p in s.parameters}
        subs.update({c.diff(t): v for c, v in zip(s.coordinates, y[2:], strict=True)})
        at_q = dict(zip(s.coordinates, y[:2], strict=True))
        expected = [float(acc[c.diff(t, 2)].subs(subs).subs(at_q)) for c in s.coordinates]
        assert np.allclose(model.rhs(0.0, y)[2:], expected, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("n", [2, 5])
def test_vectorised_rhs_equals_the_scalar_one(n):
    s = cat.n_link_pendulum(n)
    model = s.compile(links(n))
    Y = RNG.uniform(-2, 2, (2 * n, 7))
    many = model.rhs(0.0, Y)
    assert many.shape == Y.shape
    for k in range(Y.shape[1]):
        assert np.allclose(many[:, k], model.rhs(0.0, Y[:, k]), rtol=1e-11, atol=1e-11)
    assert model.code.solved is (n <= numerics.SOLVE_SYMBOLICALLY_UP_TO)


def test_energy_and_positions_of_a_state():
    s = cat.double_pendulum()
    model = s.compile(DOUBLE)
    y = np.array([0.4, -0.9, 1.1, 0.3])
    subs = {p: DOUBLE[str(p)] for p in s.parameters}
    subs.update({c.diff(t): v for c, v in zip(s.coordinates, y[2:], strict=True)})
    h = float(s.energy_function.subs(subs).subs(dict(zip(s.coordinates, y[:2], strict=True))))
    assert np.isclose(model.energy(y), h, rtol=1e-13)
    assert np.allclose(model.positions(y), s.positions_at(DOUBLE, y[:2]), rtol=1e-13)


def test_code_is_generated_once_per_system(generate_calls):
    calls = generate_calls
    s = cat.double_pendulum()
    a = s.compile(DOUBLE)
    b = s.compile({**DOUBLE, "l2": 0.5})
    assert len(calls) == 1 and a.code is b.code
    y = [1.0, -0.5, 0.3, 0.0]
    assert not np.allclose(a.rhs(0, y), b.rhs(0, y))


def test_bad_parameters_are_named():
    s = cat.simple_pendulum()
    with pytest.raises(ParameterError, match="parameter g has no numeric value"):
        s.compile({"m": 1, "l": 1})
    with pytest.raises(ParameterError, match="parameter l = nan is not finite"):
        s.compile({"m": 1, "l": float("nan"), "g": 9.81})
    with pytest.raises(ParameterError, match="parameter m = inf is not finite"):
        s.compile({"m": float("inf"), "l": 1, "g": 9.81})
    with pytest.raises(ParameterError, match=r"unknown parameter.*k"):
        s.compile({**PENDULUM, "k": 1})
    with pytest.raises(ParameterError, match="'heavy' is not a number"):
        s.compile({**PENDULUM, "m": "heavy"})
    with pytest.raises(ParameterError, match=r"undefined function.*U"):
        cat.central_force().compile({"m": 1})


def test_a_singular_mass_matrix_is_refused_at_compile():
    x, y = coordinates("x y")
    s = System([Particle(1, sp.Matrix([x, 0]))], [x, y])
    with pytest.raises(SingularMassMatrixError, match="y\\(t\\)"):
        s.compile({})


# --- simulate -----------------------------------------------------------------------------


def test_spring_follows_its_closed_form():
    s = cat.vertical_spring()
    p = {"m": 0.5, "g": 9.81, "k": 20.0, "l0": 1.0}
    z_eq = -p["l0"] - p["m"] * p["g"] / p["k"]
    w = np.sqrt(p["k"] / p["m"])
    A = 0.3
    times = np.linspace(0, 10, 501)
    run = s.simulate(p, [z_eq + A, 0.0], (0, 10), t_eval=times)
    assert np.max(np.abs(run.q[0] - (z_eq + A * np.cos(w * times)))) < 1e-8
    assert run.energy_drift < 1e-9


def test_small_angle_pendulum_is_harmonic():
    s = cat.simple_pendulum()
    theta0 = 1e-3
    times = np.linspace(0, 10, 401)
    run = s.simulate(PENDULUM, {"phi": theta0}, (0, 10), t_eval=times)
    w0 = np.sqrt(9.81)
    # The anharmonic correction is of order θ0³.
    assert np.max(np.abs(run.q[0] - theta0 * np.cos(w0 * times))) < 5 * theta0**3 * 10


@pytest.mark.parametrize("theta0", [0.2, 1.0, 2.0, 3.0])
def test_exact_pendulum_period_from_the_complete_elliptic_integral(theta0):
    s = cat.simple_pendulum()
    w0 = np.sqrt(9.81 / 1.0)
    period = 4 * ellipk(np.sin(theta0 / 2) ** 2) / w0  # scipy's ellipk takes m = k²

    def crossing(time, y):
        return y[1]  # φ̇ = 0 at the turning points

    crossing.direction = 1.0  # φ̇ goes from negative to positive: the far turning point
    run = s.simulate(PENDULUM, [theta0, 0.0], (0, 3.2 * period), events=crossing)
    turns = run.solution.t_events[0]
    assert len(turns) >= 3
    measured = np.diff(turns)
    assert np.allclose(measured, period, rtol=1e-9)


def test_double_pendulum_from_pi_over_2_conserves_energy_over_20_s():
    s = cat.double_pendulum()
    run = s.simulate(DOUBLE, [np.pi / 2, np.pi / 2, 0, 0], (0, 20))
    assert run.energy_drift < 1e-9
    assert run.characteristic_energy > 1
    assert run.q.shape == (2, len(run.t)) and run.positions.shape == (len(run.t), 2, 2)


def test_energy_changes_by_exactly_the_work_of_the_generalized_forces():
    s = cat.damped_pendulum()
    p = {**PENDULUM, "b": 0.4}
    times = np.linspace(0, 8, 4001)
    run = s.simulate(p, [2.0, 0.0], (0, 8), t_eval=times)
    lost = run.energy[-1] - run.energy[0]
    assert lost < -1.0  # damping took a real part of the energy
    assert run.energy_drift < 1e-9  # h − h0 − W is integration error only
    # Independently: W = ∫ Φ φ̇ dt with Φ = −b l² φ̇, by the trapezoid rule on the samples.
    power = -p["b"] * p["l"] ** 2 * run.qdot[0] ** 2
    work = np.concatenate([[0], np.cumsum((power[1:] + power[:-1]) / 2 * np.diff(times))])
    assert np.allclose(run.work, work, atol=1e-5)
    assert np.isclose(lost, work[-1], rtol=1e-5)


def test_rheonomic_systems_keep_their_balance():
    hoop = cat.bead_on_rotating_hoop().simulate(
        {"m": 1, "R": 1, "g": 9.81, "omega": 5}, [0.5, 0], (0, 10)
    )
    assert hoop.energy_drift < 1e-9 and np.allclose(hoop.work, 0)
    driven = cat.driven_support_pendulum().simulate(
        {**PENDULUM, "a": 0.2, "omega": 3.0}, [0.5, 0], (0, 10)
    )
    assert np.ptp(driven.energy) > 0.1  # the moving support feeds and drains energy
    assert driven.energy_drift < 1e-9  # … and h − W stays put


def test_a_loose_integration_reports_a_large_drift_on_the_energy_scale_computed_by_hand():
    # RK45 at rtol = atol = 1e-4 on a chaotic double pendulum loses energy visibly. The drift
    # must say so: max |h − h0| over the characteristic energy max T + (max U − min U), with
    # T, U and h = T + U written out by hand for this pendulum (y down).
    p = {"m1": 1.0, "m2": 1.5, "l1": 1.0, "l2": 0.8, "g": 9.81}
    m1, m2, l1, l2, g = (p[k] for k in ("m1", "m2", "l1", "l2", "g"))
    s = double_pendulum()
    times = np.linspace(0, 10, 1001)
    loose = s.simulate(
        p, [2.0, 2.0, 0, 0], (0, 10), t_eval=times, method="RK45", rtol=1e-4, atol=1e-4
    )
    (p1, p2), (w1, w2) = loose.q, loose.qdot
    T = (m1 + m2) * l1**2 * w1**2 / 2 + m2 * l2**2 * w2**2 / 2
    T += m2 * l1 * l2 * np.cos(p1 - p2) * w1 * w2
    U = -(m1 + m2) * g * l1 * np.cos(p1) - m2 * g * l2 * np.cos(p2)
    scale = T.max() + (U.max() - U.min())
    assert loose.characteristic_energy == pytest.approx(scale, rel=1e-12), (
        f"characteristic energy {loose.characteristic_energy:.6g}, by hand {scale:.6g}"
    )
    assert np.allclose(loose.energy, T + U, rtol=0, atol=1e-12 * scale)
    drift = np.max(np.abs((T + U) - (T + U)[0])) / scale
    assert loose.energy_drift == pytest.approx(drift, rel=1e-9), (
        f"energy_drift {loose.energy_drift:.3g}, by hand {drift:.3g}"
    )
    assert loose.energy_drift > 1e-3, "about 3e-3: a loss the reader must be told about"
    tight = s.simulate(p, [2.0, 2.0, 0, 0], (0, 10), t_eval=times)
    assert tight.energy_drift < 1e-9


def test_a_particle_in_a_turning_plane_moves_as_the_fixed_frame_sees_it():
    # With equal springs the potential does not care how the plane turns: seen from the
    # fixed frame the particle is an isotropic oscillator, X(t) = X0 cos ω0t + V0/ω0 sin ω0t,
    # and in the plane's axes (x, y) = R(−θ(t)) X(t), with θ(t) = Ω t + A sin νt.
    p = {"m": 0.8, "k_x": 2.0, "k_y": 2.0, "Omega": 1.7, "A": 0.4, "nu": 2.3}
    s = particle_in_turning_plane()
    times = np.linspace(0, 10, 401)
    start = np.array([1.0, -0.5, 0.3, 0.8])
    run = s.simulate(p, start, (0, 10), t_eval=times)
    w0 = np.sqrt(p["k_x"] / p["m"])
    rate0 = p["Omega"] + p["A"] * p["nu"]  # θ̇(0); θ(0) = 0
    X0 = start[:2]
    V0 = start[2:] + rate0 * np.array([-X0[1], X0[0]])  # V = ṙ_B + θ̇ ẑ × r
    X = np.outer(X0, np.cos(w0 * times)) + np.outer(V0 / w0, np.sin(w0 * times))
    theta = p["Omega"] * times + p["A"] * np.sin(p["nu"] * times)
    x = np.cos(theta) * X[0] + np.sin(theta) * X[1]
    y = -np.sin(theta) * X[0] + np.cos(theta) * X[1]
    error = np.max(np.abs(run.q - np.array([x, y])))
    assert error < 1e-8, f"the motion is {error:.3g} off the fixed frame's closed form"
    assert np.ptp(run.energy) > 0.1  # h changes: the turning rate depends on time
    assert run.energy_drift < 1e-9  # … by exactly ∫ −∂L/∂t dt


def test_a_driven_support_feeds_energy_into_the_double_pendulum_and_the_balance_holds():
    s = double_pendulum_on_driven_support()
    p = {**DOUBLE, "a": 0.3, "b": 0.2, "nu": 2.5}
    run = s.simulate(p, [0.5, -0.3, 0, 0], (0, 10))
    assert np.ptp(run.energy) > 1.0
    assert run.energy_drift < 1e-9
    # At rest with the support at rest (a = b = 0) it is the plain double pendulum.
    still = s.simulate({**p, "a": 0.0, "b": 0.0}, [0.5, -0.3, 0, 0], (0, 3), t_eval=[3.0])
    plain = double_pendulum().simulate(DOUBLE, [0.5, -0.3, 0, 0], (0, 3), t_eval=[3.0])
    assert np.allclose(still.y, plain.y, atol=1e-9)


def test_a_tangential_push_changes_p_phi_by_its_torque_and_a_radial_one_does_not():
    # p_φ = m r² φ̇ by hand; dp_φ/dt = Φ_φ = F0 r for the push along e_φ, 0 along e_r.
    p = {"m": 1.0, "k": 1.0, "F0": 0.05}
    times = np.linspace(0, 8, 2001)
    start = [1.0, 0.0, 0.0, 1.0]  # the circular orbit of the unpushed particle
    tangential = pushed_central_force("tangential").simulate(p, start, (0, 8), t_eval=times)
    r, w = tangential.q[0], tangential.qdot[1]
    p_phi = p["m"] * r**2 * w
    torque = p["F0"] * r
    impulse = np.concatenate([[0], np.cumsum((torque[1:] + torque[:-1]) / 2 * np.diff(times))])
    assert p_phi[-1] - p_phi[0] > 0.3  # the push winds the orbit up
    assert np.allclose(p_phi - p_phi[0], impulse, atol=1e-5)
    radial = pushed_central_force("radial").simulate(p, start, (0, 8), t_eval=times)
    p_phi = p["m"] * radial.q[0] ** 2 * radial.qdot[1]
    assert np.ptp(radial.q[0]) > 0.05  # the orbit is no longer a circle …
    assert np.allclose(p_phi, p_phi[0], rtol=0, atol=1e-9)  # … but p_φ stays


def test_initial_state_forms():
    s = cat.double_pendulum()
    phi1, phi2 = s.coordinates
    flat = s.initial_state([0.1, 0.2, 0.3, 0.4])
    assert np.allclose(
        s.initial_state({phi1: 0.1, phi2: 0.2, phi1.diff(t): 0.3, phi2.diff(t): 0.4}), flat
    )
    assert np.allclose(
        s.initial_state({"phi1": 0.1, "phi2": 0.2, "phi1_dot": 0.3, "phi2_dot": 0.4}), flat
    )
    assert np.allclose(s.initial_state({"phi1": 0.1, "phi2": 0.2}), [0.1, 0.2, 0, 0])
    with pytest.raises(StateError, match="phi2"):
        s.initial_state({"phi1": 0.1})
    with pytest.raises(StateError, match=r"unknown initial value.*psi"):
        s.initial_state({"phi1": 0.1, "phi2": 0.2, "psi": 1})
    with pytest.raises(StateError, match="holds 4 numbers"):
        s.initial_state([0.1, 0.2])
    with pytest.raises(StateError, match="not finite in phi2_dot"):
        s.simulate(DOUBLE, [0.1, 0.2, 0.0, np.nan], (0, 1))
    with pytest.raises(StateError, match="t_span"):
        s.simulate(DOUBLE, [0.1, 0.2, 0, 0], (0, 0))


def test_ensemble_equals_separate_runs():
    s = cat.double_pendulum()
    Y0 = np.column_stack([np.pi / 2 + RNG.uniform(-0.01, 0.01, (6, 2)), np.zeros((6, 2))])
    times = np.linspace(0, 2, 41)
    tt, Y = s.simulate_ensemble(DOUBLE, Y0, (0, 2), t_eval=times, rtol=1e-11, atol=1e-11)
    assert Y.shape == (6, 4, 41)
    for k in range(6):
        one = s.simulate(DOUBLE, Y0[k], (0, 2), t_eval=times)
        assert np.allclose(Y[k, :2], one.q, atol=1e-7)


def test_resample_gives_the_same_motion():
    s = cat.simple_pendulum()
    run = s.simulate(PENDULUM, [1.0, 0], (0, 5))
    times = np.linspace(0, 5, 11)
    again = run.resample(times)
    direct = s.simulate(PENDULUM, [1.0, 0], (0, 5), t_eval=times)
    assert np.allclose(again.q, direct.q, atol=1e-9)


# --- events ------------------------------------------------------------------------------


def test_crossing_finds_the_passages_and_turning_points_of_a_small_swing():
    # A swing of 1e-3 rad from rest is harmonic to 1e-7: it passes zero at T0/4, 3 T0/4, ...
    # and turns (phi_dot from + to -) at T0, 2 T0, with T0 = 2 pi sqrt(l/g).
    from lagrange_lib.numerics import crossing

    pendulum = cat.simple_pendulum()
    T0 = 2 * np.pi * np.sqrt(1.0 / 9.81)
    events = [crossing(0), crossing(1, direction=-1), crossing(0, level=5e-4, direction=1)]
    run = pendulum.simulate(PENDULUM, [1e-3, 0.0], (0, 2.1 * T0), events=events)
    through_zero, widest, upwards = run.solution.t_events
    assert np.allclose(through_zero, [T0 / 4, 3 * T0 / 4, 5 * T0 / 4, 7 * T0 / 4], rtol=1e-6)
    # A start exactly on the level (at rest, phi_dot = 0) counts as the first crossing.
    assert widest[0] == 0.0
    assert np.allclose(widest[1:], [T0, 2 * T0], rtol=1e-6)
    # phi = 5e-4 cos(...) on the way up: cos(w t) = 1/2 at w t = 5 pi / 3.
    assert np.allclose(upwards, [5 * T0 / 6, 11 * T0 / 6], rtol=1e-6)
    assert np.allclose(run.solution.y_events[1][:, 0], 1e-3, rtol=1e-6)  # the turning angle
    assert "downwards" in repr(events[1])


@pytest.mark.parametrize(
    ("args", "error"),
    [
        (("0",), "LagrangeTypeError"),
        ((1.5,), "LagrangeTypeError"),
        ((True,), "LagrangeTypeError"),
        ((-1,), "StateError"),
        ((0, "x"), "StateError"),
        ((0, np.inf), "StateError"),
        ((0, 0.0, 2), "StateError"),
    ],
)
def test_crossing_refuses_a_bad_index_level_or_direction(args, error):
    import lagrange_lib.errors as errors
    from lagrange_lib.numerics import crossing

    with pytest.raises(getattr(errors, error), match="crossing"):
        crossing(*args)
