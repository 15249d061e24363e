"""Lab 09's checks: every correct route passes, the usual mistakes fail with a hint that names them."""

import math

import control
import numpy as np
import pytest

from course_lib import models, sim
from course_lib.checks import CheckFailed, lab09
from course_lib.grading import as_graded
from course_lib.grading.export import MAX_CALLS

pytestmark = pytest.mark.unit

TASK = lab09.TASK
J, B, M, L, G = TASK.J, TASK.B, TASK.m, TASK.L, TASK.g


def diagram(J=J, B=B, gravity_sign=1.0, sine=np.sin, output_sign=1.0):
    inertia = control.nlsys(lambda t, x, u, p: np.array([x[1], (u[0] - u[1] - u[2]) / J]),
                            lambda t, x, u, p: x, states=["theta", "theta_dot"], inputs=["u", "tau_B", "tau_g"],
                            outputs=["theta", "theta_dot"], name="inertia")
    damping = control.nlsys(None, lambda t, x, u, p: B * u, inputs=["theta_dot"], outputs=["tau_B"], name="damping")
    gravity = control.nlsys(None, lambda t, x, u, p: gravity_sign * M * G * L * sine(u), inputs=["theta"],
                            outputs=["tau_g"], name="gravity")
    flip = control.nlsys(None, lambda t, x, u, p: output_sign * u, inputs=["theta"], outputs=["y"], name="out")
    return control.interconnect([inertia, damping, gravity, flip], inputs=["u"], outputs=["y"])


U80 = M * G * L * math.sin(math.radians(80))
T_SWING, TORQUE = TASK.t_swing, TASK.swing_torque()


def swing(system):
    """The student's route: ``control.input_output_response`` with its default tolerances."""
    return control.input_output_response(system, T_SWING, TORQUE, 0.0).outputs


def swing_rk4():
    """Another route: the equation itself, integrated by fixed-step RK4."""
    torque = lambda t: 0.5 * TASK.swing_peak * (1.0 - math.cos(math.pi * t))  # noqa: E731
    return sim.integrate_rk4(lambda t, x: [x[1], (torque(t) - B * x[1] - M * G * L * math.sin(x[0])) / J],
                             T_SWING, [0.0, 0.0], substeps=2)[0]


@pytest.mark.parametrize("theta_swing", [
    swing(diagram()), swing(models.rigid_joint()), swing_rk4(),
    sim.simulate_feedback(models.rigid_joint(), lambda t, x: 0.5 * TASK.swing_peak * (1 - np.cos(np.pi * t)),
                          T_SWING, [0.0, 0.0])[0][0],
    control.input_output_response(diagram(), T_SWING, TORQUE, 0.0).outputs.reshape(1, -1)])
def test_task1_accepts_the_diagram_simulated_by_any_route(theta_swing, capsys):
    lab09.task1(theta_swing, U80)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [
    ((swing(diagram(gravity_sign=-1.0)), U80), "signs at the summing junction"),
    ((swing(diagram(sine=lambda u: np.sin(np.radians(u)))), U80), "gravity block"),
    ((swing(diagram(output_sign=-1.0)), U80), "other way"),
    ((control.forced_response(control.tf([1.0], [J, B, M * G * L]), T_SWING, TORQUE).outputs, U80),
     "not a linearization"),                                                         # linearized about 0
    ((swing(diagram(J=2 * J)), U80), "1/J"),
    ((control.input_output_response(diagram(), T_SWING, TORQUE, 0.0).states, U80), "one signal"),
    ((swing(diagram())[:100], U80), "points"),
    ((swing(diagram()), M * G * L * math.sin(80)), "radians"),
    ((swing(diagram()), M * G * L), "exactly 90°"),
    ((swing(diagram()), 40.0), "balance the gravity torque"),
    (("joint", U80), "array of numbers"),
])
def test_task1_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        lab09.task1(*answer)


@pytest.mark.parametrize("answer", [(3.6, 1.2), (J * 36, 2 * 6 * J), (np.float64(3.6), np.array(1.2))])
def test_task2_accepts_the_gains(answer, capsys):
    lab09.task2(*answer)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [
    ((36.0, 1.2), "omega0² alone"),
    ((3.6, 12.0), "without the inertia"),
    ((3.6, 1.2 - B), "damping B subtracted"),
    ((3.6, 0.6), "compare J s²"),
    (("3.6", "x"), "K_D"),
])
def test_task2_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        lab09.task2(*answer)


