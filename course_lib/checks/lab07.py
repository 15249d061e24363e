"""Checks of lab 07, hands-on session 7: state feedback and prefilter for the DC motor.

The task (slides, lecture vii): the DC motor without load ``M_L`` with R = 1,
L = 0.0002, Psi = 0.04, B = 0.0001, J = 0.00005, output omega. (1) Design the state
feedback by pole placement so that the closed loop has its poles at -1000 and -100;
(2) the prefilter that makes the speed follow a constant reference; (3) the closed loop
without and with the prefilter, step responses compared.

The checks judge behaviour, so every route passes (``control.place``, ``control.acker``,
``design.place_poles``, a hand calculation): ``K`` by the eigenvalues of ``A - B K``,
``V`` by the static gain of the closed loop it makes, the responses by a tube around the
exact step responses on the student's own time grid. The states are ``(i, omega)``, as in
``models.dc_motor``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import analysis, design, models
from . import Check, CheckFailed, as_number, as_signal, as_time_grid, lab05

__all__ = ["StateFeedbackTask", "TASK", "task1", "task2", "task3"]


@dataclass(frozen=True)
class StateFeedbackTask(lab05.MotorTask):
    """Values of hands-on session 7: the motor of session 5, the poles (1/s) and the horizon (s)."""

    poles: tuple = (-1000.0, -100.0)
    t_final: float = 0.05          # s: five time constants of the slower pole

    def gain(self) -> np.ndarray:
        """The state-feedback gain ``K`` (1 x 2) that places the task's poles."""
        motor = self.motor()
        return design.place_poles(motor.A, motor.B, self.poles)

    def prefilter(self) -> float:
        """The prefilter ``V = (C (B K - A)^-1 B)^-1`` of the task's gain."""
        motor = self.motor()
        return design.prefilter(motor.A, motor.B, motor.C, self.gain())

    def step_responses(self, t, C=None) -> tuple[np.ndarray, np.ndarray]:
        """Exact unit-step responses without (``V = 1``) and with the prefilter, on any grid ``t``.

        ``C`` picks another output of the states (the current, for a hint).
        """
        motor = self.motor()
        A_closed = motor.A - motor.B @ self.gain()
        C = motor.C if C is None else np.atleast_2d(C)
        return _step(A_closed, motor.B, C, t), self.prefilter() * _step(A_closed, motor.B, C, t)


#: The hands-on values every check of lab 07 uses.
TASK = StateFeedbackTask()


def _step(A, B, C, t) -> np.ndarray:
    """``y(t) = C A^-1 (e^(A t) - I) B`` of a unit step from rest, exact at every point of ``t``."""
    eigenvalues, vectors = np.linalg.eig(A)
    left = (C @ vectors).ravel() * np.linalg.solve(vectors, B).ravel() / eigenvalues
    return np.real(np.expm1(np.outer(np.asarray(t, dtype=float), eigenvalues)) @ left)


def _gain(name: str, K) -> np.ndarray:
    """``K`` as a 1 x 2 row, or a sentence about its shape."""
    if not isinstance(K, str) and np.iscomplexobj(np.asarray(K)):
        raise CheckFailed(f"{name} should be real: complex numbers in a gain mean the poles were not a real set.")
    try:
        array = np.asarray(K, dtype=float)
    except (TypeError, ValueError):
        raise CheckFailed(f"{name} should be an array of numbers (control.place returns one).") from None
    if array.size == 4:
        raise CheckFailed(f"{name} has 2 x 2 entries: it was placed with both inputs of the model (u and M_L). The "
                          "controller acts through the voltage u only: use the first column of B, B[:, :1].")
    if array.size != 2:
        raise CheckFailed(f"{name} should hold 2 numbers, one per state (i, ω), as a 1 x 2 row; got shape "
                          f"{array.shape}.")
    if not np.all(np.isfinite(array)):
        raise CheckFailed(f"{name} should hold finite numbers.")
    return array.reshape(1, 2)


def _places(A, B, K, poles) -> bool:
    closed = np.sort_complex(np.linalg.eigvals(A - B @ K))
    return bool(np.allclose(closed, np.sort_complex(np.asarray(poles, dtype=complex)), rtol=1e-3, atol=1e-6))


