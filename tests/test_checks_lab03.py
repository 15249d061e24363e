"""The checks of lab 03 accept every correct answer and explain the usual wrong ones."""

import control
import numpy as np
import pytest
import scipy.signal

from course_lib.checks import CheckFailed, lab03

T = np.linspace(0.0, lab03.TASK.t_final, 301)


def right_free(t, y0):
    return y0 * np.exp(-np.asarray(t) / 2.0)


def test_task1_accepts_the_time_domain_solution(capsys):
    lab03.task1(right_free, 1 - np.exp(-T / 2), T)
    assert capsys.readouterr().out.startswith("✅ Task 1")


@pytest.mark.parametrize("free, y_step, words", [
    (lambda t, y0: y0 * np.exp(-2.0 * t), 1 - np.exp(-T / 2), "which lambda"),
    (lambda t: np.exp(-t / 2), 1 - np.exp(-T / 2), "failed"),
    (right_free, 1 - np.exp(-2 * T), "y_step"),
    (right_free, np.exp(-T / 2), "y_step"),
    ("y0 e^(-t/2)", 1 - np.exp(-T / 2), "function"),
])
def test_task1_rejects_wrong_solutions(free, y_step, words, capsys):
    with pytest.raises(CheckFailed, match=words):
        lab03.task1(free, y_step, T)
    assert capsys.readouterr().out.startswith("❌ Task 1")


def test_task1_needs_five_time_constants():
    short = np.linspace(0.0, 5.0, 51)
    with pytest.raises(CheckFailed, match="at least 10 s"):
        lab03.task1(right_free, 1 - np.exp(-short / 2), short)


def test_task2_accepts_scipy_residue_and_hand_results(capsys):
    residues, poles, direct = scipy.signal.residue([1.0], [2.0, 1.0, 0.0])
    lab03.task2(residues, poles, direct)
    lab03.task2([-1.0, 1.0], [-0.5, 0.0])
    output = capsys.readouterr().out
    assert output.count("✅ Task 2") == 2 and "residue 1 at s = 0, residue -1 at s = -0.5" in output


@pytest.mark.parametrize("residues, poles, words", [
    ([1.0, -1.0], [0.0, -2.0], "poles of G"),
    ([1.0, -0.5], [0.0, -0.5], "do not add up"),
    ([1.0], [0.0, -0.5], "same length"),
    (["one", "two"], [0.0, -0.5], "numbers"),
])
def test_task2_rejects_wrong_partial_fractions(residues, poles, words):
    with pytest.raises(CheckFailed, match=words):
        lab03.task2(residues, poles)


def test_task3_accepts_formula_and_simulation(capsys):
    y_sim = control.step_response(lab03.TASK.system(), timepts=T).outputs
    lab03.task3(T, 1 - np.exp(-T / 2), y_sim)
    assert "agree to within 1e-9" in capsys.readouterr().out


@pytest.mark.parametrize("y_laplace, y_sim, words", [
    (1 - np.exp(-2 * T), 1 - np.exp(-T / 2), "y_laplace"),
    (1 - np.exp(-T / 2), 1 - np.exp(-(T + 0.1) / 2), "y_sim"),
])
def test_task3_rejects_wrong_signals(y_laplace, y_sim, words):
    with pytest.raises(CheckFailed, match=words):
        lab03.task3(T, y_laplace, y_sim)


def test_reference_solution_solves_the_ode():
    y = lab03._reference_solution(T, y0=1.5, step=2.0)
    derivative = np.gradient(y, T, edge_order=2)
    np.testing.assert_allclose(2 * derivative + y, 2.0, atol=2e-3)
    assert y[0] == pytest.approx(1.5)


def test_task2_works_without_direct_and_task3_accepts_solve_ivp_with_tight_tolerances():
    import scipy.integrate

    lab03.task2([1.0, -1.0], [0.0, -0.5])                  # by hand, no `direct`
    t = np.linspace(0.0, lab03.TASK.t_final, 301)
    y_laplace = 1.0 - np.exp(-t / 2.0)
    solution = scipy.integrate.solve_ivp(lambda _t, y: (1.0 - y) / 2.0, (0.0, t[-1]), [0.0], t_eval=t,
                                         rtol=1e-8, atol=1e-10)
    lab03.task3(t, y_laplace, solution.y[0])
    default = scipy.integrate.solve_ivp(lambda _t, y: (1.0 - y) / 2.0, (0.0, t[-1]), [0.0], t_eval=t)
    lab03.task3(t, y_laplace, default.y[0])                # default tolerances are close enough too


def test_task2_names_residues_read_over_the_non_monic_factor():
    # 1/s - 2/(2 s + 1) is right, but -2 is not the residue at -0.5: the term is -1/(s + 0.5).
    with pytest.raises(CheckFailed, match=r"numerators over the factors s and 2 s \+ 1.*\(r/a\)/\(s \+ b/a\)"):
        lab03.task2([1.0, -2.0], [0.0, -0.5])
    with pytest.raises(CheckFailed, match="do not add up"):
        lab03.task2([1.0, -3.0], [0.0, -0.5])


def test_task1_message_names_the_worst_point():
    with pytest.raises(CheckFailed, match=r"y_step at t = .* s is .*, the solution is .*: off by"):
        lab03.task1(right_free, 1 - np.exp(-T / 3), T)
