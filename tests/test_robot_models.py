"""The models of lecture ix (rigid joint, two-link arm, wall) and the fixed-step integrators."""

import math

import control
import numpy as np
import pytest
import scipy.integrate

from course_lib import models, sim

pytestmark = pytest.mark.unit


def test_rigid_joint_equations_and_signals():
    joint = models.rigid_joint()
    assert joint.state_labels == ["theta", "theta_dot"] and joint.input_labels == ["u"]
    assert joint.output_labels == ["theta"]
    x, u = np.array([0.7, -1.3]), np.array([2.0])
    expected = (2.0 - 0.05 * -1.3 - 5.0 * 9.8 * 1.0 * math.sin(0.7)) / 0.1
    assert np.allclose(joint.dynamics(0.0, x, u), [-1.3, expected])
    other = models.rigid_joint(J=0.3, B=0.2, m=2.0, L=0.5, g=9.81)
    assert np.isclose(other.dynamics(0.0, x, u)[1], (2.0 + 0.2 * 1.3 - 2.0 * 9.81 * 0.5 * math.sin(0.7)) / 0.3)
    # the equilibrium under the constant torque m g L sin(theta*) is theta*
    assert np.allclose(joint.dynamics(0.0, [np.radians(80), 0.0], [49.0 * np.sin(np.radians(80))]), 0.0)


@pytest.mark.parametrize("name, value", [("J", 0.0), ("m", -1.0), ("L", 0.0), ("g", 0.0), ("B", -0.1)])
def test_rigid_joint_rejects_bad_parameters(name, value):
    with pytest.raises(ValueError, match=f"^{name} "):
        models.rigid_joint(**{name: value})


def test_rigid_joint_linearization_is_the_jacobian():
    joint = models.rigid_joint()
    for theta in (0.0, np.pi / 2, np.pi):
        linear = control.linearize(joint, [theta, 0.0], [49.0 * np.sin(theta)])
        jacobian = np.array([[0.0, 1.0], [-49.0 * np.cos(theta) / 0.1, -0.05 / 0.1]])
        assert np.allclose(linear.A, jacobian, atol=1e-3)  # python-control differentiates numerically
        assert np.allclose(linear.B, [[0.0], [10.0]], atol=1e-6 * 1e3)


ARM = models.two_link_arm(m1=1.3, m2=0.8, l1=0.9, l2=0.7)


def test_arm_inertia_is_symmetric_positive_definite():
    for q2 in np.linspace(-3, 3, 13):
        H = ARM.H([0.3, q2])
        assert np.allclose(H, H.T) and np.all(np.linalg.eigvalsh(H) > 0)


def test_arm_H_dot_minus_2C_is_skew_symmetric():
    rng = np.random.default_rng(1)
    for _ in range(20):
        q, q_dot = rng.normal(size=2), rng.normal(size=2)
        N = ARM.H_dot(q, q_dot) - 2 * ARM.C(q, q_dot)
        assert np.allclose(N, -N.T)
        # H_dot is the derivative of H along the motion (central difference)
        step = 1e-6
        numeric = (ARM.H(q + step * q_dot) - ARM.H(q - step * q_dot)) / (2 * step)
        assert np.allclose(numeric, ARM.H_dot(q, q_dot), atol=1e-7)


def test_arm_gravity_is_the_gradient_of_the_potential():
    q, step = np.array([0.4, -0.9]), 1e-6
    gradient = [(ARM.potential_energy(q + step * e) - ARM.potential_energy(q - step * e)) / (2 * step)
                for e in np.eye(2)]
    assert np.allclose(gradient, ARM.tau_g(q), atol=1e-6)


def test_arm_conserves_energy_without_input():
    arm = ARM.system()
    t = np.linspace(0.0, 3.0, 301)
    x = sim.simulate_nonlinear(arm, t, [0.3, 0.5, 1.0, -2.0], u=[0.0, 0.0], rtol=1e-10, atol=1e-12)
    energy = [ARM.kinetic_energy(x[:2, k], x[2:, k]) + ARM.potential_energy(x[:2, k]) for k in range(t.size)]
    assert np.ptp(energy) < 1e-6 * max(1.0, abs(energy[0]))
    assert np.ptp(x[0]) > 0.5                     # it did move


