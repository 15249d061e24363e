"""Checks of lab 04, hands-on session 4: the flexible joint in state space.

The task (slides, lecture iv): the fourth-order flexible joint

    m theta'' + d theta' + K (theta - q) = u
    M q''     + D q'     - K (theta - q) = 0

(1) Determine the state-space model with q as the output — in the parameters, so task 1
asks for a function ``joint_matrices(m, M, d, D, K)`` that returns ``(A, B, C, D)``;
(2) with m = 1, M = 0.5, d = 10, D = 1, K = 1000, implement it and show the step
responses of theta_dot and q_dot.

Any state order and any correct realization passes task 1: the check compares what the
matrices do (poles, the transfer function u -> q at many frequencies) for the task's
values and for a second set in which no inertia is 1, so that a forgotten 1/m shows.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import control
import numpy as np

from .. import analysis, models, sim
from . import Check, CheckFailed, as_function, as_signal, as_state_space, as_time_grid, compare_systems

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

    def parameters(self) -> dict:
        """``m, M, d, D, K`` by name, as ``joint_matrices`` takes them."""
        return {"m": self.m, "M": self.M, "d": self.d, "D": self.D, "K": self.K}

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
#: A second joint for task 1, with no parameter equal to 1, so that every division shows.
OTHER_JOINT = replace(TASK, m=2.0, M=0.25, d=4.0, D=2.0, K=500.0)

#: Task 2: the grid must reach past the resonance's decay (1/2.32 s) and resolve its period (0.115 s).
MIN_DURATION, MAX_STEP = 0.8, 0.01

_OMEGA = np.logspace(-1, 4, 400)     # rad/s: the slow real pole (7.4 rad/s), the resonance (55 rad/s), beyond


def _two_mass_a(m, M, d, D, K) -> np.ndarray:
    """A of the joint with states (theta, theta_dot, q, q_dot), for planting the usual mistakes."""
    return np.array([[0.0, 1.0, 0.0, 0.0],
                     [-K / m, -d / m, K / m, 0.0],
                     [0.0, 0.0, 0.0, 1.0],
                     [K / M, 0.0, -K / M, -D / M]])


def _mistakes(task: FlexibleJointTask):
    """System matrices of the usual mistakes for ``task``'s values, each with the hint it deserves."""
    m, M, d, D, K = task.m, task.M, task.d, task.D, task.K
    return (
        (_two_mass_a(1.0, 1.0, d, D, K),
         "the coefficients are not divided by the inertias: the θ'' row is the first equation over m, the q'' "
         "row the second over M."),
        (_two_mass_a(1.0, M, d, D, K), "the θ'' row is not divided by m (the drive-side inertia)."),
        (_two_mass_a(m, 1.0, d, D, K), "the q'' row is not divided by M (the load-side inertia)."),
        # Swapping the inertias and swapping the dampings give the same characteristic polynomial.
        (_two_mass_a(m, M, D, d, K),
         "the inertias or the dampings are swapped: m and d belong to the drive side θ (where u acts), M and "
         "D to the load side q."),
    )


def _diagnose(A, B, C, D, task: FlexibleJointTask) -> str:
    """A hint naming the likely mistake of matrices whose behaviour is not the joint's."""
    reference = models.flexible_joint(m=task.m, M=task.M, d=task.d, D=task.D, K=task.K)
    poles = np.sort_complex(np.linalg.eigvals(A))
    if np.allclose(poles, np.sort_complex(reference.poles()), rtol=1e-6, atol=1e-6):
        given = analysis.frequency_response(A, B, C, D, _OMEGA)
        wanted = analysis.frequency_response(reference.A, reference.B, reference.C, reference.D, _OMEGA)
        drive_side = analysis.frequency_response(reference.A, reference.B, [[1.0, 0.0, 0.0, 0.0]], [[0.0]], _OMEGA)
        if np.allclose(given, drive_side * (given[0] / drive_side[0]), rtol=1e-6):
            return "the poles are right, but C picks the drive-side angle θ; the output is the load angle q."
        if np.allclose(given, -wanted, rtol=1e-6):
            return ("the poles are right but the response has the wrong sign: check the sign of u in B, of C, "
                    "and of the spring's coupling terms (K (θ − q) pulls the two sides together: +K q in the "
                    "θ'' row, +K θ in the q'' row).")
        if np.allclose(given, wanted * (given[0] / wanted[0]), rtol=1e-6):
            return ("the poles and the shape are right, the gain is not: the input enters the drive side as "
                    "u/m (check B), and C should read q itself.")
        return "the poles are right, but B or C couple the input or the output in the wrong place."
    for planted, hint in _mistakes(task):
        if np.allclose(poles, np.sort_complex(np.linalg.eigvals(planted)), rtol=1e-6, atol=1e-6):
            return hint
    return ("A does not have the joint's poles: write the two equations solved for θ'' and q'' and check "
            "each coefficient of the θ'' row (three terms over m) and of the q'' row (three terms over M).")