def task1(K) -> None:
    """Task 1: the state-feedback gain ``K`` with ``eig(A - B K) = (-1000, -100)``."""
    with Check("Task 1 (pole placement)") as check:
        K = _gain("K", K)
        motor = TASK.motor()
        A, B, poles = motor.A, motor.B, np.array(TASK.poles)
        if not _places(A, B, K, poles):
            shown = analysis.format_poles(np.linalg.eigvals(A - B @ K), 4)
            if _places(A, -B, K, poles):
                raise CheckFailed(f"eig(A − B K) = {shown}: your K places the poles of A + B K. The control law is "
                                  "u = −K x, so the closed loop is A − B K (control.place and control.acker "
                                  "return the K of A − B K): check the sign.")
            if _places(A, B, K, -poles):
                raise CheckFailed(f"eig(A − B K) = {shown}: the poles were given with the wrong sign; a stable closed "
                                  "loop has its poles in the left half plane.")
            if _places(A, B, K[:, ::-1], poles):
                raise CheckFailed(f"eig(A − B K) = {shown}: your K is ordered (ω, i). The lab's states are (i, ω), "
                                  "as in models.dc_motor: reorder K or the states of your model.")
            full = models.dc_motor(R=TASK.R, L=TASK.L, psi=TASK.psi, B=TASK.B, J=TASK.J)
            if _places(A, full.B[:, 1:], K, poles):
                raise CheckFailed(f"eig(A − B K) = {shown}: K was placed through the load-torque input M_L. The "
                                  "controller acts through the voltage u: the first column of B.")
            placed = np.sort(np.linalg.eigvals(A - B @ K).real)
            if np.all(np.abs(np.linalg.eigvals(A - B @ K).imag) < 1e-9) and np.allclose(placed, np.sort(poles), rtol=0.02):
                raise CheckFailed(f"eig(A − B K) = {shown} 1/s: close to {analysis.format_poles(poles, 4)}, but not "
                                  "there — K looks rounded. The poles are sensitive to the gain on the current: keep "
                                  "K at full precision.")
            raise CheckFailed(f"eig(A − B K) = {shown} 1/s, not {analysis.format_poles(poles, 4)}: check that A and B "
                              "are the motor's with the task's values (states i, ω, input u) and that K is the "
                              "gain your placement returned.")
        check.passed(f"eig(A − B K) = {analysis.format_poles(np.linalg.eigvals(A - B @ K), 4)} 1/s")


def task2(V, K) -> None:
    """Task 2: the prefilter ``V`` for the gain ``K`` of task 1 (static gain of the closed loop 1)."""
    with Check("Task 2 (prefilter)") as check:
        if not isinstance(V, str) and np.asarray(V).size == 1:
            V = np.asarray(V).reshape(())
        V = as_number("V", V)
        K = _gain("K", K)
        motor = TASK.motor()
        A, B, C = motor.A, motor.B, motor.C
        closed = B @ K - A
        check.require(np.min(np.abs(np.linalg.eigvals(closed))) > 1e-9 * np.linalg.norm(closed),
                      "with this K the closed loop has a pole at the origin: it has no static gain to invert. "
                      "Make task 1 pass first.")
        check.require(_places(A, B, K, np.array(TASK.poles)),
                      f"K places the poles at {analysis.format_poles(np.linalg.eigvals(A - B @ K), 4)}, not at "
                      f"{analysis.format_poles(np.array(TASK.poles), 4)}: make task 1 pass first — V belongs to "
                      "the gain of task 1.")
        static = float((C @ np.linalg.solve(closed, B))[0, 0])
        reference = 1.0 / static
        if not np.isclose(V * static, 1.0, rtol=1e-3):
            candidates = (
                (static, "V is the static gain C (B K − A)^-1 B itself: the prefilter is its inverse, "
                         "V = (C (B K − A)^-1 B)^-1."),
                (-reference, "V has the wrong sign: the steady state of x' = (A − B K) x + B V w is "
                             "x = (B K − A)^-1 B V w — invert B K − A, not A − B K."),
                (1.0 / float((C @ np.linalg.solve(-A, B))[0, 0]),
                 "V inverts the static gain of the motor without feedback (from A alone): the prefilter must "
                 "invert that of the closed loop, with A − B K."),
                (1.0 / float((np.array([[1.0, 0.0]]) @ np.linalg.solve(closed, B))[0, 0]),
                 "V makes the current follow w: the output is the speed ω, C = (0 1)."),
            )
            for value, hint in candidates:
                if np.isclose(V, value, rtol=1e-3):
                    raise CheckFailed(hint)
            raise CheckFailed(f"with this V the closed loop's static gain V · C (B K − A)^-1 B is {V * static:.4g}, "
                              "not 1: the speed would not settle at the reference. Solve the steady state "
                              "0 = (A − B K) x + B V w, y = C x = w for V.")
        check.passed("V · C (B K − A)^-1 B = 1: the speed settles at the reference")