def test_arm_holds_still_under_its_gravity_torques():
    q = np.array([0.2, 0.7])
    assert np.allclose(ARM.acceleration(q, [0.0, 0.0], ARM.tau_g(q)), 0.0)


def test_wall_pushes_only_when_compressed():
    wall = models.wall(K_e=1000.0, x_e=0.1, B_e=10.0)
    assert np.allclose(wall.force([0.0, 0.1, 0.15]), [0.0, 0.0, 50.0])
    assert float(wall.force(0.101, -5.0)) == 0.0                    # would pull: no force
    mass = models.contact_mass(M=2.0, environment=wall)
    assert np.allclose(mass.dynamics(0.0, [0.15, 0.0], [10.0]), [0.0, (10.0 - 50.0) / 2.0])
    with pytest.raises(ValueError, match="K_e"):
        models.wall(K_e=0.0)


# -- the integrators ------------------------------------------------------------------------

def _joint_under_pd(t, x):
    reference = math.radians(45) * min(t, 2.0)
    rate = math.radians(45) if t < 2.0 else 0.0
    u = 49.0 * math.sin(reference) + 0.05 * rate + 3.6 * (reference - x[0]) + 1.2 * (rate - x[1])
    return [x[1], (u - 0.05 * x[1] - 49.0 * math.sin(x[0])) / 0.1]


def test_rk4_matches_solve_ivp_on_the_joint_under_pd_and_feedforward():
    t = np.linspace(0.0, 4.0, 401)
    states = sim.integrate_rk4(_joint_under_pd, t, [0.0, 0.0])
    # the reference has a kink at 2 s: integrate both pieces apart, to tight tolerances
    first = scipy.integrate.solve_ivp(_joint_under_pd, (0.0, 2.0), [0.0, 0.0], method="DOP853",
                                      rtol=1e-12, atol=1e-12, dense_output=True)
    second = scipy.integrate.solve_ivp(_joint_under_pd, (2.0, 4.0), first.y[:, -1], method="DOP853",
                                       rtol=1e-12, atol=1e-12, dense_output=True)
    reference = np.where(t <= 2.0, first.sol(np.minimum(t, 2.0)), second.sol(np.maximum(t, 2.0)))
    assert np.max(np.abs(states[0] - reference[0])) < 1e-4          # rad, on the lab's 10 ms grid
    finer = sim.integrate_rk4(_joint_under_pd, t, [0.0, 0.0], substeps=4)
    assert np.max(np.abs(finer[0] - reference[0])) < 1e-6            # fourth order: 4x finer, 256x smaller


def test_rk4_stops_at_divergence():
    t = np.linspace(0.0, 10.0, 101)
    states = sim.integrate_rk4(lambda t, x: [x[0]], t, [1.0], bound=1e3)
    assert np.isnan(states[0, -1]) and np.all(np.isfinite(states[0, :60]))


def test_switched_simulation_matches_solve_ivp_against_a_wall():
    M, K_e, x_e, force = 1.0, 1e4, 0.05, 20.0
    free = (np.array([[0.0, 1.0], [0.0, -5.0]]), np.array([0.0, force]))
    contact = (np.array([[0.0, 1.0], [-K_e, -5.0]]), np.array([0.0, force + K_e * x_e]))
    t = np.linspace(0.0, 1.0, 2001)
    states, mode = sim.simulate_switched([free, contact], lambda x: int(x[0] > x_e), t, [0.0, 0.0])

    def rhs(_t, x):
        A, f = contact if x[0] > x_e else free
        return A @ x + f

    hit = lambda _t, x: x[0] - x_e
    exact = scipy.integrate.solve_ivp(rhs, (0.0, 1.0), [0.0, 0.0], t_eval=t, method="DOP853", rtol=1e-12,
                                      atol=1e-12, events=hit, max_step=1e-3)
    assert mode[0] == 0 and mode[-1] == 1
    # a switch waits for the next grid point: an error of the size of the penetration times omega dt
    penetration = np.max(exact.y[0]) - x_e
    assert np.max(np.abs(states[0] - exact.y[0])) < 0.05 * penetration
