"""Behaviour of lagrange_lib.numerics that the mutation run showed no other test checked.

Power and energy scale at a state, right-hand sides at a time, trajectories of models without
energy, resampling, ensembles and the errors they raise, each against a hand computation.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import re
import traceback

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import DOP853, solve_ivp

import lagrange_lib.numerics as numerics
from lagrange_lib import (
    LagrangeError,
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
DAMPED = {**PENDULUM, "b": 0.4}
DRIVEN = {"m": 1.3, "l": 0.9, "g": 9.81, "a": 0.2, "omega": 3.0}


def trapezoid_integral(values, times):
    """∫ values dt from the first sample, by the trapezoid rule."""
    steps = (values[1:] + values[:-1]) / 2 * np.diff(times)
    return np.concatenate([[0.0], np.cumsum(steps)])


def oscillator() -> System:
    """A mass m on a spring k along x: ẍ = −(k/m) x."""
    (x,) = coordinates("x")
    m, k = sp.symbols("m k", positive=True)
    return System([Particle(m, sp.Matrix([x, 0]))], [x], potential=k * x**2 / 2)


OSCILLATOR = {"m": 0.5, "k": 2.0}  # ω = 2


def oscillator_closed_form(initial, times, w=2.0):
    """(k, 2, m) states of harmonic oscillators started at the rows (x0, v0) of initial."""
    rows = []
    for x0, v0 in np.asarray(initial, dtype=float):
        x = x0 * np.cos(w * times) + v0 / w * np.sin(w * times)
        v = -x0 * w * np.sin(w * times) + v0 * np.cos(w * times)
        rows.append([x, v])
    return np.array(rows)


def charge_in_alternating_field() -> System:
    """A particle pushed by F = B(t) (ẏ, −ẋ), B = B0 cos ωt: a force of t that does no work."""
    x, y = coordinates("x y")
    m, B0, w = sp.symbols("m B0 omega", positive=True)
    field = B0 * sp.cos(w * t)
    force = field * sp.Matrix([y.diff(t), -x.diff(t)])
    return System([Particle(m, sp.Matrix([x, y]))], (x, y), forces=[force])


FIELD = {"m": 0.8, "B0": 1.6, "omega": 2.5}


def field_velocity(v0, times):
    """ẋ + iẏ = (ẋ0 + iẏ0) exp(−iΘ), Θ = ∫ B/m dt = B0 sin ωt / (m ω): the rotating velocity."""
    m, B0, w = FIELD["m"], FIELD["B0"], FIELD["omega"]
    u = (v0[0] + 1j * v0[1]) * np.exp(-1j * B0 * np.sin(w * times) / (m * w))
    return np.array([u.real, u.imag])


def field_acceleration(time, state):
    """ẍ = (B/m) ẏ, ÿ = −(B/m) ẋ, written out by hand."""
    coupling = FIELD["B0"] * np.cos(FIELD["omega"] * time) / FIELD["m"]
    vx, vy = state[2], state[3]
    return np.array([vx, vy, coupling * vy, -coupling * vx])


def driven_by_hand(phi, phi_dot, time):
    """(T, U, dh/dt) of the pendulum whose pivot moves as x_P = a cos ωt (y down), by hand."""
    m, l, g, a, w = (DRIVEN[k] for k in ("m", "l", "g", "a", "omega"))
    vx = -a * w * np.sin(w * time) + l * np.cos(phi) * phi_dot
    vy = -l * np.sin(phi) * phi_dot
    T = m * (vx**2 + vy**2) / 2
    U = -m * g * l * np.cos(phi)
    power = m * a * w**2 * np.cos(w * time) * vx  # −∂L/∂t = −∂T/∂t
    return T, U, power


def bare_oscillator(energy: bool):
    """ẍ = −x as a bare ModelSpec: no T, U or positions, and h = (ẋ² + x²)/2 only if asked."""
    x, v = sp.symbols("x v", real=True)
    spec = numerics.ModelSpec(
        M=sp.Matrix([[1]]),
        F=sp.Matrix([-x]),
        q=(x,),
        qdot=(v,),
        parameters=(),
        names=("x",),
        solved=sp.Matrix([-x]),
        energy=(v**2 + x**2) / 2 if energy else None,
    )
    return numerics.generate(spec).bind(())


# --- power and energy scale at a state ------------------------------------------------------


def test_the_power_of_a_drag_force_is_the_sum_of_generalized_force_times_velocity():
    model = cat.damped_pendulum().compile(DAMPED)
    b, l = DAMPED["b"], DAMPED["l"]
    y = np.array([0.7, -1.3])
    assert model.power(y) == pytest.approx(-b * l**2 * y[1] ** 2, rel=1e-13)
    states = np.array([[0.7, -0.2, 2.0], [-1.3, 0.5, 0.0]])
    many = model.power(states)
    assert many.shape == (3,)
    assert np.allclose(many, -b * l**2 * states[1] ** 2, rtol=1e-13, atol=0)


def test_the_power_of_a_moving_pivot_is_minus_the_time_derivative_of_the_lagrangian():
    model = cat.driven_support_pendulum().compile(DRIVEN)
    y = np.array([0.4, 1.1])
    for time in (0.0, 0.37, 2.0):
        _, _, by_hand = driven_by_hand(y[0], y[1], time)
        assert model.power(y, time) == pytest.approx(by_hand, rel=1e-12)
    _, _, at_zero = driven_by_hand(y[0], y[1], 0.0)
    assert model.power(y) == pytest.approx(at_zero, rel=1e-12), "time defaults to 0"


def test_the_power_is_the_rate_of_change_of_h_along_a_motion():
    model = cat.driven_support_pendulum().compile(DRIVEN)
    times = np.linspace(0, 3, 3001)
    run = numerics.simulate(model, [0.5, 0.0], (0, 3), t_eval=times)
    rate = np.gradient(run.energy, times)  # central differences, second order
    power = model.power(run.y, run.t)
    assert np.ptp(power) > 1.0
    assert np.allclose(power[5:-5], rate[5:-5], rtol=0, atol=1e-4)


def test_a_conservative_model_has_zero_power_in_the_shape_of_its_states_and_times():
    model = cat.simple_pendulum().compile(PENDULUM)
    one = np.array([0.3, 0.1])
    states = np.array([[0.3, 0.2, 0.1], [0.1, 0.0, -0.4]])
    times = np.array([0.0, 0.5, 1.0, 1.5])
    cases = [(one, 0.0), (states, 0.0), (states, times[:3]), (one, times)]
    for y, time in cases:
        power = model.power(y, time)
        shape = np.broadcast_shapes(np.shape(y)[1:], np.shape(time))
        assert np.shape(power) == shape and np.all(power == 0), (y.shape, np.shape(time))


def test_the_energy_scale_of_a_state_is_its_kinetic_and_potential_energy_at_that_time():
    model = cat.driven_support_pendulum().compile(DRIVEN)
    y = np.array([0.4, 1.1])
    T, U, _ = driven_by_hand(y[0], y[1], 0.8)
    assert np.allclose(model.energy_scale(y, 0.8), [T, U], rtol=1e-12, atol=0)
    T0, U0, _ = driven_by_hand(y[0], y[1], 0.0)
    assert np.allclose(model.energy_scale(y), [T0, U0], rtol=1e-12, atol=0), "time defaults to 0"


def test_a_model_without_kinetic_and_potential_energy_says_so_when_asked_for_their_scale():
    model = bare_oscillator(energy=True)
    with pytest.raises(LagrangeError, match="compiled without kinetic and potential energy"):
        model.energy_scale([1.0, 0.0])


def test_a_bound_model_shows_its_coordinates_and_parameter_values():
    model = cat.simple_pendulum().compile(PENDULUM)
    assert repr(model) == "BoundModel(coordinates (phi); g=9.81, l=1, m=1)"
    x, y = coordinates("x y")
    m, k = sp.symbols("m k", positive=True)
    plane = System([Particle(m, sp.Matrix([x, y]))], (x, y), potential=k * (x**2 + y**2) / 2)
    model = plane.compile({"m": 2, "k": 0.25})
    assert repr(model) == "BoundModel(coordinates (x, y); k=0.25, m=2)"


# --- right-hand sides ---------------------------------------------------------------------


def test_the_right_hand_side_of_a_time_dependent_force_is_taken_at_the_time_given():
    model = charge_in_alternating_field().compile(FIELD)
    assert not model.code.has_work  # the force is perpendicular to the velocity
    y = np.array([0.3, -0.2, 1.1, 0.4])
    for time in (0.0, 0.6, 1.7):
        assert np.allclose(model.rhs(time, y), field_acceleration(time, y), rtol=1e-13)
    states = np.array([y, [1.0, 2.0, -0.5, 0.9], [0.0, 0.0, 0.2, -1.3]]).T
    times = np.array([0.6, 1.7, 2.2])
    many = model.rhs(times, states)
    expected = np.array([field_acceleration(tk, states[:, k]) for k, tk in enumerate(times)]).T
    assert np.allclose(many, expected, rtol=1e-13)


def test_a_time_dependent_force_moves_a_single_run_and_an_ensemble_as_its_closed_form():
    s = charge_in_alternating_field()
    times = np.linspace(0, 4, 81)
    start = np.array([0.0, 0.0, 1.0, 0.5])
    run = s.simulate(FIELD, start, (0, 4), t_eval=times)
    assert np.allclose(run.qdot, field_velocity(start[2:], times), rtol=0, atol=1e-9)
    starts = np.array([start, [1.0, -1.0, -0.3, 0.8]])
    _, Y = s.simulate_ensemble(FIELD, starts, (0, 4), t_eval=times, rtol=1e-11, atol=1e-11)
    for k in range(2):
        assert np.allclose(Y[k, 2:], field_velocity(starts[k, 2:], times), rtol=0, atol=1e-8)


def test_states_written_with_sympy_numbers_are_taken_as_floats():
    model = cat.simple_pendulum().compile(PENDULUM)
    g = PENDULUM["g"]
    one = model.rhs(0.0, [sp.pi / 4, 1])
    assert np.allclose(one, [1.0, -g * np.sin(np.pi / 4)], rtol=1e-14)
    many = model.rhs(0.0, [[sp.pi / 4, sp.pi / 3], [0, sp.Rational(1, 2)]])
    expected = [[0.0, 0.5], [-g * np.sin(np.pi / 4), -g * np.sin(np.pi / 3)]]
    assert many.dtype == float and np.allclose(many, expected, rtol=1e-14)


def test_a_state_where_the_equations_are_not_real_is_refused_naming_the_state():
    # A Hertz contact potential U = k x^(5/2): its force is real only for x ≥ 0.
    (x,) = coordinates("x")
    k = sp.Symbol("k", positive=True)
    s = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=k * x ** sp.Rational(5, 2))
    model = s.compile({"k": 2.0})
    assert np.allclose(model.rhs(0.0, [0.5, 0.3]), [0.3, -2.5 * 2.0 * 0.5**1.5], rtol=1e-14)
    with pytest.raises(StateError, match=r"not real at the state \[-0\.5, 0\.3\]"):
        model.rhs(0.0, [-0.5, 0.3])
    # U = k cos √x: its force k sin(√x) / (2√x) takes a square root, which math refuses at x < 0.
    rooted = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=k * sp.cos(sp.sqrt(x)))
    model = rooted.compile({"k": 2.0})
    force = 2.0 * np.sin(np.sqrt(0.5)) / (2 * np.sqrt(0.5))
    assert np.allclose(model.rhs(0.0, [0.5, 0.1]), [0.1, force], rtol=1e-14)
    with pytest.raises(StateError, match=r"not real at the state \[-0\.5, 0\.1\]"):
        model.rhs(0.0, [-0.5, 0.1])


def test_a_state_where_the_equations_are_not_real_is_refused_naming_the_time():
    # The same two potentials, asked at t = 0.7: the message gives the time as well as the state,
    # whether the equations turn complex (k x^(5/2)) or math refuses a root (k cos √x).
    (x,) = coordinates("x")
    k = sp.Symbol("k", positive=True)
    for potential in (k * x ** sp.Rational(5, 2), k * sp.cos(sp.sqrt(x))):
        model = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=potential).compile(
            {"k": 2.0}
        )
        with pytest.raises(StateError, match=r"not real at the state \[-0\.5, 0\.3\] \(t = 0\.7\)"):
            model.rhs(0.7, [-0.5, 0.3])


def polar_oscillators(count: int) -> System:
    """count particles in the plane on springs to the origin, each in polar coordinates."""
    names = " ".join(f"r{i} phi{i}" for i in range(1, count + 1))
    q = coordinates(names)
    m, k = sp.symbols("m k", positive=True)
    particles, potential = [], 0
    for r, phi in zip(q[::2], q[1::2], strict=True):
        particles.append(Particle(m, sp.Matrix([r * sp.cos(phi), r * sp.sin(phi)])))
        potential += k * r**2 / 2
    return System(particles, q, potential=potential)


def test_a_mass_matrix_singular_at_one_state_is_reported_with_that_state():
    # M = diag(m, m r²) per particle: singular where a radius is zero. With one particle
    # the accelerations are solved symbolically (φ̈ = −2ṙφ̇/r divides by zero); with two
    # the solve is numeric.
    p = {"m": 1.5, "k": 3.0}
    one = polar_oscillators(1).compile(p)
    y = [1.2, 0.3, 0.2, 1.0]
    r, _, rd, w = y
    by_hand = [rd, w, r * w**2 - p["k"] / p["m"] * r, -2 * rd * w / r]
    assert np.allclose(one.rhs(0.0, y), by_hand, rtol=1e-13)
    at_origin = [0.0, 0.3, 0.2, 1.0]
    message = re.escape("singular at the state [0.0, 0.3, 0.2, 1.0] (division by zero)")
    with pytest.raises(SingularMassMatrixError, match=message):
        one.rhs(0.0, at_origin)
    two = polar_oscillators(2).compile(p)
    assert not two.code.solved
    state = [0.0, 0.1, 1.0, 0.2, 0.3, 0.4, 0.5, 0.6]
    with pytest.raises(SingularMassMatrixError, match=re.escape(f"at the state {state}.")):
        two.rhs(0.0, state)
    fine = [1.0, 0.1, 1.0, 0.2, 0.3, 0.4, 0.5, 0.6]
    with pytest.raises(SingularMassMatrixError, match="singular at one of the states"):
        two.rhs(0.0, np.array([fine, state]).T)


# --- the work of the forces with the accelerations solved numerically ----------------------


def test_four_damped_oscillators_with_a_numeric_solve_lose_exactly_the_work_of_the_drag():
    # Two particles in the plane on springs to the origin, drag −b v on each: four coordinates,
    # so the accelerations are solved numerically, each a damped oscillator m ẍ + b ẋ + k x = 0.
    x1, y1, x2, y2 = q = coordinates("x1 y1 x2 y2")
    m, k, b = sp.symbols("m k b", positive=True)
    r1, r2 = sp.Matrix([x1, y1]), sp.Matrix([x2, y2])
    s = System(
        [Particle(m, r1), Particle(m, r2)],
        q,
        potential=k * (r1.dot(r1) + r2.dot(r2)) / 2,
        forces=[-b * r1.diff(t), -b * r2.diff(t)],
    )
    p = {"m": 1.0, "k": 4.0, "b": 0.6}
    times = np.linspace(0, 4, 2001)
    start = np.array([1.0, -0.5, 0.2, 0.8, 0.0, 0.3, -1.0, 0.4])
    run = s.simulate(p, start, (0, 4), t_eval=times)
    assert not run.model.code.solved and run.model.code.has_work
    gamma = p["b"] / (2 * p["m"])
    wd = np.sqrt(p["k"] / p["m"] - gamma**2)
    for i in range(4):
        x0, v0 = start[i], start[4 + i]
        swing = x0 * np.cos(wd * times) + (v0 + gamma * x0) / wd * np.sin(wd * times)
        x = np.exp(-gamma * times) * swing
        assert np.allclose(run.q[i], x, rtol=0, atol=1e-9)
    work = trapezoid_integral(-p["b"] * np.sum(run.qdot**2, axis=0), times)
    assert work[-1] < -1.0
    assert np.allclose(run.work, work, rtol=0, atol=1e-5)
    assert run.energy_drift < 1e-9


# --- trajectories: energy, its scale, positions -----------------------------------------


def test_a_model_without_energy_or_positions_still_integrates_and_reports_no_balance():
    model = bare_oscillator(energy=False)
    times = np.linspace(0, 6, 61)
    run = numerics.simulate(model, [0.8, 0.0], (0, 6), t_eval=times)
    assert np.allclose(run.q[0], 0.8 * np.cos(times), rtol=0, atol=1e-9)
    assert np.all(np.isnan(run.energy)) and run.energy.shape == times.shape
    assert run.energy_drift == float("inf"), "with no energy the balance cannot be checked"
    assert run.characteristic_energy == 1.0, "nothing to measure against: the neutral scale"
    assert run.positions.shape == (len(times), 0, 0)
    assert np.all(run.work == 0) and run.work.shape == times.shape


@pytest.mark.parametrize("x0", [np.sqrt(3.0), 0.5])
def test_without_kinetic_and_potential_energy_the_drift_is_measured_against_h_itself(x0):
    # h = (ẋ² + x²)/2 = x0²/2: 1.5, or 0.125 (below the floor of 1). A loose integration,
    # so that the drift is large enough to compare.
    model = bare_oscillator(energy=True)
    times = np.linspace(0, 6, 301)
    run = numerics.simulate(
        model, [x0, 0.0], (0, 6), t_eval=times, method="RK45", rtol=1e-5, atol=1e-5
    )
    h = (run.qdot[0] ** 2 + run.q[0] ** 2) / 2
    assert np.allclose(run.energy, h, rtol=1e-14, atol=0)
    scale = max(np.max(np.abs(h)), 1.0)
    assert run.characteristic_energy == pytest.approx(scale, rel=1e-12)
    drift = np.max(np.abs(h - h[0])) / scale
    assert drift > 1e-7
    assert run.energy_drift == pytest.approx(drift, rel=1e-6)


def test_a_pendulum_resting_at_the_bottom_measures_its_zero_drift_against_m_g_l():
    # T = 0 and U = −m g l throughout: the characteristic energy max T + range U is 0, so the
    # scale falls back to |h| = m g l.
    p = {"m": 2.0, "l": 0.5, "g": 9.81}
    run = cat.simple_pendulum().simulate(p, [0.0, 0.0], (0, 2))
    assert run.characteristic_energy == pytest.approx(p["m"] * p["g"] * p["l"], rel=1e-14)
    assert run.energy_drift == 0.0


def test_a_small_swing_keeps_its_characteristic_energy_even_below_one():
    times = np.linspace(0, 3, 301)
    run = cat.simple_pendulum().simulate(PENDULUM, [0.1, 0.0], (0, 3), t_eval=times)
    m, l, g = PENDULUM["m"], PENDULUM["l"], PENDULUM["g"]
    T = m * l**2 * run.qdot[0] ** 2 / 2
    U = -m * g * l * np.cos(run.q[0])
    scale = T.max() + (U.max() - U.min())
    assert 0.05 < scale < 0.2
    assert run.characteristic_energy == pytest.approx(scale, rel=1e-9)


def test_a_moving_pivot_trajectory_takes_its_energy_scale_and_positions_at_each_time():
    times = np.linspace(0, 4, 401)
    run = cat.driven_support_pendulum().simulate(DRIVEN, [0.5, 0.0], (0, 4), t_eval=times)
    phi, phi_dot = run.q[0], run.qdot[0]
    T, U, _ = driven_by_hand(phi, phi_dot, times)
    assert run.characteristic_energy == pytest.approx(T.max() + np.ptp(U), rel=1e-9)
    a, w, l = DRIVEN["a"], DRIVEN["omega"], DRIVEN["l"]
    bob = np.stack([a * np.cos(w * times) + l * np.sin(phi), l * np.cos(phi)], axis=-1)
    assert run.positions.shape == (len(times), 1, 2)
    assert np.allclose(run.positions[:, 0], bob, rtol=0, atol=1e-12)


def test_the_number_of_evaluations_is_the_number_of_right_hand_side_calls():
    model = cat.simple_pendulum().compile(PENDULUM)
    calls = []
    rhs = model.functions["rhs"]

    def counted(time, y):
        calls.append(time)
        return rhs(time, y)

    model.functions["rhs"] = counted
    run = numerics.simulate(model, [1.0, 0.0], (0, 2))
    assert len(calls) > 10
    assert isinstance(run.nfev, int) and run.nfev == len(calls)


# --- resampling ---------------------------------------------------------------------------


def test_resampling_at_times_written_with_sympy_gives_the_motion_at_those_times():
    s = cat.simple_pendulum()
    run = s.simulate(PENDULUM, [1.0, 0.0], (0, 5))
    again = run.resample([0, sp.pi / 4, sp.pi / 2, sp.pi])
    floats = np.array([0, np.pi / 4, np.pi / 2, np.pi])
    direct = s.simulate(PENDULUM, [1.0, 0.0], (0, 5), t_eval=floats)
    assert again.t.dtype == float and np.allclose(again.t, floats, rtol=1e-15)
    assert np.allclose(again.y, direct.y, atol=1e-9)


def test_a_damped_motion_resampled_from_a_later_time_counts_the_work_from_there():
    model = cat.damped_pendulum().compile(DAMPED)
    run = numerics.simulate(model, [2.0, 0.0], (0, 6))
    times = np.linspace(2, 6, 2001)
    later = run.resample(times)
    b, l = DAMPED["b"], DAMPED["l"]
    work = trapezoid_integral(-b * l**2 * later.qdot[0] ** 2, times)
    assert work[-1] < -0.5
    assert np.allclose(later.work, work, rtol=0, atol=1e-5)
    assert np.allclose(later.energy - later.energy[0], work, rtol=0, atol=1e-5)
    assert later.energy_drift < 1e-8


def test_a_trajectory_without_dense_output_refuses_to_resample():
    # simulate always keeps dense output, so the trajectory is given a solver run without it.
    run = cat.simple_pendulum().simulate(PENDULUM, [1.0, 0.0], (0, 1))
    plain = solve_ivp(lambda time, y: [y[1], -9.81 * np.sin(y[0])], (0, 1), [1.0, 0.0])
    bare = dataclasses.replace(run, solution=plain)
    with pytest.raises(LagrangeError, match="no dense output to resample"):
        bare.resample([0.5])


# --- ensembles --------------------------------------------------------------------------------


def test_an_ensemble_with_the_default_tolerances_follows_the_closed_form():
    starts = np.array([[1.0, 0.0], [0.0, 1.0], [0.5, -0.3]])
    times = np.linspace(0, 10, 101)
    _, Y = oscillator().simulate_ensemble(OSCILLATOR, starts, (0, 10), t_eval=times)
    assert np.max(np.abs(Y - oscillator_closed_form(starts, times))) < 1e-7


def test_an_ensemble_uses_the_method_tolerances_and_options_it_is_given():
    s = oscillator()
    starts = np.array([[1.0, 0.0], [0.0, 1.0]])
    times = np.linspace(0, 10, 101)
    _, Y = s.simulate_ensemble(OSCILLATOR, starts, (0, 10), t_eval=times, rtol=1e-13, atol=1e-13)
    assert np.max(np.abs(Y - oscillator_closed_form(starts, times))) < 1e-10
    steps, _ = s.simulate_ensemble(OSCILLATOR, starts, (0, 10), max_step=0.05)
    assert np.max(np.diff(steps)) <= 0.05 + 1e-12 and steps[-1] == 10
    solvers = []

    class Recorded(DOP853):
        def __init__(self, *args, **kwargs):
            solvers.append(self)
            super().__init__(*args, **kwargs)

    model = s.compile(OSCILLATOR)
    numerics.simulate_ensemble(model, starts, (0, 1), method=Recorded)
    assert len(solvers) == 1 and solvers[0].n == 4  # one solver for the stacked ensemble


def test_ensemble_initial_states_written_with_sympy_numbers_are_taken_as_floats():
    starts = [[sp.pi / 4, 0], [sp.pi / 3, sp.Rational(1, 2)]]
    times = np.linspace(0, 3, 31)
    _, Y = oscillator().simulate_ensemble(OSCILLATOR, starts, (0, 3), t_eval=times)
    floats = [[np.pi / 4, 0.0], [np.pi / 3, 0.5]]
    assert np.max(np.abs(Y - oscillator_closed_form(floats, times))) < 1e-7


def test_an_ensemble_of_the_wrong_shape_or_not_finite_is_refused_with_the_shape():
    s = oscillator()
    with pytest.raises(StateError, match=re.escape("has shape (k, 2); got (2,).")):
        s.simulate_ensemble(OSCILLATOR, [1.0, 0.0], (0, 1))
    with pytest.raises(StateError, match=re.escape("has shape (k, 2); got (2, 3).")):
        s.simulate_ensemble(OSCILLATOR, [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], (0, 1))
    with pytest.raises(StateError, match="initial states must all be finite"):
        s.simulate_ensemble(OSCILLATOR, [[1.0, 0.0], [np.nan, 0.0]], (0, 1))


def test_an_ensemble_that_blows_up_reports_the_failed_integration():
    # ẍ = x³ from x = 1, ẋ = 1/√2 (zero energy): x = 1/(1 − t/√2) is infinite at t = √2.
    (x,) = coordinates("x")
    s = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=-(x**4) / 4)
    with pytest.raises(LagrangeError, match=r"the integration failed: \w+"):
        s.simulate_ensemble({}, [[1.0, 1 / np.sqrt(2)]], (0, 3))


# --- constraint residuals of a compiled model, and along a trajectory -----------------------


def guided_particle() -> System:
    """A particle in the plane with x driven along a cos ωt by a constraint kept by λ."""
    x, y = coordinates("x y")
    m, g, a, omega = sp.symbols("m g a omega", positive=True)
    particle = Particle(m, sp.Matrix([x, y]))
    return System(particle, (x, y), m * g * y, constraints=[x - a * sp.cos(omega * t)])


GUIDED = {"m": 1.0, "g": 9.81, "a": 0.5, "omega": 2.0}


def test_constraint_residuals_are_read_at_the_time_given_and_at_zero_by_default():
    model = guided_particle().compile(GUIDED)
    a, omega = GUIDED["a"], GUIDED["omega"]
    state = np.array([0.3, -0.2, 0.1, 0.4])
    # f(q, t) = x − a cos ωt, by hand: at t = 0 it is x − a.
    assert model.constraint_residuals(state) == pytest.approx([0.3 - a], abs=1e-14)
    assert model.constraint_residuals(state, 0.7)[0] == pytest.approx(0.3 - a * np.cos(omega * 0.7))
    # Many states at many times: shape (m, N), each residual at its own time.
    states = np.column_stack([state, [0.1, 0.0, 0.0, 0.0], [0.5, 1.0, 0.0, 0.0]])
    times = np.array([0.0, 0.4, 1.3])
    expected = states[0] - a * np.cos(omega * times)
    found = model.constraint_residuals(states, times)
    assert found.shape == (1, 3)
    assert found[0] == pytest.approx(expected, abs=1e-14)


def test_a_model_without_constraints_has_no_residual_rows_at_one_or_many_states():
    model = cat.simple_pendulum().compile(PENDULUM)
    assert model.constraint_residuals(np.array([0.1, 0.0])).shape == (0,)
    assert model.constraint_residuals(np.zeros((2, 5)), np.linspace(0, 1, 5)).shape == (0, 5)


def test_the_constraint_drift_of_a_trajectory_is_its_largest_residual_at_each_time():
    system = guided_particle()
    a, omega = GUIDED["a"], GUIDED["omega"]
    # Start on the constraint: x = a and ẋ = −a ω sin 0 = 0.
    run = system.simulate(GUIDED, [a, 0.0, 0.0, 0.0], (0, 3), t_eval=np.linspace(0, 3, 301))
    by_hand = np.max(np.abs(run.q[0] - a * np.cos(omega * run.t)))
    assert run.constraint_drift == pytest.approx(by_hand, rel=1e-9, abs=1e-15)
    assert run.constraint_drift < 1e-6
    # Read at t = 0 throughout, the guided x would look off by up to 2a.
    assert np.max(np.abs(run.q[0] - a)) > a
    # No constraints kept by multipliers: no drift at all.
    free = cat.simple_pendulum().simulate(PENDULUM, [0.3, 0.0], (0, 1))
    assert free.constraint_drift == 0.0


def test_a_crossing_shows_its_component_level_and_sense():
    assert repr(numerics.crossing(0, 0.5, 1)) == "crossing(y[0] = 0.5, upwards)"
    assert repr(numerics.crossing(2, -1.0, -1)) == "crossing(y[2] = -1.0, downwards)"
    assert repr(numerics.crossing(1)) == "crossing(y[1] = 0.0)"


# --- the times asked for -----------------------------------------------------------------------


@pytest.mark.parametrize(
    "t_eval",
    [
        [-0.5, 0.0, 1.0],  # half a second before the start
        [0.0, 1.0, 1.5],  # half a second after the end
        [-0.5, 1.5],  # both
        [[0.0, 0.5], [0.5, 1.0]],  # inside the span, but a table, not a list of times
        ["soon"],  # not a number
        [0.0, None],  # a missing time (NaN as floats)
    ],
    ids=["before", "after", "both", "2-d", "text", "missing"],
)
def test_times_outside_the_span_or_not_a_list_are_refused(t_eval):
    model = cat.simple_pendulum().compile(PENDULUM)
    message = re.escape("t_eval must be a 1-d array of times inside t_span.")
    with pytest.raises(StateError, match=message):
        numerics.simulate(model, [0.3, 0.0], (0.0, 1.0), t_eval=t_eval)


def test_times_given_as_integers_come_back_as_floats_at_those_times():
    # t_eval = [0, 1, 2] (ints): the trajectory's times are the floats 0.0, 1.0, 2.0, and a
    # time within 1e-12 of an end is taken as that end.
    model = cat.simple_pendulum().compile(PENDULUM)
    run = numerics.simulate(model, [0.3, 0.0], (0, 2), t_eval=[0, 1, 2])
    assert run.t.dtype == np.float64 and run.t.tolist() == [0.0, 1.0, 2.0]
    edge = numerics.simulate(model, [0.3, 0.0], (0.0, 2.0), t_eval=[-1e-13, 2.0 + 1e-13])
    assert edge.t.tolist() == [0.0, 2.0]


# --- energy and positions: defaults, missing parts, configurations written with sympy ------


def test_the_energy_and_positions_of_a_moving_pivot_are_read_at_t_0_unless_told():
    model = cat.driven_support_pendulum().compile(DRIVEN)
    a, w, l = DRIVEN["a"], DRIVEN["omega"], DRIVEN["l"]
    phi, phi_dot = 0.4, 1.1
    y = np.array([phi, phi_dot])
    T0, U0, _ = driven_by_hand(phi, phi_dot, 0.0)
    _, U1, _ = driven_by_hand(phi, phi_dot, 0.5)
    # h = T₂ − T₀ + U by hand, with T₀ = m v_P²/2 for the pivot's velocity v_P = −aω sin ωt.
    m = DRIVEN["m"]
    pivot_v = -a * w * np.sin(w * 0.5)
    h1 = m * l**2 * phi_dot**2 / 2 - m * pivot_v**2 / 2 + U1
    assert model.energy(y, 0.5) == pytest.approx(h1, rel=1e-12)
    assert model.energy(y) == pytest.approx(T0 + U0, rel=1e-12), "at t = 0 the pivot is at rest"
    assert abs(h1 - (T0 + U0)) > 0.2

    def bob(time):
        return [a * np.cos(w * time) + l * np.sin(phi), l * np.cos(phi)]

    assert np.allclose(model.positions(y), [bob(0.0)], rtol=0, atol=1e-14)
    assert np.allclose(model.positions(y, 0.5), [bob(0.5)], rtol=0, atol=1e-14)


def test_points_of_time_are_read_at_t_0_unless_told_and_taken_from_sympy_numbers():
    b, w = sp.symbols("b omega", positive=True)
    x = sp.Symbol("x")
    # A point carried along a line at b cos ωt, and a bob at the angle x from it, at length 1.
    carried = sp.Matrix([b * sp.cos(w * t), 0])
    code = numerics.generate_points(
        [carried, carried + sp.Matrix([sp.sin(x), sp.cos(x)])], (x,), (b, w)
    )
    points = code.bind((0.5, 2.0))

    def by_hand(angle, time):
        c = 0.5 * np.cos(2.0 * time)
        return [[c, 0.0], [c + np.sin(angle), np.cos(angle)]]

    assert np.allclose(points([0.25]), by_hand(0.25, 0.0), rtol=0, atol=1e-15)
    assert np.allclose(points([0.25], 1.0), by_hand(0.25, 1.0), rtol=0, atol=1e-15)
    # A configuration a student writes with sympy, π/6, is taken as the float it stands for.
    found = points([sp.pi / 6])
    assert found.dtype == np.float64
    assert np.allclose(found, by_hand(np.pi / 6, 0.0), rtol=0, atol=1e-15)
    at_half = points([0.25], sp.Rational(1, 2))
    assert at_half.dtype == np.float64
    assert np.allclose(at_half, by_hand(0.25, 0.5), rtol=0, atol=1e-15)
    many = points(np.array([[sp.Rational(1, 4), sp.pi]], dtype=object))
    assert many.dtype == np.float64 and many.shape == (2, 2, 2)
    assert np.allclose(many[1], by_hand(np.pi, 0.0), rtol=0, atol=1e-15)


def test_no_points_give_an_empty_array_of_the_dimension_at_one_or_many_configurations():
    plain = sp.Symbol("x")
    points = numerics.generate_points([], (plain,), (), dimension=3).bind(())
    assert points([0.3]).shape == (0, 3)
    assert points(np.zeros((1, 5))).shape == (5, 0, 3)


def test_a_model_without_energy_or_positions_says_so_when_asked_for_them():
    model = bare_oscillator(energy=False)
    with pytest.raises(LagrangeError, match="compiled without an energy function"):
        model.energy([1.0, 0.0])
    with pytest.raises(LagrangeError, match="compiled without particle positions"):
        model.positions([1.0, 0.0])


def test_four_oscillators_on_a_moving_support_gain_the_work_of_its_motion_at_each_time():
    # Two particles on springs to a support that moves as a cos ωt along x: four coordinates,
    # so the accelerations are solved numerically and dh/dt = ∂U/∂t is integrated beside them.
    x1, y1, x2, y2 = q = coordinates("x1 y1 x2 y2")
    m, k, a, w = sp.symbols("m k a omega", positive=True)
    support = sp.Matrix([a * sp.cos(w * t), 0])
    r1, r2 = sp.Matrix([x1, y1]), sp.Matrix([x2, y2])
    d1, d2 = r1 - support, r2 - support
    s = System([Particle(m, r1), Particle(m, r2)], q, potential=k * (d1.dot(d1) + d2.dot(d2)) / 2)
    p = {"m": 1.0, "k": 4.0, "a": 0.3, "omega": 1.3}
    times = np.linspace(0, 5, 501)
    start = np.array([1.0, -0.5, 0.2, 0.8, 0.0, 0.3, -1.0, 0.4])
    run = s.simulate(p, start, (0, 5), t_eval=times)
    assert not run.model.code.solved and run.model.code.has_work
    w0, a_, om = np.sqrt(p["k"] / p["m"]), p["a"], p["omega"]
    forced = a_ * w0**2 / (w0**2 - om**2)  # the amplitude of the forced motion along x
    for i in range(4):
        x0, v0 = start[i], start[4 + i]
        shift = forced if i in (0, 2) else 0.0
        x = (x0 - shift) * np.cos(w0 * times) + v0 / w0 * np.sin(w0 * times)
        x += shift * np.cos(om * times)
        assert np.allclose(run.q[i], x, rtol=0, atol=1e-9)
    # h = T + U; by hand along the motion, and the change of h is the work the support does.
    cx = a_ * np.cos(om * times)
    X, Y, V = run.q[[0, 2]], run.q[[1, 3]], run.qdot
    h = p["m"] * np.sum(V**2, axis=0) / 2 + p["k"] * np.sum((X - cx) ** 2 + Y**2, axis=0) / 2
    assert np.allclose(run.energy, h, rtol=1e-10)
    assert np.ptp(h) > 0.5
    assert np.allclose(run.work, h - h[0], rtol=0, atol=1e-8)


def test_the_energy_at_a_state_and_time_written_with_sympy_numbers_is_a_float():
    model = cat.driven_support_pendulum().compile(DRIVEN)
    found = model.energy([sp.pi / 4, sp.Rational(11, 10)], sp.Rational(1, 2))
    assert isinstance(found, float | np.floating)
    assert found == pytest.approx(model.energy([np.pi / 4, 1.1], 0.5), rel=1e-14)
    scale = model.energy_scale([sp.pi / 4, 1], sp.Rational(1, 2))
    assert scale.dtype == np.float64


def test_a_start_written_with_sympy_numbers_moves_as_the_same_start_in_floats():
    model = cat.simple_pendulum().compile(PENDULUM)
    times = np.linspace(0, 1, 11)
    exact = numerics.simulate(model, [sp.pi / 6, sp.Rational(1, 2)], (0, 1), t_eval=times)
    floats = numerics.simulate(model, [float(sp.pi / 6), 0.5], (0, 1), t_eval=times)
    assert np.array_equal(exact.q, floats.q) and np.array_equal(exact.qdot, floats.qdot)


def test_a_start_of_the_wrong_length_or_not_numbers_is_refused_saying_what_a_state_holds():
    model = cat.double_pendulum().compile({"m1": 1, "m2": 1, "l1": 1, "l2": 1, "g": 9.81})
    names = ", ".join(model.coordinate_names)
    message = (
        f"a state holds 4 numbers (the coordinates {names} and their velocities); got shape (3,)."
    )
    with pytest.raises(StateError, match=re.escape(message)):
        numerics.simulate(model, [0.1, 0.2, 0.3], (0, 1))
    with pytest.raises(
        StateError, match=re.escape("the state ['a', 'b', 'c', 'd'] is not a sequence of numbers.")
    ):
        numerics.simulate(model, ["a", "b", "c", "d"], (0, 1))


# --- a motion that reaches a singular mass matrix, leaves the real states or blows up -------


def test_a_motion_that_reaches_a_singular_mass_matrix_is_stopped_with_that_reason():
    # A bead at (x²/2, 0): T = x² ẋ²/2 vanishes at x = 0, where one coordinate's acceleration,
    # solved symbolically, divides by zero; with three more coordinates, the numeric solve fails.
    x, y, z, w = coordinates("x y z w")
    bead = Particle(1, sp.Matrix([x**2 / 2, 0]))
    one = System([bead], [x], potential=0)
    with pytest.raises(SingularMassMatrixError, match=r"became singular during the motion \("):
        one.simulate({}, [0.0, 1.0], (0, 1))
    four = System(
        [Particle(1, sp.Matrix([x**2 / 2, y])), Particle(1, sp.Matrix([z, w]))], [x, y, z, w]
    )
    assert not four.compile({}).code.solved
    with pytest.raises(SingularMassMatrixError, match=r"became singular during the motion\.$"):
        four.simulate({}, [0.0, 0, 0, 0, 1.0, 0, 0, 0], (0, 1))


_X, _K = sp.Symbol("x"), sp.Symbol("k", positive=True)


@pytest.mark.parametrize(
    ("potential", "parameters", "start"),
    [
        (_K * _X ** sp.Rational(5, 2), {"k": 1.0}, [0.1, -1.0]),
        (-sp.sqrt(1 - _X**2), {}, [0.99, 1.0]),
    ],
    ids=["fractional power below 0", "root beyond its domain"],
)
def test_a_motion_that_leaves_the_real_states_is_stopped_saying_so(potential, parameters, start):
    # A Hertz contact k x^(5/2), entered at speed 1 from x = 0.1, and a well −√(1 − x²)
    # left through x = 1: the force stops being real during the motion.
    (x,) = coordinates("x")
    s = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=potential.subs(_X, x))
    model = s.compile(parameters)
    assert np.all(np.isfinite(model.rhs(0.0, start))), "the start itself is fine"
    message = "the motion left the states where the equations of motion are real"
    with pytest.raises(StateError, match=message):
        numerics.simulate(model, start, (0, 1))


def test_a_single_motion_that_blows_up_reports_the_failed_integration():
    # ẍ = x³ from x = 1, ẋ = 1/√2: x = 1/(1 − t/√2) is infinite at t = √2.
    (x,) = coordinates("x")
    s = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=-(x**4) / 4)
    with pytest.raises(LagrangeError, match=r"^the integration failed: \w+"):
        s.simulate({}, [1.0, 1 / np.sqrt(2)], (0, 3))


def test_generated_code_bound_to_too_few_or_too_many_values_names_its_parameters():
    s = cat.simple_pendulum()
    names = ", ".join(map(str, s.parameters))
    code, points = s._model_code, s._positions_code
    for bind, count in ((code.bind, 2), (code.bind, 4), (points.bind, 1)):
        message = f"takes 3 parameter value(s), in the order {names}; got {count}."
        with pytest.raises(ParameterError, match=re.escape(message)):
            bind([1.0] * count)
    x = sp.Symbol("x")
    bare = numerics.generate_points([sp.Matrix([x, 0])], (x,), ())
    with pytest.raises(ParameterError, match=re.escape("in the order none; got 1.")):
        bare.bind([2.0])
    assert np.array_equal(bare.bind(())([0.5]), [[0.5, 0.0]])


# --- the generated code: its source, its tracebacks, its points and sizes -------------------


def test_the_source_of_generated_code_is_the_code_that_runs():
    s = cat.simple_pendulum()
    for code, args in ((s._model_code, (0.3, [0.4, -1.2])), (s._positions_code, (0.3, [0.4]))):
        namespace = {"math": math, "numpy": np}
        exec(code.source, namespace)
        values = (9.81, 1.0, 1.0)
        shown = namespace["factory"](*values)
        running = code.factory(*values)
        assert shown.keys() == running.keys() and shown.keys()
        for name in shown:
            if name.endswith("_many"):
                assert np.array_equal(shown[name](*args), running[name](*args)), name


def test_an_error_inside_generated_code_points_at_its_line_and_names_the_model_or_points():
    # √(1 − x²) is not real at x = 2: math.sqrt raises inside the generated rhs. A radius
    # √(b − 2) is not real for b = 1: it is evaluated when the points are bound.
    x = sp.Symbol("x")
    b = sp.Symbol("b", positive=True)
    (q,) = coordinates("x")
    s = System([Particle(1, sp.Matrix([q, 0]))], [q], potential=-sp.sqrt(1 - q**2))
    model = s.compile({})
    with pytest.raises(ValueError, match="math domain error") as failure:
        model.functions["rhs"](0.0, [2.0, 0.0])
    frame = traceback.extract_tb(failure.value.__traceback__)[-1]
    assert frame.filename.startswith("<lagrange_lib generated model ")
    assert "math.sqrt" in frame.line
    code = numerics.generate_points([sp.Matrix([x, 0])], (x,), (b,), sizes=[sp.sqrt(b - 2)])
    with pytest.raises(ValueError, match="math domain error") as failure:
        code.bind([1.0])
    frame = traceback.extract_tb(failure.value.__traceback__)[-1]
    assert frame.filename.startswith("<lagrange_lib generated points ")
    assert "math.sqrt" in frame.line


def test_generated_points_keep_their_sizes_and_bind_them_to_their_values():
    x = sp.Symbol("x")
    b, c = sp.symbols("b c", positive=True)
    code = numerics.generate_points([sp.Matrix([x, 0])], (x,), (b, c), sizes=[b / 2, c**2, 1])
    assert code.sizes == (b / 2, c**2, sp.Integer(1)) and code.dimension == 2
    bound = code.bind([3.0, 0.5])
    assert bound.sizes.tolist() == [1.5, 0.25, 1.0]
    whole = numerics.generate_points([sp.Matrix([x, 0])], (x,), (), sizes=[1, 2]).bind(())
    assert whole.sizes.dtype == np.float64 and whole.sizes.tolist() == [1.0, 2.0]


def test_the_source_of_a_generated_function_can_be_read_back():
    # A reader may ask to see the code the library wrote: inspect reads it from linecache.
    model = cat.simple_pendulum().compile(PENDULUM)
    text = inspect.getsource(model.functions["rhs"])
    assert text.startswith("    def rhs(t, y):\n") and text.count("\n") == 4
    assert "math.sin(_q0)" in text and text.endswith("]\n")
    (x,) = coordinates("x")
    k = sp.Symbol("k", positive=True)
    one = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=k * x**2 / 2)
    assert inspect.getsource(one._model_code.factory).startswith("def factory(_p0):\n")


def test_points_of_different_dimensions_are_refused_and_no_points_have_dimension_0():
    x = sp.Symbol("x")
    message = "points of different dimensions [2, 3] cannot be stacked."
    with pytest.raises(LagrangeError, match=re.escape(message)):
        numerics.generate_points([sp.Matrix([x, 0]), sp.Matrix([x, 0, 1])], (x,), ())
    with pytest.raises(LagrangeError, match=re.escape(message)):
        numerics.generate_points([sp.Matrix([x, 0])], (x,), (), dimension=3)
    none = numerics.generate_points([], (x,), ())
    assert none.dimension == 0
    assert none.bind(())([0.1]).shape == (0, 0)


def test_a_spec_with_a_kinetic_energy_but_no_potential_has_no_energy_scale():
    x, v = sp.symbols("x v", real=True)
    spec = numerics.ModelSpec(
        M=sp.Matrix([[1]]),
        F=sp.Matrix([0]),
        q=(x,),
        qdot=(v,),
        parameters=(),
        names=("x",),
        solved=sp.Matrix([0]),
        kinetic=v**2 / 2,
    )
    model = numerics.generate(spec).bind(())
    assert "scale_many" not in model.functions
    with pytest.raises(LagrangeError, match="compiled without kinetic and potential energy"):
        model.energy_scale([1.0, 2.0])


def test_constraints_kept_by_multipliers_still_give_positions_and_only_they_a_rate():
    model = guided_particle().compile(GUIDED)
    a = GUIDED["a"]
    assert model.stabilisation is not None and model.stabilisation > 0
    assert np.allclose(model.positions([a, -0.3, 0.0, 0.0]), [[a, -0.3]], rtol=0, atol=1e-15)
    assert cat.simple_pendulum().compile(PENDULUM).stabilisation is None


# --- parameter values -----------------------------------------------------------------------


def test_a_system_without_parameters_takes_none_or_an_empty_dict_for_its_values():
    (x,) = coordinates("x")
    s = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=x**2 / 2)
    assert s.parameters == ()
    for values in (None, {}):
        assert s.compile(values).rhs(0.0, [1.0, 0.0]).tolist() == [0.0, -1.0]


def test_parameter_values_that_are_not_a_dict_given_twice_or_unknown_are_named():
    s = cat.simple_pendulum()
    message = "parameters must be a dict of numbers keyed by name, got [1.0, 1.0, 9.81]."
    with pytest.raises(ParameterError, match=re.escape(message)):
        s.compile([1.0, 1.0, 9.81])
    m = next(p for p in s.parameters if str(p) == "m")
    with pytest.raises(ParameterError, match=re.escape("parameter m is given twice.")):
        s.compile({**PENDULUM, m: 2.0})
    message = "unknown parameter(s) k; the parameters are g, l, m."
    with pytest.raises(ParameterError, match=re.escape(message)):
        s.compile({**PENDULUM, "k": 2.0})
    (x,) = coordinates("x")
    bare = System([Particle(1, sp.Matrix([x, 0]))], [x], potential=x**2 / 2)
    with pytest.raises(ParameterError, match=re.escape("the parameters are none.")):
        bare.compile({"k": 2.0})
