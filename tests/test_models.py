"""The course's plants against the formulas of the slides and the report."""

import control
import numpy as np
import pytest

from course_lib import models


W = np.logspace(-2, 4, 25)


def response(system, input_=0, w=W):
    """Complex frequency response of one channel of ``system`` at ``w`` (rad/s)."""
    return system.frequency_response(w, squeeze=False).complex[0, input_]


def rational(num, den, w=W):
    """Value of the polynomial ratio num(s)/den(s) at s = j w."""
    s = 1j * w
    return np.polyval(num, s) / np.polyval(den, s)


def test_cruise_car_matches_first_order_ode():
    m, b = 1000.0, 400.0
    car = models.cruise_car(m=m, b=b)
    assert car.input_labels == ["tau", "R"] and car.output_labels == ["v"]
    assert car.state_labels == ["v"]
    # v/tau = 1/(m s + b), v/R = -1/(m s + b)
    np.testing.assert_allclose(response(car, 0), rational([1.0], [m, b]), rtol=1e-12)
    np.testing.assert_allclose(response(car, 1), rational([-1.0], [m, b]), rtol=1e-12)


@pytest.mark.parametrize("params", [
    {},
    {"R": 2.0, "L": 5e-3, "psi": 0.1, "B": 0.0, "J": 1e-3},
])
def test_dc_motor_speed_transfer_function(params):
    motor = models.dc_motor(**params)
    p = {"R": 1.0, "L": 2e-4, "psi": 0.04, "B": 1e-4, "J": 5e-5} | params
    # omega/u = psi / (L J s^2 + (J R + B L) s + B R + psi^2)   (slides, lecture ii)
    expected = rational([p["psi"]], [p["L"] * p["J"], p["J"] * p["R"] + p["B"] * p["L"],
                                     p["B"] * p["R"] + p["psi"] ** 2])
    np.testing.assert_allclose(response(motor), expected, rtol=1e-10)
    assert motor.state_labels == ["i", "omega"]
    assert motor.input_labels == ["u", "M_L"]


def test_dc_motor_outputs_and_states():
    position = models.dc_motor(output="position")
    assert position.state_labels == ["i", "omega", "phi"]
    assert position.output_labels == ["phi"]
    # phi = omega / s: the position model's dc behaviour is an integrator of the speed model.
    speed = models.dc_motor()
    np.testing.assert_allclose(response(position) / response(speed), 1.0 / (1j * W), rtol=1e-10)
    current = models.dc_motor(output="current")
    assert current.output_labels == ["i"]
    # Stalled rotor at dc: i = u / (R + psi^2 / B)
    np.testing.assert_allclose(control.dcgain(current)[0, 0], 1.0 / (1.0 + 0.04**2 / 1e-4), rtol=1e-10)


def test_dc_motor_load_torque_slows_the_motor():
    motor = models.dc_motor()
    gain = control.dcgain(motor)
    assert gain[0, 1] < 0 < gain[0, 0]


def test_flexible_joint_matches_equations_of_motion():
    m, M, d, D, K = 1.0, 0.5, 10.0, 1.0, 1000.0
    joint = models.flexible_joint(m=m, M=M, d=d, D=D, K=K)
    assert joint.state_labels == ["theta", "theta_dot", "q", "q_dot"]
    assert joint.output_labels == ["q"] and joint.input_labels == ["u"]
    # Laplace: (m s^2 + d s + K) theta = K q + u, (M s^2 + D s + K) q = K theta
    # => q/u = K / ((m s^2 + d s + K)(M s^2 + D s + K) - K^2)
    den = np.polysub(np.polymul([m, d, K], [M, D, K]), [K**2])
    np.testing.assert_allclose(response(joint), rational([K], den), rtol=1e-9)


def test_flexible_joint_rigid_limit():
    """With very high stiffness the joint moves like the lumped mass (m + M) s^2 + (d + D) s."""
    joint = models.flexible_joint(K=1e9)
    rigid = control.tf([1.0], [1.5, 11.0, 0.0])
    w = np.logspace(-1, 1, 5)
    np.testing.assert_allclose(response(joint, w=w), response(rigid, w=w), rtol=1e-4)


def test_elastic_joint_matches_report_equations():
    k, Bm, Jm, Bl, Jl = 0.8, 0.015, 4e-4, 0.0, 4e-4
    joint = models.elastic_joint()
    assert joint.state_labels == ["theta_l", "theta_l_dot", "theta_m", "theta_m_dot"]
    # (2.5): (Jl s^2 + Bl s + k) theta_l = k theta_m; (2.6): (Jm s^2 + Bm s + k) theta_m - k theta_l = u
    den = np.polysub(np.polymul([Jl, Bl, k], [Jm, Bm, k]), [k**2])
    np.testing.assert_allclose(response(joint), rational([k], den), rtol=1e-9)
    # The link equation is in the second row: theta_l'' = -k/Jl (theta_l - theta_m) - Bl/Jl theta_l'
    np.testing.assert_allclose(joint.A[1], [-k / Jl, -Bl / Jl, k / Jl, 0.0])
    np.testing.assert_allclose(joint.B[:, 0], [0.0, 0.0, 0.0, 1.0 / Jm])


def test_bath_tank_is_an_integrator():
    tank = models.bath_tank(A=2.0, rho=1000.0)
    np.testing.assert_allclose(tank.A, [[0.0]])
    np.testing.assert_allclose(tank.B, [[1.0 / 2000.0]])


@pytest.mark.parametrize("factory, kwargs, words", [
    (models.cruise_car, {"m": 0.0}, "m (mass)"),
    (models.cruise_car, {"m": -5.0}, "positive"),
    (models.cruise_car, {"b": -1.0}, "b (friction"),
    (models.cruise_car, {"m": float("nan")}, "finite"),
    (models.cruise_car, {"m": "heavy"}, "real number"),
    (models.dc_motor, {"L": 0.0}, "L (armature inductance)"),
    (models.dc_motor, {"J": float("inf")}, "finite"),
    (models.dc_motor, {"psi": -0.04}, "psi"),
    (models.dc_motor, {"B": -1e-4}, "zero or positive"),
    (models.dc_motor, {"output": "torque"}, "'speed', 'position', 'current'"),
    (models.flexible_joint, {"K": 0.0}, "K (joint stiffness)"),
    (models.flexible_joint, {"d": -1.0}, "d (drive-side damping)"),
    (models.flexible_joint, {"M": -0.5}, "M (load-side inertia)"),
    (models.elastic_joint, {"Jl": 0.0}, "Jl (link inertia)"),
    (models.elastic_joint, {"Bm": -0.1}, "Bm (motor damping)"),
    (models.bath_tank, {"A": 0.0}, "A (cross-section area)"),
])
def test_bad_parameters_raise_a_clear_value_error(factory, kwargs, words):
    with pytest.raises(ValueError, match=words.replace("(", r"\(").replace(")", r"\)")):
        factory(**kwargs)


@pytest.mark.parametrize("factory, kwargs", [
    (models.cruise_car, {"b": 0.0}),
    (models.dc_motor, {"B": 0.0}),
    (models.flexible_joint, {"d": 0.0, "D": 0.0}),
    (models.elastic_joint, {"Bm": 0.0, "Bl": 0.0}),
])
def test_zero_damping_is_allowed(factory, kwargs):
    assert factory(**kwargs).nstates >= 1
