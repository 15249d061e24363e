"""Checks of lab 09, hands-on session 9: the single rigid robotic joint under gravity.

The task (slides, lecture ix): ``J theta'' + B theta' + m g L sin(theta) = u`` with J = 0.1,
B = 0.05, m = 5, L = 1, g = 9.8. (1) The block diagram (handed in as its swing under a test
torque: a nonlinear system does not cross to the grader) and the open-loop step near 90°;
(2) feedforward of gravity and damping, and a PD design for delta = 1, omega0 = 6 rad/s;
(3) the controlled response to the ramp theta_ref = 45°/s t from 0° to 90°; (4) the same with
twice the mass, with the feedforward updated and with the feedforward for the old mass.

References are simulated from :func:`course_lib.models.rigid_joint` with the task's values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np

from .. import models, sim
from . import Check, CheckFailed, as_function, as_number, as_signal, close_to, require_signal

__all__ = ["JointTask", "TASK", "task1", "task2", "task3", "task4"]


@dataclass(frozen=True)
class JointTask:
    """Values of hands-on session 9 (SI units; angles in rad unless the name says deg)."""

    J: float = 0.1
    B: float = 0.05
    m: float = 5.0
    L: float = 1.0
    g: float = 9.8
    delta: float = 1.0
    omega0: float = 6.0
    rate_deg: float = 45.0          # deg/s, the ramp's slope
    end_deg: float = 90.0           # deg, where the ramp stops and is held
    theta_star_deg: float = 80.0    # deg, the open-loop equilibrium of task 1
    t_final: float = 4.0
    points: int = 401
    swing_final: float = 2.0        # s, the test of the block diagram (task 1)
    swing_points: int = 201
    swing_peak: float = 40.0        # N·m, the test torque's peak: a swing to about 56°, short of going over
    check_points: int = 201         # points of the grid on which task 3 simulates a law (see task3)

    @property
    def t(self) -> np.ndarray:
        """The time grid of the tasks: 0 to 4 s, 10 ms apart."""
        return sim.time_grid(self.t_final, self.points)

    @property
    def t_swing(self) -> np.ndarray:
        """The time grid of the test of the block diagram: 0 to 2 s, 10 ms apart."""
        return sim.time_grid(self.swing_final, self.swing_points)

    def swing_torque(self) -> np.ndarray:
        """The test torque on :attr:`t_swing`: ``u = (swing_peak / 2) (1 - cos(pi t))`` in N·m."""
        return 0.5 * self.swing_peak * (1.0 - np.cos(np.pi * self.t_swing))

    def reference(self, time: float) -> tuple[float, float, float]:
        """``theta_ref``, its rate and its acceleration at ``time`` (rad, rad/s, rad/s^2)."""
        rate = math.radians(self.rate_deg)
        end = math.radians(self.end_deg)
        if time < end / rate:
            return rate * time, rate, 0.0
        return end, 0.0, 0.0

    def gains(self) -> tuple[float, float]:
        """``K_P = J omega0^2`` and ``K_D = 2 delta omega0 J`` (damping and gravity fed forward)."""
        return self.J * self.omega0**2, 2 * self.delta * self.omega0 * self.J

    def law(self, m_model: float | None = None):
        """The PD + feedforward law ``u(t, x)``, its feedforward computed for the mass ``m_model``."""
        K_P, K_D = self.gains()
        gravity = (self.m if m_model is None else m_model) * self.g * self.L

        def law(time, x):
            theta_ref, rate, acceleration = self.reference(time)
            feedforward = self.J * acceleration + self.B * rate + gravity * math.sin(theta_ref)
            return feedforward + K_P * (theta_ref - x[0]) + K_D * (rate - x[1])

        return law

    def response(self, law, m_plant: float | None = None, t=None, substeps: int = 2) -> np.ndarray:
        """``theta`` on ``t`` (default :attr:`t`) of the joint (mass ``m_plant``) under ``law(t, x)``, from rest at 0.

        Fixed-step RK4 (``substeps`` steps per grid interval): ``law`` is called
        ``4 * substeps * (len(t) - 1)`` times, always at the same inputs for the same law.
        """
        J, B = self.J, self.B
        gravity = (self.m if m_plant is None else m_plant) * self.g * self.L

        def rhs(time, x):
            u = float(law(time, x))
            return [x[1], (u - B * x[1] - gravity * math.sin(x[0])) / J]

        return sim.integrate_rk4(rhs, self.t if t is None else t, [0.0, 0.0], substeps=substeps)[0]

    def theta_ref(self) -> np.ndarray:
        """The reference on :attr:`t`."""
        return np.array([self.reference(time)[0] for time in self.t])


#: The hands-on values every check of lab 09 uses.
TASK = JointTask()


def _swing(joint: control.NonlinearIOSystem) -> np.ndarray:
    """``theta`` of the model ``joint`` on :attr:`JointTask.t_swing` under the test torque, from rest (tight LSODA)."""
    def torque(time, x):
        return 0.5 * TASK.swing_peak * (1.0 - math.cos(math.pi * time))

    return sim.simulate_feedback(joint, torque, TASK.t_swing, [0.0, 0.0], rtol=1e-10, atol=1e-12)[0][0]


def task1(theta_swing, u_80) -> None:
    """Task 1: the block diagram, simulated under the test torque, and the torque holding 80°.

    Parameters
    ----------
    theta_swing : array_like
        theta in rad of ``joint_diagram`` on ``TASK.t_swing`` under ``TASK.swing_torque()``, from rest at 0.
    u_80 : float
        The constant torque in N·m whose equilibrium is 80°.
    """
    with Check("Task 1 (block diagram and open-loop torque)") as check:
        t = TASK.t_swing
        given = as_signal("theta_swing", theta_swing, t.size)
        expected = _swing(models.rigid_joint(TASK.J, TASK.B, TASK.m, TASK.L, TASK.g))
        if close_to(given, -expected, atol=2e-3):
            raise CheckFailed("theta_swing moves the other way: the sign of the torque input or of the "
                              "output is flipped.")
        require_signal(check, t, given, expected, "theta_swing", 2e-3,
                       "Compare the blocks with J theta'' = u - B theta' - m g L sin(theta): the signs at the "
                       "summing junction, the gravity block (the sine of theta in rad), and 1/J; simulate the "
                       "diagram itself (not a linearization) under task.swing_torque() on task.t_swing, from rest.",
                       " rad")
        u_80 = as_number("u_80", u_80)
        gravity = TASK.m * TASK.g * TASK.L
        expected_u = gravity * math.sin(math.radians(TASK.theta_star_deg))
        check.require(not close_to(u_80, gravity * math.sin(TASK.theta_star_deg), rtol=1e-3),
                      "u_80: the sine was taken of 80 as if it were radians; convert the angle first.")
        check.require(not close_to(u_80, gravity, rtol=1e-3),
                      "u_80 is the largest gravity torque, the one at exactly 90°; at the equilibrium the "
                      "torque balances the gravity torque of 80°.")
        check.require(close_to(u_80, expected_u, rtol=1e-3),
                      "u_80 should balance the gravity torque at the equilibrium (theta' = theta'' = 0).")
        check.passed(f"the diagram swings like the joint; {u_80:.3g} N·m holds it at {TASK.theta_star_deg:g}°")


def task2(K_P, K_D) -> None:
    """Task 2: the PD gains for delta = 1 and omega0 = 6 rad/s with gravity and damping fed forward.

    Parameters
    ----------
    K_P, K_D : float
        The proportional (N·m/rad) and derivative (N·m·s/rad) gains.
    """
    with Check("Task 2 (PD gains)") as check:
        K_P, K_D = as_number("K_P", K_P), as_number("K_D", K_D)
        expected_P, expected_D = TASK.gains()
        check.require(not close_to(K_P, TASK.omega0**2, rtol=1e-3),
                      "K_P is omega0² alone: the closed loop is J theta'' + K_D theta' + K_P theta = ..., so "
                      "divide by J before comparing with s² + 2 delta omega0 s + omega0².")
        check.require(close_to(K_P, expected_P, rtol=1e-3),
                      "K_P: compare J s² + K_D s + K_P with J (s² + 2 delta omega0 s + omega0²).")
        check.require(not close_to(K_D, 2 * TASK.delta * TASK.omega0, rtol=1e-3),
                      "K_D is 2 delta omega0 without the inertia J: divide the characteristic polynomial by J.")
        check.require(not close_to(K_D, expected_D - TASK.B, rtol=1e-3),
                      "K_D has the damping B subtracted: that is the design without damping feedforward; "
                      "here the feedforward already cancels B theta'.")
        check.require(close_to(K_D, expected_D, rtol=1e-3),
                      "K_D: compare J s² + K_D s + K_P with J (s² + 2 delta omega0 s + omega0²).")
        check.passed(f"K_P = {K_P:.3g} N·m/rad, K_D = {K_D:.3g} N·m·s/rad")


def _law(name: str, law):
    law = as_function(name, law, f"{name}(t, x) returning the torque u in N·m")

    def torque(time, x):
        value = np.asarray(law(time, np.asarray(x, dtype=float)), dtype=float).reshape(-1)
        if value.size != 1:
            raise CheckFailed(f"{name}(t, x) should return one torque, got {value.size} values.")
        return float(value[0])

    try:
        torque(0.5, [0.1, 0.2])
    except CheckFailed:
        raise
    except Exception as error:       # noqa: BLE001
        raise CheckFailed(f"{name}(0.5, [0.1, 0.2]) failed: {error}") from None
    return torque


def _feedback_linearization(time, x):
    """The other correct route of task 3: gravity and damping cancelled on the measured state."""
    theta_ref, rate, acceleration = TASK.reference(time)
    K_P, K_D = TASK.gains()
    return (TASK.J * acceleration + K_D * (rate - x[1]) + K_P * (theta_ref - x[0]) + TASK.B * x[1]
            + TASK.m * TASK.g * TASK.L * math.sin(x[0]))


def task3(law) -> None:
    """Task 3: the PD + feedforward law ``law(t, x)`` on the joint, tracking the ramp.

    The law is simulated on a grid of ``TASK.check_points`` points (RK4, two steps per
    interval): about 1600 calls, within what the grader records of a function's calls
    in the student's kernel to replay them to this check.

    Parameters
    ----------
    law : callable
        ``law(t, x)``, with ``x = (theta, theta_dot)``, returning the torque u in N·m.
    """
    with Check("Task 3 (ramp tracking with PD + feedforward)") as check:
        torque = _law("law", law)
        t = sim.time_grid(TASK.t_final, TASK.check_points)
        given = TASK.response(torque, t=t)
        expected = TASK.response(TASK.law(), t=t)
        theta_ref = np.array([TASK.reference(time)[0] for time in t])
        error = np.max(np.abs(theta_ref - expected))
        no_feedforward = TASK.response(lambda time, x: TASK.law()(time, x)
                                       - TASK.m * TASK.g * TASK.L * math.sin(TASK.reference(time)[0]), t=t)
        check.require(not close_to(given, no_feedforward, atol=0.05 * error),
                      "the joint sags under gravity: the gravity feedforward m g L sin(theta_ref) is missing.")
        tolerance = max(0.15 * error, math.radians(0.1))
        linearizing = TASK.response(_feedback_linearization, t=t)
        if close_to(given, linearizing, atol=tolerance):
            check.passed("gravity and damping cancelled on the measured state (computed torque) instead of "
                         "fed forward on the reference: the error dynamics are exactly J ë + K_D ė + K_P e = 0; "
                         f"the joint follows the ramp within {np.degrees(np.max(np.abs(given - theta_ref))):.2g}°")
            return
        require_signal(check, t, given, expected, "theta under law", tolerance,
                       "Check the gains of task 2 and the feedforward J theta_ref'' + B theta_ref' + "
                       "m g L sin(theta_ref), evaluated on the reference.", " rad")
        check.passed(f"the joint follows the ramp within {np.degrees(np.max(np.abs(given - theta_ref))):.2g}°")


def task4(theta_updated, theta_stale) -> None:
    """Task 4: twice the mass, the feedforward updated (``theta_updated``) and not (``theta_stale``), on TASK.t.

    Parameters
    ----------
    theta_updated, theta_stale : array_like
        theta in rad on ``TASK.t`` of the joint with twice the mass, the feedforward for 2 m and for m.
    """
    with Check("Task 4 (twice the mass)") as check:
        t = TASK.t
        theta_updated = as_signal("theta_updated", theta_updated, t.size)
        theta_stale = as_signal("theta_stale", theta_stale, t.size)
        double = 2 * TASK.m
        updated = TASK.response(TASK.law(m_model=double), m_plant=double)
        stale = TASK.response(TASK.law(), m_plant=double)
        tolerance = math.radians(0.5)
        if close_to(theta_updated, stale, atol=tolerance) and close_to(theta_stale, updated, atol=tolerance):
            raise CheckFailed("theta_updated and theta_stale are swapped.")
        nominal = TASK.response(TASK.law())
        check.require(not close_to(theta_updated, nominal, atol=tolerance / 5),
                      "theta_updated is the response of the joint with the old mass: double m in the plant too.")
        require_signal(check, t, theta_updated, updated, "theta_updated", tolerance,
                       "Double m in both the plant and the gravity feedforward.", " rad")
        check.require(not close_to(theta_stale, updated, atol=tolerance),
                      "theta_stale follows the ramp as well as theta_updated: keep the feedforward at the old "
                      "mass while the plant has twice the mass.")
        require_signal(check, t, theta_stale, stale, "theta_stale", tolerance,
                       "The plant has twice the mass, the feedforward (and the gains) still the old mass.", " rad")
        check.passed(f"updated feedforward: the error stays below {np.degrees(np.max(np.abs(updated - TASK.theta_ref()))):.2g}°; "
                     f"stale: the joint ends {np.degrees(TASK.theta_ref()[-1] - theta_stale[-1]):.3g}° low")
