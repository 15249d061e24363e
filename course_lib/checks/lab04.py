"""Checks of lab 04, hands-on session 4: the flexible joint in state space.

The task (slides, lecture iv): the fourth-order flexible joint

    m theta'' + d theta' + K (theta - q) = u
    M q''     + D q'     - K (theta - q) = 0

with m = 1, M = 0.5, d = 10, D = 1, K = 1000. (1) Write the state-space model with
q as the output; (2) implement it and show the step responses of theta_dot and
q_dot.

Any state order and any correct realization passes task 1: the check compares
what the matrices do (poles, the transfer function u -> q at many frequencies,
the static behaviour), not one particular set of matrices.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .. import analysis, models, sim
from . import Check, CheckFailed, as_signal

__all__ = ["FlexibleJointTask", "TASK", "task1", "task2"]


@dataclass(frozen=True)
class FlexibleJointTask:
    """Values of hands-on session 4 (SI units: kg m^2, N m s/rad, N m/rad)."""

    m: float = 1.0       # drive-side inertia
    M: float = 0.5       # load-side inertia
    d: float = 10.0      # drive-side damping
    D: float = 1.0       # load-side damping
    K: float = 1000.0    # joint stiffness
    step: float = 1.0    # torque step in N m
    t_final: float = 1.0  # s: the resonance has died out, the slow mode (tau = 0.1 s) nearly so

    def joint(self) -> control.StateSpace:
        """The joint, states ``(theta, theta_dot, q, q_dot)``, output ``q``."""
        return models.flexible_joint(m=self.m, M=self.M, d=self.d, D=self.D, K=self.K)

    def velocities(self) -> control.StateSpace:
        """The same joint with the outputs ``(theta_dot, q_dot)``."""
        joint = self.joint()
        return control.ss(joint.A, joint.B, [[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]], np.zeros((2, 1)),
                          inputs=["u"], outputs=["theta_dot", "q_dot"])

    def final_speed(self) -> float:
        """The speed both sides reach under a constant torque: ``u / (d + D)`` in rad/s."""
        return self.step / (self.d + self.D)


#: The hands-on values every check of lab 04 uses.
TASK = FlexibleJointTask()

_OMEGA = np.logspace(-1, 4, 400)     # rad/s: the slow pole (10 rad/s), the resonance (55 rad/s) and beyond


def _matrices(A, B, C, D):
    """The four matrices as float arrays of consistent shapes, or CheckFailed saying what is off."""
    try:
        A, B, C, D = (np.atleast_2d(np.asarray(X, dtype=float)) for X in (A, B, C, D))
    except (TypeError, ValueError):
        raise CheckFailed("A, B, C and D should be arrays (or nested lists) of numbers.") from None
    n = A.shape[0]
    if A.shape != (n, n):
        raise CheckFailed(f"A should be square, got shape {A.shape}.")
    if n != 4:
        raise CheckFailed(f"The joint has four states (two angles and two speeds), but A is {n} x {n}.")
    B = B.reshape(n, 1) if B.size == n else B
    C = C.reshape(1, n) if C.size == n else C
    D = D.reshape(1, 1) if D.size == 1 else D
    if B.shape != (n, 1) or C.shape != (1, n) or D.shape != (1, 1):
        raise CheckFailed(f"With one input u and one output q: B should be 4 x 1, C 1 x 4 and D 1 x 1; "
                          f"got {B.shape}, {C.shape} and {D.shape}.")
    if not all(np.all(np.isfinite(X)) for X in (A, B, C, D)):
        raise CheckFailed("A, B, C and D should hold finite numbers only.")
    return A, B, C, D


def _diagnose(A, B, C, D) -> str:
    """A hint naming the likely mistake of matrices whose behaviour is wrong."""
    reference = TASK.joint()
    poles = np.sort_complex(np.linalg.eigvals(A))
    expected = np.sort_complex(reference.poles())
    if np.allclose(poles, expected, rtol=1e-6, atol=1e-6):
        given = analysis.frequency_response(A, B, C, D, _OMEGA)
        wanted = analysis.frequency_response(reference.A, reference.B, reference.C, reference.D, _OMEGA)
        drive_side = analysis.frequency_response(reference.A, reference.B, [[1.0, 0.0, 0.0, 0.0]], [[0.0]], _OMEGA)
        if np.allclose(given, drive_side, rtol=1e-6):
            return "the poles are right, but C picks the drive-side angle θ; the output is the load angle q."
        if np.allclose(given, -wanted, rtol=1e-6):
            return ("the poles are right but the response has the wrong sign: check the sign of u in B, of C, "
                    "and of the spring's coupling terms (K (θ − q) pulls the two sides together: +K q in the "
                    "θ'' row, +K θ in the q'' row).")
        if np.allclose(given, wanted * (given[0] / wanted[0]), rtol=1e-6):
            return ("the poles and the shape are right, the gain is not: the input enters the drive side as "
                    "u/m (check B), and C should read q itself.")
        return "the poles are right, but B or C couple the input or the output in the wrong place."
    for planted, hint in _MISTAKES:
        if np.allclose(poles, np.sort_complex(np.linalg.eigvals(planted)), rtol=1e-6, atol=1e-6):
            return hint
    return ("A does not have the joint's poles: write the two equations solved for θ'' and q'' and check "
            "each coefficient of the θ'' row (three terms over m) and of the q'' row (three terms over M).")


def _two_mass_a(m, M, d, D, K) -> np.ndarray:
    """A of the joint with states (theta, theta_dot, q, q_dot), for planting the usual mistakes."""
    return np.array([[0.0, 1.0, 0.0, 0.0],
                     [-K / m, -d / m, K / m, 0.0],
                     [0.0, 0.0, 0.0, 1.0],
                     [K / M, 0.0, -K / M, -D / M]])


#: System matrices of the usual mistakes, with the hint each deserves (matched by their poles).
_MISTAKES = (
    (_two_mass_a(1.0, 1.0, TASK.d, TASK.D, TASK.K),
     "the coefficients are not divided by the inertias: the θ'' row is the first equation over m, the q'' "
     "row the second over M."),
    (_two_mass_a(TASK.m, TASK.M, TASK.D, TASK.d, TASK.K),
     "the dampings are swapped: d acts on the drive side θ, D on the load side q."),
)


def task1(A, B, C, D) -> None:
    """Task 1: the state-space matrices of the flexible joint with the output q.

    Accepts any state order and any realization whose poles and transfer
    function ``u -> q`` are the joint's.
    """
    with Check("Task 1 (state-space model of the flexible joint)") as check:
        A, B, C, D = _matrices(A, B, C, D)
        check.require(abs(D[0, 0]) < 1e-12, "D should be 0: the torque u moves q only through the two inertias "
                                            "and the spring (no direct feedthrough).")
        reference = TASK.joint()
        same_poles = np.allclose(np.sort_complex(np.linalg.eigvals(A)), np.sort_complex(reference.poles()),
                                 rtol=1e-6, atol=1e-6)
        given = analysis.frequency_response(A, B, C, D, _OMEGA)
        wanted = analysis.frequency_response(reference.A, reference.B, reference.C, reference.D, _OMEGA)
        same_response = np.allclose(given, wanted, rtol=1e-6, atol=1e-12 * np.max(np.abs(wanted)))
        check.require(same_poles and same_response, _diagnose(A, B, C, D))
        check.passed(f"poles {analysis.format_poles(np.linalg.eigvals(A))} and the transfer function u → q "
                     "are those of the joint")


def _time(t) -> np.ndarray:
    t = as_signal("t", t)
    if t.size < 50 or t[0] != 0.0 or np.any(np.diff(t) <= 0):
        raise CheckFailed("t should be an increasing time grid starting at 0 s with at least 50 points.")
    if t[-1] < 0.8:
        raise CheckFailed(f"t ends at {t[-1]:.3g} s: run to at least 0.8 s so the oscillation has died out "
                          "and both speeds have (nearly) settled.")
    return t


def task2(t, theta_dot, q_dot) -> None:
    """Task 2: the step responses of ``theta_dot`` and ``q_dot`` to a unit torque step, on the grid ``t``."""
    with Check("Task 2 (step responses of the speeds)") as check:
        t = _time(t)
        theta_dot = as_signal("theta_dot", theta_dot, t.size)
        q_dot = as_signal("q_dot", q_dot, t.size)
        reference = TASK.velocities()
        expected = sim.simulate(reference.A, reference.B, reference.C, reference.D, t,
                                np.full(t.size, TASK.step))
        scale = TASK.final_speed()
        tolerance = 0.02 * scale
        swapped = np.max(np.abs(theta_dot - expected[1])) < tolerance and \
            np.max(np.abs(q_dot - expected[0])) < tolerance
        check.require(not swapped, "theta_dot and q_dot are swapped: θ̇ is the drive side, the one the torque "
                                   "acts on (it moves first).")
        for name, given, wanted in (("theta_dot", theta_dot, expected[0]), ("q_dot", q_dot, expected[1])):
            worst = int(np.argmax(np.abs(given - wanted)))
            if abs(given[worst] - wanted[worst]) > tolerance:
                ratio = given[-1] / wanted[-1] if wanted[-1] else np.nan
                hint = ("its final value is off by a factor: is the step 1 N m, and does B carry 1/m?"
                        if np.isfinite(ratio) and abs(ratio - 1.0) > 0.05 and
                        np.max(np.abs(given - ratio * wanted)) < 2 * tolerance else
                        "check that you plot a speed (a derivative state), not an angle, and the damping terms.")
                raise CheckFailed(f"{name} differs from the joint's response by {abs(given[worst] - wanted[worst]):.3g} "
                                  f"rad/s at t = {t[worst]:.3g} s; {hint}")
        worst = max(np.max(np.abs(theta_dot - expected[0])), np.max(np.abs(q_dot - expected[1])))
        check.passed(f"both speeds follow the model within {worst:.1e} rad/s")
