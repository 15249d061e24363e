"""The elastic joint with gravity, its feedback linearization and its nonlinear observer (case study, section 5)."""


import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from course_lib import design, models, sim

pytestmark = pytest.mark.unit

ARM = design.ElasticArm()                                  # the report's values, M = 0.02 kg at l = 0.5 m
POLES = [-20.15 + 54.28j, -20.15 - 54.28j, -35.94, -58.69]  # the report's LQR poles
ALPHA = np.real(np.poly(POLES))
A, b, C = ARM.linear_matrices()
G = design.observer_gain(A, C, [-200.0] * 4)


def test_model_is_the_linear_joint_plus_gravity():
    joint = models.elastic_joint_gravity()
    linear = models.elastic_joint()
    rng = np.random.default_rng(1)
    for _ in range(5):
        x, u = rng.normal(size=4), rng.normal()
        gravity = np.array([0.0, -ARM.mgl * np.sin(x[0]) / ARM.Jl, 0.0, 0.0])
        expected = linear.A @ x + linear.B[:, 0] * u + gravity
        assert np.allclose(joint.dynamics(0.0, x, [u]), expected)
        assert np.allclose(ARM.dynamics(x, u), expected)


@pytest.mark.parametrize("n", [0, 1, 2, -1])
def test_equilibria_without_torque_are_multiples_of_pi(n):
    joint = models.elastic_joint_gravity()
    x = np.array([n * np.pi, 0.0, n * np.pi, 0.0])
    assert np.allclose(joint.dynamics(0.0, x, [0.0]), 0.0, atol=1e-9)
    assert not np.allclose(joint.dynamics(0.0, x + [0.1, 0, 0, 0], [0.0]), 0.0)


def test_linearization_at_the_hanging_position():
    joint = models.elastic_joint_gravity(M=0.02, l=0.5)
    linearized = joint.linearize(np.zeros(4), [0.0])
    expected = models.elastic_joint().A.copy()
    expected[1, 0] -= 0.02 * 9.8065 * 0.5 / 4e-4              # gravity stiffens the link side
    assert np.allclose(linearized.A, expected)
    assert np.allclose(linearized.B, models.elastic_joint().B)
    without_mass = models.elastic_joint_gravity(M=0.0).linearize(np.zeros(4), [0.0])
    assert np.allclose(without_mass.A, models.elastic_joint().A)


def test_model_rejects_a_negative_mass():
    with pytest.raises(ValueError, match="M \\(link mass\\)"):
        models.elastic_joint_gravity(M=-1.0)
    with pytest.raises(ValueError, match="Jl"):
        design.ElasticArm(Jl=0.0)


def test_link_coordinates_are_a_diffeomorphism_and_the_chain_of_integrators():
    arm = design.ElasticArm(Bl=0.01, M=0.05)
    rng = np.random.default_rng(2)
    for _ in range(10):
        x, u = rng.normal(size=4), rng.normal()
        z = arm.link_coordinates(x)
        assert np.allclose(arm.from_link_coordinates(z), x)
        # dz/dt by the chain rule (numerical Jacobian) is (z2, z3, z4, a(x) + u / beta)
        h = 1e-6
        jacobian = np.column_stack([(arm.link_coordinates(x + h * e) - arm.link_coordinates(x - h * e)) / (2 * h)
                                    for e in np.eye(4)])
        z_dot = jacobian @ arm.dynamics(x, u)
        assert np.allclose(z_dot, [z[1], z[2], z[3], arm.drift(x) + u / arm.beta], rtol=1e-5, atol=1e-3)


def test_linearizing_law_makes_the_closed_loop_exactly_linear_in_z():
    rhs = design.closed_loop_dynamics(ARM, ALPHA, G, r=1.0)
    t = np.linspace(0.0, 0.3, 301)
    solution = scipy.integrate.solve_ivp(rhs, (0, 0.3), np.zeros(8), t_eval=t, rtol=1e-10, atol=1e-12)
    z = np.array([ARM.link_coordinates(x) for x in solution.y[:4].T]).T
    A_z = np.vstack([np.eye(4)[1:], -ALPHA[1:][::-1]])      # companion form of alpha(s)
    b_z = np.array([[0.0], [0.0], [0.0], [ALPHA[-1]]])
    z_linear = sim.simulate(A_z, b_z, np.eye(4), np.zeros((4, 1)), t, np.ones(t.size))
    assert np.max(np.abs(z - z_linear)) < 1e-6 * np.max(np.abs(z_linear), axis=1).max()


def test_nonlinear_loop_recovers_the_linear_lqr_response():
    Q, R = np.diag([100, 0.1, 100, 0.1]), np.array([[100.0]])
    S = scipy.linalg.solve_continuous_are(A, b, Q, R)
    K = np.linalg.solve(R, b.T @ S)
    t = sim.time_grid(0.3, 601)
    linear = sim.simulate(A - b @ K, b * (K[0, 0] + K[0, 2]), C, [[0.0]], t, np.ones(t.size))[0]
    run = design.arm_response(ARM, np.real(np.poly(np.linalg.eigvals(A - b @ K))), G, t)
    assert np.max(np.abs(run.x[0] - linear)) < 1e-6


def test_observer_error_is_linear_whatever_the_mass():
    arm = design.ElasticArm(M=0.1)
    rhs = design.closed_loop_dynamics(arm, ALPHA, G, r=1.0)
    e0 = np.array([0.05, 0.0, 0.05, 0.0])
    t = np.linspace(0.0, 0.1, 101)
    solution = scipy.integrate.solve_ivp(rhs, (0, 0.1), np.concatenate([np.zeros(4), -e0]), t_eval=t,
                                         rtol=1e-10, atol=1e-12)
    error = solution.y[:4] - solution.y[4:]
    expected = np.array([scipy.linalg.expm((A - np.outer(G, C[0])) * s) @ e0 for s in t]).T
    assert np.max(np.abs(error - expected)) < 1e-7


@pytest.mark.parametrize("mass, error, limit", [(0.02, 0.05, None), (0.1, -0.05, 9.0), (0.0, 0.0, None)])
def test_fixed_step_integration_matches_solve_ivp(mass, error, limit):
    arm = design.ElasticArm(M=mass)
    e0 = np.array([error, 0.0, error, 0.0])
    t = sim.time_grid(0.3, 601)
    run = design.arm_response(arm, ALPHA, G, t, r=1.0, error0=e0, u_limit=limit)
    rhs = design.closed_loop_dynamics(arm, ALPHA, G, r=1.0, u_limit=limit)
    solution = scipy.integrate.solve_ivp(rhs, (0, 0.3), np.concatenate([np.zeros(4), -e0]), t_eval=t,
                                         rtol=1e-10, atol=1e-12, max_step=1e-4)
    assert np.max(np.abs(run.x - solution.y[:4])) < 1e-4
    assert np.max(np.abs(run.x_hat - solution.y[4:])) < 1e-4
    assert np.allclose(run.u, [rhs.torque(s) for s in solution.y.T], atol=1e-2)


def test_arm_response_validates_its_grid_and_coefficients():
    with pytest.raises(ValueError, match="equally spaced"):
        design.arm_response(ARM, ALPHA, G, [0.0, 0.1, 0.3])
    with pytest.raises(ValueError, match="a1..a4"):
        design.arm_response(ARM, [1.0, 2.0], G, sim.time_grid(0.1, 11))
