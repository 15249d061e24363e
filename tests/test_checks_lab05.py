"""Lab 05's checks: every correct route passes, the usual mistakes fail with a hint that names them."""

import control
import numpy as np
import pytest

from course_lib import analysis
from course_lib.checks import CheckFailed, lab05

MOTOR = lab05.TASK.motor()
R, L, PSI, B, J = lab05.TASK.R, lab05.TASK.L, lab05.TASK.psi, lab05.TASK.B, lab05.TASK.J


def by_hand(kind):
    """The canonical forms as a student writes them from G(s) = psi / (L J s^2 + (R J + B L) s + R B + psi^2)."""
    den = np.array([L * J, R * J + B * L, R * B + PSI**2])
    a1, a0, b0 = den[1] / den[0], den[2] / den[0], PSI / den[0]
    A_c, b_c, c_c = np.array([[0.0, 1.0], [-a0, -a1]]), np.array([[0.0], [1.0]]), np.array([[b0, 0.0]])
    if kind == "controllable":
        return A_c, b_c, c_c, np.zeros((1, 1))
    return A_c.T, c_c.T, b_c.T, np.zeros((1, 1))


@pytest.mark.parametrize("answer", [
    (MOTOR.A, MOTOR.B, MOTOR.C, MOTOR.D),
    (MOTOR.A[::-1, ::-1], MOTOR.B[::-1], MOTOR.C[:, ::-1], 0.0),            # states (omega, i)
    tuple(np.asarray(X).tolist() for X in (MOTOR.A, MOTOR.B, MOTOR.C, MOTOR.D)),
    (lambda s: (s.A, s.B, s.C, s.D))(control.ss(control.ss2tf(MOTOR))),
])
def test_task1_accepts_any_realization(answer, capsys):
    lab05.task1(*answer)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [
    ((MOTOR.A, MOTOR.B, [[1.0, 0.0]], 0.0), "another transfer function"),              # output i
    ((MOTOR.A, 2 * MOTOR.B, MOTOR.C, 0.0), "not its gain"),
    ((MOTOR.A.T, MOTOR.B, MOTOR.C, 0.0), "coupling terms of A"),                      # A transposed
    ((np.array([[-R / L, PSI / L], [PSI / J, -B / J]]), MOTOR.B, MOTOR.C, 0.0), "eigenvalues"),   # back-EMF sign
    ((MOTOR.A, MOTOR.B, MOTOR.C, [[1.0]]), "D should be 0"),
    ((np.eye(3), MOTOR.B, MOTOR.C, 0.0), "2 states"),
])
def test_task1_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        lab05.task1(*answer)


@pytest.mark.parametrize("answer", [
    by_hand("controllable"),
    (lambda f: (f.A, f.B, f.C, f.D))(analysis.controllable_form(MOTOR.A, MOTOR.B, MOTOR.C, MOTOR.D)),
    (lambda s: (s.A, s.B, s.C, s.D))(control.canonical_form(MOTOR, "reachable")[0]),
])
def test_task2_accepts_both_conventions_and_any_route(answer, capsys):
    lab05.task2(*answer)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer", [
    by_hand("observable"),
    (lambda f: (f.A, f.B, f.C, f.D))(analysis.observable_form(MOTOR.A, MOTOR.B, MOTOR.C, MOTOR.D)),
    (lambda s: (s.A, s.B, s.C, s.D))(control.canonical_form(MOTOR, "observable")[0]),
])
def test_task3_accepts_both_conventions_and_any_route(answer, capsys):
    lab05.task3(*answer)
    assert capsys.readouterr().out.startswith("✅")


def test_forms_are_told_apart():
    with pytest.raises(CheckFailed, match="not in the observable canonical form"):
        lab05.task3(*by_hand("controllable"))
    with pytest.raises(CheckFailed, match="not in the controllable canonical form"):
        lab05.task2(*by_hand("observable"))
    with pytest.raises(CheckFailed, match="not in the controllable canonical form"):
        lab05.task2(MOTOR.A, MOTOR.B, MOTOR.C, MOTOR.D)                       # right system, no form
    A_c, b_c, c_c, d_c = by_hand("controllable")
    with pytest.raises(CheckFailed, match="not its gain"):
        lab05.task2(A_c, b_c, c_c * 2.0, d_c)                                  # numerator twice
    A_wrong = A_c.copy()
    A_wrong[1] = A_wrong[1][::-1]                                                # -a1, -a0 swapped
    with pytest.raises(CheckFailed, match="eigenvalues"):
        lab05.task2(A_wrong, b_c, c_c, d_c)


def test_task4_checks_the_parts_and_the_eigenvalues(capsys):
    parts = analysis.kalman_decomposition(MOTOR.A, MOTOR.B, MOTOR.C)
    eigenvalues = np.linalg.eigvals(MOTOR.A)
    lab05.task4(parts.A, parts.B, parts.C, parts.sizes, eigenvalues)
    lab05.task4(MOTOR.A, MOTOR.B, MOTOR.C, [2, 0, 0, 0], list(eigenvalues[::-1]))   # the motor is minimal already
    assert capsys.readouterr().out.count("✅") == 2
    with pytest.raises(CheckFailed, match="other sizes"):
        lab05.task4(parts.A, parts.B, parts.C, (1, 1, 0, 0), eigenvalues)
    with pytest.raises(CheckFailed, match="add up"):
        lab05.task4(parts.A, parts.B, parts.C, (2, 0, 0), eigenvalues)
    with pytest.raises(CheckFailed, match="the two eigenvalues"):
        lab05.task4(parts.A, parts.B, parts.C, parts.sizes, np.roots([1.0, 5002.0]))
    with pytest.raises(CheckFailed, match="eigenvalues should be those of the motor"):
        lab05.task4(parts.A, parts.B, parts.C, parts.sizes, np.linalg.eigvals(control.ctrb(MOTOR.A, MOTOR.B)))
    with pytest.raises(CheckFailed, match="whole numbers"):
        lab05.task4(parts.A, parts.B, parts.C, "CO", eigenvalues)
    with pytest.raises(CheckFailed, match="whole numbers"):
        lab05.task4(parts.A, parts.B, parts.C, "2000", eigenvalues)
    with pytest.raises(CheckFailed, match="whole numbers"):
        lab05.task4(parts.A, parts.B, parts.C, (2.4, 0, 0, 0.3), eigenvalues)
    lab05.task4(parts.A, parts.B, parts.C, parts.sizes, [-34.22, -4968.0])          # rounded by hand
    with pytest.raises(CheckFailed, match="section 4"):
        lab05.task2(*by_hand("observable"))
