"""The checks of lab 01 accept every correct answer and explain the usual wrong ones."""

import numpy as np
import pytest

from course_lib import checks, sim
from course_lib.checks import lab01

TASK = lab01.TASK
T = np.linspace(0.0, TASK.t_final, 601)


def simulate_car(Kp, Ki, t=T, road=True, sign=+1.0):
    """The task's loop simulated by hand with the course's own ZOH simulator (a second way)."""
    loop = lab01.reference_loop(Kp, Ki)
    inputs = TASK.inputs(t, with_road_force=road)
    inputs[1] *= sign
    if not np.allclose(np.diff(t), t[1] - t[0]):
        raise ValueError("uniform grids only")
    return sim.simulate(loop.A, loop.B, loop.C, loop.D, t, inputs)[0]


def expect_failure(function, *args, words):
    with pytest.raises(checks.CheckFailed, match=words):
        function(*args)


def test_task1_accepts_a_good_pi_design(capsys):
    lab01.task1(1600.0, 1000.0, T, simulate_car(1600.0, 1000.0))
    assert capsys.readouterr().out.startswith("✅ Task 1")


def test_task1_accepts_another_grid_and_another_good_design():
    t = np.linspace(0.0, 80.0, 1601)
    lab01.task1(3000.0, 2500.0, t, simulate_car(3000.0, 2500.0, t))


@pytest.mark.parametrize("Kp, Ki, words", [
    (1600.0, 0.0, "integral gain"),
    (-800.0, 1000.0, "unstable"),
    (200.0, 30.0, "not within 2|not back within 2"),     # stable but far too slow
])
def test_task1_rejects_bad_designs(Kp, Ki, words, capsys):
    v = simulate_car(Kp, Ki) if Kp + TASK.b > 0 else np.zeros_like(T)
    expect_failure(lab01.task1, Kp, Ki, T, v, words=words)
    assert capsys.readouterr().out.startswith("❌ Task 1")


def test_task1_rejects_a_response_with_the_wrong_sign_of_the_road_force():
    v = simulate_car(1600.0, 1000.0, sign=-1.0)
    expect_failure(lab01.task1, 1600.0, 1000.0, T, v, words="R brakes the car")


def test_task1_names_a_unit_step_and_a_runaway_loop():
    v = simulate_car(1600.0, 1000.0) / TASK.V
    expect_failure(lab01.task1, 1600.0, 1000.0, T, v, words="unit step")
    expect_failure(lab01.task1, 1600.0, 1000.0, T, np.exp(T), words="unstable")


def test_task1_hints_at_a_coarse_integration():
    v = simulate_car(1600.0, 1000.0) + 0.5 * (T > 31.0) * np.exp(-(T - 31.0))
    expect_failure(lab01.task1, 1600.0, 1000.0, T, v, words="smaller step")


def test_task1_rejects_a_short_time_vector():
    t = np.linspace(0.0, 20.0, 201)
    expect_failure(lab01.task1, 1600.0, 1000.0, t, np.zeros_like(t), words="at least 60")


def test_task1_rejects_values_that_are_not_numbers():
    expect_failure(lab01.task1, "fast", 1000.0, T, simulate_car(1600.0, 1000.0), words="Kp should be a single")


def test_task2_accepts_the_steady_state_errors_of_p_control():
    Kp = 1600.0
    before = TASK.V - Kp * TASK.V / (TASK.b + Kp)
    after = TASK.V - (Kp * TASK.V - TASK.R) / (TASK.b + Kp)
    lab01.task2(Kp, T, simulate_car(Kp, 0.0), before, after)


def test_task2_rejects_errors_that_ignore_the_road_force():
    Kp = 1600.0
    before = TASK.V - Kp * TASK.V / (TASK.b + Kp)
    expect_failure(lab01.task2, Kp, T, simulate_car(Kp, 0.0), before, before, words="error_after")


def test_task2_rejects_the_pi_response():
    Kp = 1600.0
    expect_failure(lab01.task2, Kp, T, simulate_car(Kp, 1000.0), 4.0, 11.5, words="not the response")


def test_task3_accepts_the_flat_road_error():
    Kp = 2500.0
    lab01.task3(Kp, T, simulate_car(Kp, 0.0, road=False), TASK.b * TASK.V / (TASK.b + Kp))


def test_task3_rejects_the_response_with_road_force_and_a_wrong_error():
    Kp = 2500.0
    expect_failure(lab01.task3, Kp, T, simulate_car(Kp, 0.0, road=True), 1.0, words="with_road_force=False")
    expect_failure(lab01.task3, Kp, T, simulate_car(Kp, 0.0, road=False), 0.0, words="set the derivatives")


def test_task2_and_task3_need_a_positive_gain():
    expect_failure(lab01.task2, 0.0, T, simulate_car(0.0, 0.0), 20.0, 57.5, words="positive gain")
    expect_failure(lab01.task3, 0.0, T, simulate_car(0.0, 0.0, road=False), 20.0, words="positive gain")