def _behaves_like_the_joint(A, B, C, D, task: FlexibleJointTask) -> bool:
    reference = models.flexible_joint(m=task.m, M=task.M, d=task.d, D=task.D, K=task.K)
    comparison = compare_systems(control.ss(A, B, C, D), reference, omega=_OMEGA)
    return comparison.poles_match and comparison.same()


def task1(joint_matrices) -> None:
    """Task 1: ``joint_matrices(m, M, d, D, K)`` returns the joint's ``(A, B, C, D)`` with the output q.

    The function is called with the task's values and with a second joint
    (:data:`OTHER_JOINT`); any state order and realization passes.
    """
    with Check("Task 1 (state-space model of the flexible joint)") as check:
        joint_matrices = as_function("joint_matrices", joint_matrices, "joint_matrices(m, M, d, D, K)")
        for task, which in ((TASK, "the task's values"), (OTHER_JOINT, "m = 2, M = 0.25, d = 4, D = 2, K = 500")):
            try:
                result = joint_matrices(**task.parameters())
            except CheckFailed:
                raise
            except Exception as error:                    # the student's code: any error is an answer
                raise CheckFailed(f"joint_matrices({which}) raised {type(error).__name__}: {error}") from None
            try:
                A, B, C, D = result
            except (TypeError, ValueError):
                raise CheckFailed("joint_matrices should return the four matrices (A, B, C, D).") from None
            A, B, C, D = as_state_space(A, B, C, D, 4, "the joint", "two angles and two speeds")
            check.require(abs(D[0, 0]) < 1e-12, "D should be 0: the torque u moves q only through the two "
                                                "inertias and the spring (no direct feedthrough).")
            check.require(_behaves_like_the_joint(A, B, C, D, task), f"for {which}: {_diagnose(A, B, C, D, task)}")
        check.passed("for the task's values and for another joint, the poles and the transfer function u → q "
                     "are the joint's")


def _time(t) -> np.ndarray:
    t = as_time_grid(t, MIN_DURATION, "the oscillation has died out and both speeds have (nearly) settled",
                     "np.linspace(0.0, 1.0, 1001)")
    if np.max(np.diff(t)) > MAX_STEP:
        raise CheckFailed(f"t has steps of up to {np.max(np.diff(t)):.3g} s: the oscillation's period is about "
                          f"0.12 s, so use steps of at most {MAX_STEP} s to show it (a few hundred points per second).")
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
        tolerance = 0.03 * scale

        def worst(given, wanted):
            return float(np.max(np.abs(given - wanted)))

        right = worst(theta_dot, expected[0]) <= tolerance and worst(q_dot, expected[1]) <= tolerance
        if not right and worst(theta_dot, expected[1]) <= tolerance and worst(q_dot, expected[0]) <= tolerance:
            raise CheckFailed("theta_dot and q_dot are swapped: θ̇ is the drive side, the one the torque acts on "
                              "(it moves first).")
        for name, given, wanted in (("theta_dot", theta_dot, expected[0]), ("q_dot", q_dot, expected[1])):
            error = worst(given, wanted)
            if error <= tolerance:
                continue
            at = float(t[int(np.argmax(np.abs(given - wanted)))])
            ratio = given[-1] / wanted[-1]
            if error <= 0.1 * scale:
                hint = ("close, but not close enough: a fixed-step integrator (Euler) needs a smaller step here, "
                        "or use an exact method (control.forced_response, the ZOH step of section 5.3).")
            elif np.isfinite(ratio) and abs(ratio + 1.0) < 0.05:
                hint = "it has the wrong sign: check the sign of u in B and of the spring's coupling terms."
            elif np.isfinite(ratio) and abs(ratio - 1.0) > 0.05 and worst(given, ratio * wanted) < 2 * tolerance:
                hint = ("its final value is off by a factor: both speeds end at u/(d + D); check the step height "
                        "and both dampings.")
            else:
                hint = "check that you plot a speed (a derivative state), not an angle, and the damping terms."
            raise CheckFailed(f"{name} differs from the joint's response by {error:.3g} rad/s (at t = {at:.3g} s); "
                              f"{hint}")
        check.passed(f"both speeds follow the model within "
                     f"{max(worst(theta_dot, expected[0]), worst(q_dot, expected[1])):.1e} rad/s")