def task3(t, y_without, y_with) -> None:
    """Task 3: the unit-step responses of the speed without (``V = 1``) and with the prefilter."""
    with Check("Task 3 (step responses without and with the prefilter)") as check:
        check.require(not (np.asarray(t, dtype=float).size and np.max(np.asarray(t, dtype=float)) >= 10.0),
                      "t reaches beyond 10: that looks like milliseconds. The model's time constants are in s: "
                      "use a grid in s, e.g. np.linspace(0, 0.06, 601).")
        t = as_time_grid(t, TASK.t_final, "both responses have settled (five time constants of the pole at −100)",
                         "np.linspace(0, 0.06, 601)")
        given = {"y_without": as_signal("y_without", y_without, t.size),
                 "y_with": as_signal("y_with", y_with, t.size)}
        without, with_prefilter = TASK.step_responses(t)
        expected = {"y_without": without, "y_with": with_prefilter}
        for name, signal in given.items():
            check.require(np.all(np.isfinite(signal)) and np.max(np.abs(signal)) < 1e3 * np.max(np.abs(without)),
                          f"{name} grows without bound: the closed loop is unstable. Use A − B K with the K of "
                          "task 1 (u = −K x + V w).")
        if _close(t, given["y_without"], with_prefilter) and _close(t, given["y_with"], without):
            raise CheckFailed("y_without and y_with are swapped: without the prefilter (V = 1) the speed settles "
                              "where the static gain of the closed loop puts it.")
        current_without, current_with = TASK.step_responses(t, C=[[1.0, 0.0]])
        motor = TASK.motor()
        open_loop = _step(motor.A, motor.B, motor.C, t)
        plus = _step(motor.A + motor.B @ TASK.gain(), motor.B, motor.C, t)
        for name in given:
            signal = given[name]
            if _close(t, signal, expected[name]):
                continue
            check.require(np.max(np.abs(signal)) > 1e-9,
                          f"{name} is zero everywhere: the reference does not reach the loop (is V = 0, or the "
                          "input of the simulation all zeros?).")
            if _close(t, signal, current_without) or _close(t, signal, current_with):
                raise CheckFailed(f"{name} is the current i, not the speed ω: take the output C = (0 1).")
            if any(_close(t, signal, factor * plus) for factor in (1.0, TASK.prefilter())):
                raise CheckFailed(f"{name} is the response of A + B K: with u = −K x + V w the closed loop is "
                                  "x' = (A − B K) x + B V w.")
            if _close(t, signal, open_loop):
                raise CheckFailed(f"{name} is the motor's step response without state feedback: both responses "
                                  "are of the closed loop A − B K; they differ only in V (1 without the prefilter).")
            scale = _scale(signal, expected[name])
            if scale is not None and abs(scale - 1.0) > 0.02 and _close(t, signal, scale * expected[name]):
                raise CheckFailed(f"{name} has the right shape but {scale:.3f} times the size: the task asks for the "
                                  "response to a unit step w = 1 rad/s (and V only in y_with).")
            _require_close(check, t, signal, expected[name], name)
        static = 1.0 / TASK.prefilter()
        check.passed("both responses are the closed loop's; with the prefilter the speed settles at the reference")


def _tolerance(expected) -> float:
    return 2e-3 * float(np.max(np.abs(expected)))


def _close(t, given, expected) -> bool:
    return _tube(t, given, expected) <= _tolerance(expected)


def _tube(t, given, expected) -> float:
    """The largest distance of ``given`` outside the reference, forgiving one sample of time shift."""
    from .compare import compare_signals

    return compare_signals(t, given, expected, _tolerance(expected), shift=1).error


def _require_close(check: Check, t, given, expected, name: str) -> None:
    error = _tube(t, given, expected)
    worst = int(np.argmax(np.abs(given - expected)))
    check.require(error <= _tolerance(expected),
                  f"{name} at t = {t[worst]:.3g} s is {given[worst]:.4g} rad/s, the closed loop gives "
                  f"{expected[worst]:.4g} rad/s: check the closed-loop matrices (A − B K, B V, C) and the step.")


def _scale(given, expected) -> float | None:
    """The factor that best maps ``expected`` onto ``given`` (least squares), if there is one."""
    energy = float(expected @ expected)
    return float(given @ expected) / energy if energy > 0 else None

