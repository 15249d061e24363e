"""Loop assembly, controllers, simulation and analysis against python-control's own routines."""

import control
import numpy as np
import pytest

from course_lib import analysis, design, loops, models, sim


def interconnected(plant, controller, control_input, disturbance_input, output):
    """The same loop built the Simulink way, with named blocks and a summing junction."""
    c = control.ss(controller.A, controller.B, controller.C, controller.D,
                   inputs="e", outputs=control_input, name="C")
    sum_block = control.summing_junction(inputs=["r", f"-{output}"], output="e")
    return control.interconnect([plant, c, sum_block], inputs=["r", disturbance_input],
                                outputs=[output, control_input, "e"])


@pytest.mark.parametrize("plant, controller, u, d, y", [
    (models.cruise_car(), design.pid(1200.0, 800.0), "tau", "R", "v"),
    (models.cruise_car(), design.pid(500.0), "tau", "R", "v"),
    (models.dc_motor(), design.pid(0.5, 20.0, 1e-3, Tf=1e-3), "u", "M_L", "omega"),
    (models.dc_motor(output="position"), design.pid(2.0, 0.0, 0.05, Tf=1e-3), "u", "M_L", "phi"),
])
def test_close_loop_equals_interconnect(plant, controller, u, d, y):
    ours = loops.close_loop(plant, controller, control_input=u, disturbance_input=d, output=y)
    reference = interconnected(plant, controller, u, d, y)
    np.testing.assert_allclose(np.sort_complex(ours.poles()), np.sort_complex(reference.poles()),
                               rtol=1e-7, atol=1e-9)
    w = np.logspace(-2, 4, 30)
    np.testing.assert_allclose(ours.to_statespace().frequency_response(w).complex,
                               reference.frequency_response(w).complex, rtol=1e-7, atol=1e-12)
    if ours.is_stable():
        np.testing.assert_allclose(ours.dc_gain(), control.dcgain(reference), rtol=1e-8, atol=1e-12)


def test_close_loop_with_plant_feedthrough_matches_feedback():
    plant = control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.5]], inputs="u", outputs="y")
    controller = design.pid(2.0, 1.0)
    ours = loops.close_loop(plant, controller).to_statespace()
    reference = control.feedback(plant * controller, 1)
    w = np.logspace(-2, 2, 9)
    np.testing.assert_allclose(ours.frequency_response(w, squeeze=False).complex[0, 0],
                               reference.frequency_response(w).complex, rtol=1e-10)


def test_ill_posed_loop_is_refused():
    plant = control.ss([[-1.0]], [[1.0]], [[1.0]], [[1.0]])
    with pytest.raises(ValueError, match="ill-posed"):
        loops.close_loop(plant, design.pid(-1.0))


def test_unknown_signal_names_are_explained():
    with pytest.raises(ValueError, match="no input named 'force'.*'tau', 'R'"):
        loops.close_loop(models.cruise_car(), design.pid(1.0), control_input="force")


def test_loop_transfer_is_series_of_controller_and_plant():
    plant, controller = models.dc_motor(), design.pid(0.5, 20.0)
    ours = loops.loop_transfer(plant, controller, control_input="u")
    reference = control.series(controller, plant[0, 0])
    w = np.logspace(-1, 4, 20)
    np.testing.assert_allclose(ours.frequency_response(w).complex, reference.frequency_response(w).complex,
                               rtol=1e-9)


@pytest.mark.parametrize("gains, states", [
    ({"Kp": 2.0}, []),
    ({"Kp": 2.0, "Ki": 3.0}, ["x_i"]),
    ({"Kp": 2.0, "Kd": 0.5, "Tf": 0.01}, ["x_f"]),
    ({"Kp": 2.0, "Ki": 3.0, "Kd": 0.5, "Tf": 0.01}, ["x_i", "x_f"]),
])
def test_pid_matches_its_transfer_function(gains, states):
    controller = design.pid(**gains)
    assert controller.state_labels == states
    s = control.tf("s")
    Kp, Ki, Kd, Tf = (gains.get(k, 0.0) for k in ("Kp", "Ki", "Kd", "Tf"))
    reference = control.tf([Kp], [1.0]) + (Ki / s if Ki else 0) + (Kd * s / (Tf * s + 1) if Kd else 0)
    w = np.logspace(-2, 3, 12)
    np.testing.assert_allclose(controller.frequency_response(w).complex,
                               control.tf(reference).frequency_response(w).complex, rtol=1e-10)


def test_pid_needs_a_filter_for_the_derivative():
    with pytest.raises(ValueError, match="Tf"):
        design.pid(1.0, Kd=0.1)
    with pytest.raises(ValueError, match="Tf"):
        design.pid(1.0, Kd=0.1, Tf=0.0)
    with pytest.raises(ValueError, match="Kp"):
        design.pid(float("nan"))