def law_reference(t, x, m_model=M):
    theta_ref, rate, acceleration = TASK.reference(t)
    return (J * acceleration + B * rate + m_model * G * L * np.sin(theta_ref)
            + 3.6 * (theta_ref - x[0]) + 1.2 * (rate - x[1]))


def law_linearizing(t, x):
    """Feedback linearization: gravity and damping cancelled on the measured state."""
    theta_ref, rate, acceleration = TASK.reference(t)
    return (J * (acceleration + 12.0 * (rate - x[1]) + 36.0 * (theta_ref - x[0])) + B * x[1]
            + M * G * L * np.sin(x[0]))


@pytest.mark.parametrize("law", [law_reference, law_linearizing,
                                 lambda t, x: np.array([law_reference(t, x)])])
def test_task3_accepts_feedforward_or_feedback_linearization(law, capsys):
    lab09.task3(law)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("law, words", [
    (lambda t, x: law_reference(t, x) - M * G * L * np.sin(TASK.reference(t)[0]), "gravity feedforward"),
    (lambda t, x: law_reference(t, x) + 2.4 * (TASK.reference(t)[0] - x[0]), "gains"),
    (lambda t, x: law_reference(t, x) - M * G * L * np.sin(TASK.reference(t)[0])
     + M * G * L * np.sin(math.radians(1) * TASK.reference(t)[0]), "theta under law"),
    (lambda t, x: [1.0, 2.0], "one torque"),
    (lambda t: 0.0, "failed"),
    (3.0, "function"),
])
def test_task3_names_the_usual_mistakes(law, words):
    with pytest.raises(CheckFailed, match=words):
        lab09.task3(law)


def responses():
    heavy = models.rigid_joint(m=2 * M)
    updated = sim.simulate_feedback(heavy, lambda t, x: law_reference(t, x, 2 * M), TASK.t, [0.0, 0.0])[0][0]
    stale = sim.simulate_feedback(heavy, law_reference, TASK.t, [0.0, 0.0])[0][0]
    nominal = sim.simulate_feedback(models.rigid_joint(), law_reference, TASK.t, [0.0, 0.0])[0][0]
    return updated, stale, nominal


UPDATED, STALE, NOMINAL = responses()


def test_task4_accepts_the_responses(capsys):
    lab09.task4(UPDATED, STALE)
    lab09.task4(list(UPDATED), STALE.reshape(1, -1))
    assert capsys.readouterr().out.count("✅") == 2


@pytest.mark.parametrize("answer, words", [
    ((STALE, UPDATED), "swapped"),
    ((NOMINAL, STALE), "old mass: double m in the plant"),
    ((UPDATED, UPDATED), "keep the feedforward at the old"),
    ((UPDATED, NOMINAL), "theta_stale"),
    ((UPDATED[:100], STALE), "theta_updated"),
])
def test_task4_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        lab09.task4(*answer)


# -- every right answer earns its points once it has made the grader's trip as data ---------------

def test_every_check_passes_on_answers_as_the_grader_hands_them_over(capsys):
    as_graded(lab09.task1, swing(diagram()), U80)
    as_graded(lab09.task2, 3.6, 1.2)
    for law in (law_reference, law_linearizing):
        as_graded(lab09.task3, law)
    as_graded(lab09.task4, UPDATED, STALE)
    assert capsys.readouterr().out.count("✅") == 5


def test_task3_calls_the_law_at_fewer_inputs_than_the_grader_records():
    inputs = set()

    def counting(t, x):
        inputs.add((float(t), *map(float, x)))
        return law_reference(t, x)

    lab09.task3(counting)
    assert len(inputs) <= MAX_CALLS


def test_task3_still_names_a_mistake_after_the_trip():
    with pytest.raises(CheckFailed, match="gravity feedforward"):
        as_graded(lab09.task3, lambda t, x: law_reference(t, x) - M * G * L * np.sin(TASK.reference(t)[0]))


def test_task3_simulation_agrees_with_solve_ivp():
    from scipy.integrate import solve_ivp

    t = sim.time_grid(TASK.t_final, TASK.check_points)
    rhs = lambda time, x: [x[1], (law_reference(time, x) - B * x[1] - M * G * L * math.sin(x[0])) / J]  # noqa: E731
    exact = solve_ivp(rhs, (0.0, TASK.t_final), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12, max_step=0.01).y[0]
    assert np.max(np.abs(TASK.response(law_reference, t=t) - exact)) < math.radians(1e-3)
