"""Library support of lab 02: the nonlinear and application models, nonlinear simulation."""

import warnings

import control
import numpy as np
import pytest

from course_lib import models, sim

W = np.logspace(-1, 4, 30)


def response(system, w=W, output=0, input_=0):
    return system.frequency_response(w, squeeze=False).complex[output, input_]


# -- models -------------------------------------------------------------------------------

def test_pendulum_equations_and_linearization():
    pendulum = models.pendulum(l=0.5, k_over_m=0.3, g=9.81)
    assert pendulum.state_labels == ["theta", "theta_dot"] and pendulum.input_labels == ["u"]
    x, u = np.array([0.7, -1.2]), 0.4
    expected = [-1.2, -9.81 / 0.5 * np.sin(0.7) - 0.3 * -1.2 + 0.4]
    np.testing.assert_allclose(pendulum.dynamics(0.0, x, [u]), expected, rtol=1e-12)
    # Example 7: A = [[0, 1], [-w0^2 cos(theta_o), -k/m]], B = [0, 1]
    for theta_o in (0.0, np.pi):
        linear = control.linearize(pendulum, [theta_o, 0.0], [0.0])
        np.testing.assert_allclose(linear.A, [[0, 1], [-9.81 / 0.5 * np.cos(theta_o), -0.3]], atol=1e-5)
        np.testing.assert_allclose(linear.B, [[0], [1]], atol=1e-9)


@pytest.mark.parametrize("kwargs, words", [
    ({"l": 0.0}, "l \\(pendulum length\\)"), ({"k_over_m": -1.0}, "k_over_m"), ({"g": -9.81}, "g "),
])
def test_pendulum_rejects_bad_parameters(kwargs, words):
    with pytest.raises(ValueError, match=words):
        models.pendulum(**kwargs)


def test_compliant_joint_solves_its_equations():
    m, d, M, D, K, G = 1.2, 3.0, 0.7, 0.5, 400.0, 4.0
    joint = models.compliant_joint(m=m, d=d, M=M, D=D, K=K, G=G)
    assert joint.state_labels == ["q", "q_dot", "theta", "theta_dot"]
    assert joint.output_labels == ["q", "theta"]
    for s in 1j * W:
        # Laplace transform of the slides' two equations, solved for (q, theta) with u = 1
        matrix = np.array([[m * s**2 + d * s + K + G * s, -(K + G * s)],
                           [-(K + G * s), M * s**2 + D * s + K + G * s]])
        q, theta = np.linalg.solve(matrix, [1.0, 0.0])
        got = joint.frequency_response([abs(s)], squeeze=False).complex[:, 0, 0]
        np.testing.assert_allclose(got, [q, theta], rtol=1e-9)


def test_compliant_joint_without_joint_damping_is_the_flexible_joint():
    ours = models.compliant_joint(G=0.0)
    flexible = models.flexible_joint()
    # Both order the states driven side first: (q, q_dot, theta, theta_dot) and (theta, theta_dot, q, q_dot).
    np.testing.assert_array_equal(ours.A, flexible.A)
    np.testing.assert_array_equal(ours.B, flexible.B)
    np.testing.assert_allclose(response(ours, output=1), response(flexible), rtol=1e-10)


def test_hydraulic_cylinder_matches_the_slides_transfer_function():
    p = dict(A=3e-3, kq=8e-4, kqp=5e-12, beta=1.2e9, V0=2e-3, m=800.0, alpha=3000.0)
    cylinder = models.hydraulic_cylinder(**p)
    assert cylinder.state_labels == ["x", "x_dot", "p"] and cylinder.input_labels == ["v"]
    A, kq, kqp, beta, V0, m, alpha = (p[k] for k in ("A", "kq", "kqp", "beta", "V0", "m", "alpha"))
    num = [4 * A * kq * beta]
    den = [m * V0, V0 * alpha + 4 * kqp * beta * m, 4 * A**2 * beta + 4 * kqp * alpha * beta, 0.0]
    s = 1j * W
    np.testing.assert_allclose(response(cylinder), np.polyval(num, s) / np.polyval(den, s), rtol=1e-10)


def test_hydraulic_defaults_are_a_lightly_damped_resonance_near_210_rad_s():
    poles = models.hydraulic_cylinder().poles()
    resonance = poles[np.argmax(poles.imag)]
    assert 200 < abs(resonance) < 220
    assert 0.02 < -resonance.real / abs(resonance) < 0.08
    assert np.min(np.abs(poles)) < 1e-9          # the integrator from speed to stroke


def test_nonlinear_cylinder_linearizes_to_the_lumped_model():
    P_S, K, C_L, E = 1e7, 2.236e-7, 2e-12, 1.4e9
    nonlinear = models.hydraulic_cylinder_nonlinear(P_S=P_S, K=K, C_L=C_L, E=E)
    # A step of 0.01 keeps the finite differences clear of the rounding of pressures near 5e6 Pa.
    linear = control.linearize(nonlinear, [0.0, 0.0, P_S / 2, P_S / 2], [0.0, 0.0], eps=1e-2)
    lumped = models.hydraulic_cylinder(kq=K * np.sqrt(P_S / 2), kqp=C_L, beta=E, V0=1e-3)
    w = np.logspace(0.5, 3.5, 20)
    np.testing.assert_allclose(response(linear, w), response(lumped, w), rtol=1e-6)