def test_simulate_matches_forced_response_for_piecewise_constant_input():
    loop = loops.close_loop(models.cruise_car(), design.pid(1200.0, 800.0),
                            control_input="tau", disturbance_input="R").to_statespace()
    t = sim.time_grid(60.0, 601)
    u = np.vstack([sim.step_input(t, 20.0), sim.step_input(t, 15000.0, at=30.0)])
    ours = sim.simulate(loop.A, loop.B, loop.C, loop.D, t, u)
    # forced_response interpolates inputs linearly; both are exact for inputs that only jump at t = 0
    reference = control.forced_response(loop, timepts=t, inputs=np.vstack([u[0], np.zeros_like(t)]))
    ours_no_road = sim.simulate(loop.A, loop.B, loop.C, loop.D, t, np.vstack([u[0], np.zeros_like(t)]))
    np.testing.assert_allclose(ours_no_road, reference.outputs, rtol=1e-8, atol=1e-8)
    # and the response to the road force is the step response delayed by 30 s
    step = control.forced_response(loop, timepts=t, inputs=np.vstack([np.zeros_like(t), np.full_like(t, 15000.0)]))
    late = t >= 30.0
    np.testing.assert_allclose(ours[:, late] - ours_no_road[:, late], step.outputs[:, :late.sum()],
                               rtol=1e-8, atol=1e-6)


def test_simulate_stops_cleanly_when_diverging():
    t = sim.time_grid(100.0, 201)
    with np.errstate(all="raise"):
        y = sim.simulate([[1.0]], [[1.0]], [[1.0]], [[0.0]], t, np.ones_like(t))
    assert np.isnan(y[0, -1]) and np.all(np.isfinite(y[0, :10]))


def test_simulate_rejects_bad_grids_and_inputs():
    with pytest.raises(ValueError, match="uniform"):
        sim.simulate([[-1.0]], [[1.0]], [[1.0]], [[0.0]], [0.0, 1.0, 3.0], [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="shape"):
        sim.simulate([[-1.0]], [[1.0]], [[1.0]], [[0.0]], [0.0, 1.0, 2.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="t_final"):
        sim.time_grid(-1.0)


def test_step_metrics_agree_with_step_info():
    system = control.tf([4.0], [1.0, 1.2, 4.0])
    t = np.linspace(0, 20, 2001)
    response = control.step_response(system, t)
    ours = analysis.step_metrics(t, response.outputs, final_value=1.0)
    info = control.step_info(system, timepts=t)
    assert ours.overshoot == pytest.approx(info["Overshoot"], rel=1e-3)
    assert ours.settling_time == pytest.approx(info["SettlingTime"], rel=1e-2)
    assert ours.rise_time == pytest.approx(info["RiseTime"], rel=1e-2)


def test_step_metrics_report_unsettled_responses():
    t = np.linspace(0, 1, 101)
    y = 1 - np.exp(-t)             # far from its final value 1 at t = 1
    metrics = analysis.step_metrics(t, y, final_value=1.0, reference=2.0)
    assert np.isnan(metrics.settling_time)
    assert metrics.steady_state_error == 1.0


def test_frequency_response_matches_python_control():
    motor = models.dc_motor()
    w = np.logspace(0, 5, 50)
    ours = analysis.frequency_response(motor.A, motor.B[:, 0], motor.C, motor.D[0, 0], w)
    np.testing.assert_allclose(ours, motor.frequency_response(w, squeeze=False).complex[0, 0], rtol=1e-10)


def test_margins_and_stability():
    loop = control.tf([10.0], [1.0, 3.0, 3.0, 1.0])    # 10 / (s + 1)^3
    margins = analysis.loop_margins(loop)
    assert margins.gain_margin == pytest.approx(0.8)  # the phase crosses -180 deg at sqrt(3), |L| = 10/8
    assert not analysis.is_stable(control.feedback(loop, 1))
    assert analysis.is_stable([-1.0, -2 + 3j, -2 - 3j])
    assert not analysis.is_stable([0.0, -1.0])


def test_frequency_response_is_nan_exactly_at_a_pole_and_right_elsewhere():
    A, B, C, D = [[0.0, 1.0], [-4.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]]   # 1/(s^2 + 4)
    w = np.array([1.0, 2.0, 3.0])
    response = analysis.frequency_response(A, B, C, D, w)
    assert np.isnan(response[1])
    np.testing.assert_allclose(response[[0, 2]], 1.0 / (4.0 - w[[0, 2]] ** 2))


@pytest.mark.parametrize("window, first_phase", [((-180.0, 180.0), 90.0), ((-360.0, 0.0), -270.0)])
def test_magnitude_phase_puts_the_first_phase_in_its_window(window, first_phase):
    w = np.logspace(-2, 2, 50)
    response = 1.0 / (1j * w) ** 3 * (1 + 0j)          # -270 deg, i.e. +90 deg: depends on the window
    magnitude_db, phase_deg = analysis.magnitude_phase(response, phase_window=window)
    np.testing.assert_allclose(phase_deg, first_phase)
    np.testing.assert_allclose(magnitude_db, -60.0 * np.log10(w))


def test_magnitude_phase_clips_a_zero_of_the_response():
    magnitude_db, _ = analysis.magnitude_phase([0.0 + 0j, 1.0 + 0j])
    assert magnitude_db[0] == -200.0 and magnitude_db[1] == 0.0


def test_an_undamped_resonance_lags_by_180_degrees():
    w = np.array([1.0, 3.0])
    _, phase_deg = analysis.magnitude_phase(4.0 / (4.0 - w**2) + 0j)      # 4/(s^2 + 4) at s = j w
    np.testing.assert_allclose(phase_deg, [0.0, -180.0])
