"""Lab 09's checks: every correct route passes, the usual mistakes fail with a hint that names them."""

import math

import control
import numpy as np
import pytest

from course_lib import models, sim
from course_lib.checks import CheckFailed, lab09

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


@pytest.mark.parametrize("system", [diagram(), models.rigid_joint()])
def test_task1_accepts_a_diagram_or_the_model(system, capsys):
    lab09.task1(system, U80)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [
    ((diagram(gravity_sign=-1.0), U80), "signs at the summing junction"),
    ((diagram(sine=lambda u: np.sin(np.radians(u))), U80), "gravity block"),
    ((diagram(output_sign=-1.0), U80), "other way"),
    ((control.tf([1.0], [J, B, M * G * L]), U80), "theta of joint_diagram"),          # linearized about 0
    ((diagram(), M * G * L * math.sin(80)), "radians"),
    ((diagram(), M * G * L), "exactly 90°"),
    ((diagram(), 40.0), "balance the gravity torque"),
    (("joint", U80), "python-control system"),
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
