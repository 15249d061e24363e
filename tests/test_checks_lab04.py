"""Lab 04's checks: every correct route passes, the usual mistakes fail with a hint that names them."""

import control
import numpy as np
import pytest

from course_lib import models
from course_lib.checks import CheckFailed, lab04

TASK = lab04.TASK
m, M, d, D, K = TASK.m, TASK.M, TASK.d, TASK.D, TASK.K


def matrices(order="theta first", k_sign=1.0, divide=True, output="q", b_scale=1.0, swap_damping=False):
    """The joint's matrices with the states (theta, theta_dot, q, q_dot), or planted mistakes."""
    mm, MM = (m, M) if divide else (1.0, 1.0)
    dd, DD = (D, d) if swap_damping else (d, D)
    A = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-K / mm, -dd / mm, k_sign * K / mm, 0.0],
                  [0.0, 0.0, 0.0, 1.0],
                  [k_sign * K / MM, 0.0, -K / MM, -DD / MM]])
    B = b_scale * np.array([[0.0], [1.0 / m], [0.0], [0.0]])
    C = np.array([[0.0, 0.0, 1.0, 0.0]]) if output == "q" else np.array([[1.0, 0.0, 0.0, 0.0]])
    if order == "q first":                                   # states (q, q_dot, theta, theta_dot)
        P = np.eye(4)[[2, 3, 0, 1]]
        A, B, C = P @ A @ P.T, P @ B, C @ P.T
    return A, B, C, np.zeros((1, 1))


@pytest.mark.parametrize("answer", [
    matrices(),
    matrices(order="q first"),
    tuple(np.asarray(X).tolist() for X in matrices()),                   # nested lists
    (lambda s: (s.A, s.B, s.C, s.D))(models.flexible_joint()),           # the library's model
    (lambda s: (s.A, s.B, s.C, s.D))(control.ss(control.ss2tf(models.flexible_joint()))),  # another realization
    (matrices()[0], matrices()[1].ravel(), matrices()[2].ravel(), 0.0),  # flat B, C and a number for D
])
def test_task1_accepts_every_correct_realization(answer, capsys):
    lab04.task1(*answer)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [
    (matrices(k_sign=-1.0), "coupling terms"),       # q -> -q: the same poles, the response negated
    (matrices(divide=False), "not divided by the inertias"),
    (matrices(output="theta"), "load angle q"),
    (matrices(swap_damping=True), "dampings are swapped"),
    ((np.diag([-1.0, -2.0, -3.0, -4.0]), matrices()[1], matrices()[2], [[0.0]]), "each coefficient"),
    (matrices(b_scale=-1.0), "sign of u"),
    (matrices(b_scale=2.0), "u/m"),
    ((matrices()[0], matrices()[1], matrices()[2], [[1.0]]), "D should be 0"),
    ((np.eye(2), [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]]), "four states"),
    ((matrices()[0], matrices()[1], [[0.0, 1.0]], [[0.0]]), "C 1 x 4"),
    (("A", "B", "C", "D"), "arrays"),
])
def test_task1_names_the_usual_mistakes(answer, words, capsys):
    with pytest.raises(CheckFailed, match=words):
        lab04.task1(*answer)
    assert capsys.readouterr().out.startswith("❌")


def _speeds(t, step=1.0, damping_d=d):
    joint = models.flexible_joint(m=m, M=M, d=damping_d, D=D, K=K)
    speeds = control.ss(joint.A, joint.B, [[0, 1, 0, 0], [0, 0, 0, 1]], np.zeros((2, 1)))
    y = control.forced_response(speeds, timepts=t, inputs=np.full(t.size, step)).outputs
    return y[0], y[1]


def _euler(t):
    """A student's own forward-Euler discretization on a fine grid."""
    A, B, _, _ = matrices()
    x = np.zeros(4)
    out = np.empty((2, t.size))
    for k in range(t.size):
        out[:, k] = x[1], x[3]
        if k + 1 < t.size:
            x = x + (t[k + 1] - t[k]) * (A @ x + B[:, 0])
    return out


@pytest.mark.parametrize("t", [np.linspace(0.0, 1.0, 1001), np.linspace(0.0, 2.0, 801)])
def test_task2_accepts_any_simulator_on_a_fine_grid(t, capsys):
    lab04.task2(t, *_speeds(t))
    t_fine = np.linspace(0.0, 1.0, 20001)
    lab04.task2(t_fine, *_euler(t_fine))
    assert capsys.readouterr().out.count("✅") == 2


@pytest.mark.parametrize("make, words", [
    (lambda t: _speeds(t)[::-1], "swapped"),
    (lambda t: _speeds(t, step=2.0), "factor"),
    (lambda t: _speeds(t, damping_d=1.0), "differs"),
    (lambda t: (np.cumsum(_speeds(t)[0]) * (t[1] - t[0]), _speeds(t)[1]), "speed"),   # an angle, not a speed
])
def test_task2_names_the_usual_mistakes(make, words):
    t = np.linspace(0.0, 1.0, 1001)
    with pytest.raises(CheckFailed, match=words):
        lab04.task2(t, *make(t))


@pytest.mark.parametrize("t, words", [
    (np.linspace(0.0, 0.3, 301), "at least 0.8 s"),
    (np.linspace(0.1, 1.0, 301), "starting at 0"),
    (np.linspace(0.0, 1.0, 10), "at least 50 points"),
])
def test_task2_explains_a_grid_it_cannot_grade(t, words):
    with pytest.raises(CheckFailed, match=words):
        lab04.task2(t, np.zeros(t.size), np.zeros(t.size))