def test_nonlinear_cylinder_orifices_follow_the_spool():
    cylinder = models.hydraulic_cylinder_nonlinear()
    at_rest = [0.0, 0.0, 5e6, 5e6]
    assert np.allclose(cylinder.dynamics(0.0, at_rest, [0.0, 0.0]), 0.0)
    opening = cylinder.dynamics(0.0, at_rest, [0.5, 0.0])
    closing = cylinder.dynamics(0.0, at_rest, [-0.5, 0.0])
    assert opening[2] > 0 > opening[3]           # z > 0: oil into A, out of B
    assert closing[2] < 0 < closing[3]
    t = np.linspace(0.0, 0.2, 101)
    states = sim.simulate_nonlinear(cylinder, t, at_rest, u=[0.2, 0.0])
    assert states[0, -1] > 0 and np.all(np.isfinite(states))


def test_nonlinear_cylinder_rejects_supply_below_tank():
    with pytest.raises(ValueError, match="P_S"):
        models.hydraulic_cylinder_nonlinear(P_S=1e5, P_T=2e5)


def test_rigid_and_flexible_velocity_models():
    m, M, d, D, K = 1.0, 0.5, 10.0, 1.0, 1000.0
    s = 1j * W
    np.testing.assert_allclose(response(models.rigid_joint_velocity(m, M, d, D)), 1 / ((m + M) * s + d + D),
                               rtol=1e-12)
    velocity = models.flexible_joint_velocity(m, M, d, D, K)
    assert velocity.output_labels == ["q_dot", "theta_dot"]
    position = models.flexible_joint(m, M, d, D, K)             # output q
    np.testing.assert_allclose(response(velocity), s * response(position), rtol=1e-9)
    # theta_dot: the drive side, m s^2 theta = u - d s theta - K (theta - q)
    drive = control.ss(position.A, position.B, [[0.0, 1.0, 0.0, 0.0]], [[0.0]])
    np.testing.assert_allclose(response(velocity, output=1), response(drive), rtol=1e-9)
    assert np.all(velocity.poles().real < 0)   # no integrator: the velocities settle


def test_stiff_flexible_joint_approaches_the_rigid_one():
    w = np.logspace(-1, 1, 10)
    rigid = response(models.rigid_joint_velocity(), w)
    stiff = response(models.flexible_joint_velocity(K=1e7), w)
    np.testing.assert_allclose(stiff, rigid, rtol=1e-4)


# -- nonlinear simulation -----------------------------------------------------------------

def linear_as_nlsys(A, B):
    A, B = np.asarray(A, float), np.asarray(B, float)
    return control.nlsys(lambda t, x, u, p: A @ x + B @ u, None, states=A.shape[0], inputs=B.shape[1],
                         outputs=A.shape[0])


def test_simulate_nonlinear_matches_linear_simulation():
    A, B = [[0.0, 1.0], [-4.0, -0.6]], [[0.0], [1.0]]
    t = sim.time_grid(10.0, 501)
    states = sim.simulate_nonlinear(linear_as_nlsys(A, B), t, [0.5, 0.0], u=1.0)
    expected = sim.simulate(A, B, np.eye(2), np.zeros((2, 1)), t, np.ones(t.size), x0=[0.5, 0.0])
    np.testing.assert_allclose(states, expected, atol=1e-7)


def test_simulate_nonlinear_small_pendulum_swing_is_harmonic():
    t = np.linspace(0.0, 5.0, 201)
    theta = sim.simulate_nonlinear(models.pendulum(), t, [1e-4, 0.0])[0]
    np.testing.assert_allclose(theta, 1e-4 * np.cos(np.sqrt(9.81) * t), atol=1e-9)


def test_simulate_nonlinear_also_runs_state_space_models():
    system = control.ss([[-2.0]], [[2.0]], [[1.0]], [[0.0]])
    t = np.linspace(0.0, 3.0, 61)
    np.testing.assert_allclose(sim.simulate_nonlinear(system, t, [0.0], u=1.0)[0], 1 - np.exp(-2 * t), atol=1e-8)


def test_simulate_nonlinear_takes_an_input_function():
    system = linear_as_nlsys([[-1.0]], [[1.0]])
    t = np.linspace(0.0, 4.0, 81)
    x = sim.simulate_nonlinear(system, t, [0.0], u=lambda time: np.sin(time))[0]
    exact = (np.sin(t) - np.cos(t) + np.exp(-t)) / 2
    np.testing.assert_allclose(x, exact, atol=1e-8)


def test_simulate_nonlinear_stops_at_divergence_without_warnings():
    blow_up = control.nlsys(lambda t, x, u, p: x**2, None, states=1, inputs=1, outputs=1)
    t = np.linspace(0.0, 2.0, 101)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        x = sim.simulate_nonlinear(blow_up, t, [1.0])[0]       # x = 1/(1 - t): infinite at t = 1
    assert np.all(np.isfinite(x[t < 0.9])) and np.all(np.isnan(x[t > 1.0]))


@pytest.mark.parametrize("arguments, words", [
    ((lambda t, x, u: -x, [0.0, 1.0], [0.0]), "NonlinearIOSystem"),
    ((models.pendulum(), [0.0, 1.0], [0.0]), "2 finite initial values"),
    ((models.pendulum(), [1.0, 0.0], [0.0, 0.0]), "increasing"),
])
def test_simulate_nonlinear_explains_bad_arguments(arguments, words):
    with pytest.raises(ValueError, match=words):
        sim.simulate_nonlinear(*arguments)
