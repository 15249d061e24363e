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
        """``K_P = J omega0^2`` and ``K_D = 2 delta omega0 J - B``: delta and omega0 of the error at 90°.

        With the feedforward on the reference the error obeys, near the reference,
        ``J e'' + (B + K_D) e' + (K_P + m g L cos(theta_ref)) e = 0``, and ``cos(90°) = 0``.
        """
        return self.J * self.omega0**2, 2 * self.delta * self.omega0 * self.J - self.B

    def derivative_gains(self) -> tuple[float, float]:
        """The two accepted ``K_D``: ``2 delta omega0 J - B`` (see :meth:`gains`) and ``2 delta omega0 J``.

        The second takes the feedforward as cancelling ``B theta'``, which is exact only when the damping
        is cancelled on the measured state (feedback linearization); on the reference it gives delta = 1.04.
        """
        return self.gains()[1], 2 * self.delta * self.omega0 * self.J

    def law(self, m_model: float | None = None, K_D: float | None = None, damping_feedforward: bool = True):
        """The PD + feedforward law ``u(t, x)``, its feedforward computed for the mass ``m_model``.

        ``K_D`` defaults to :meth:`gains`; ``damping_feedforward=False`` leaves out ``B theta_ref'``
        (a usual mistake).
        """
        K_P = self.gains()[0]
        K_D = self.gains()[1] if K_D is None else K_D
        gravity = (self.m if m_model is None else m_model) * self.g * self.L
        damping = self.B if damping_feedforward else 0.0

        def law(time, x):
            theta_ref, rate, acceleration = self.reference(time)
            feedforward = self.J * acceleration + damping * rate + gravity * math.sin(theta_ref)
            return feedforward + K_P * (theta_ref - x[0]) + K_D * (rate - x[1])

        return law

    def linearizing_law(self, m_model: float | None = None):
        """Feedback linearization (computed torque): damping and gravity cancelled on the measured state.

        ``u = J (theta_ref'' + 2 delta omega0 e' + omega0^2 e) + B theta' + m_model g L sin(theta)``,
        ``e = theta_ref - theta``: with the right mass the error obeys exactly ``e'' + 2 delta omega0 e' + omega0^2 e = 0``.
        """
        gravity = (self.m if m_model is None else m_model) * self.g * self.L
        stiffness, damping = self.omega0**2, 2 * self.delta * self.omega0

        def law(time, x):
            theta_ref, rate, acceleration = self.reference(time)
            return (self.J * (acceleration + damping * (rate - x[1]) + stiffness * (theta_ref - x[0]))
                    + self.B * x[1] + gravity * math.sin(x[0]))

        return law

    def feedforward(self, time: float) -> float:
        """``J theta_ref'' + B theta_ref' + m g L sin(theta_ref)`` at ``time``: the torque on the reference."""
        theta_ref, rate, acceleration = self.reference(time)
        return self.J * acceleration + self.B * rate + self.m * self.g * self.L * math.sin(theta_ref)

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


def _gain(name: str, value) -> float:
    """``value`` as a number; a string that looks like one is refused (it is text, not a gain)."""
    if isinstance(value, (str, bytes)):
        raise CheckFailed(f"{name} is text ({value!r}); define it as a number.")
    return as_number(name, value)


def task2(K_P, K_D) -> None:
    """Task 2: the PD gains for delta = 1 and omega0 = 6 rad/s with gravity and damping fed forward.

    Two ``K_D`` are right (see :meth:`JointTask.derivative_gains`): ``2 delta omega0 J - B``, the
    design of the error dynamics ``J e'' + (B + K_D) e' + K_P e = 0`` at 90°, and ``2 delta omega0 J``,
    the design that takes the damping as cancelled.

    Parameters
    ----------
    K_P, K_D : float
        The proportional (N·m/rad) and derivative (N·m·s/rad) gains.
    """
    with Check("Task 2 (PD gains)") as check:
        K_P, K_D = _gain("K_P", K_P), _gain("K_D", K_D)
        expected_P = TASK.gains()[0]
        with_B, without_B = TASK.derivative_gains()
        check.require(not close_to(K_P, TASK.omega0**2, rtol=1e-3),
                      "K_P is omega0² alone: the error equation has J in front of e'', so divide it by J "
                      "before you compare its coefficients with s² + 2 delta omega0 s + omega0².")
        check.require(not close_to(K_P, TASK.omega0, rtol=1e-3),
                      "K_P is omega0 itself: the stiffness sets the square of the natural frequency.")
        check.require(close_to(K_P, expected_P, rtol=1e-3),
                      "K_P: at 90° the gravity stiffness m g L cos(theta) vanishes, so K_P alone sets the natural "
                      "frequency of the error; check the units (N·m/rad) and the factor in front of e''.")
        check.require(not close_to(K_D, 2 * TASK.delta * TASK.omega0, rtol=1e-3),
                      "K_D is 2 delta omega0 without the inertia J: divide the error equation by J first.")
        check.require(not close_to(K_D, TASK.delta * TASK.omega0 * TASK.J, rtol=1e-3),
                      "K_D is half of what critical damping needs: the damping term of s² + 2 delta omega0 s + "
                      "omega0² has a factor 2.")
        check.require(close_to(K_D, with_B, rtol=1e-3) or close_to(K_D, without_B, rtol=1e-3),
                      "K_D: the damping of the error dynamics is B + K_D (the joint's own damping adds to the "
                      "feedback's); match it with delta = 1 and omega0 = 6 rad/s.")
        if close_to(K_D, with_B, rtol=1e-3):
            note = "the joint's own B counted in the error's damping (B + K_D)"
        else:
            note = ("B taken as cancelled — exact only when B theta' is cancelled on the measured state; "
                    "with the feedforward on the reference the error's damping is B + K_D, delta = "
                    f"{(TASK.B + K_D) / (2 * TASK.omega0 * TASK.J):.3g}")
        check.passed(f"K_P = {K_P:.3g} N·m/rad, K_D = {K_D:.3g} N·m·s/rad ({note})")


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


#: Where task 3 probes the law on the reference itself: three points of the ramp and one of the hold.
PROBE_TIMES = (0.5, 1.0, 1.5, 3.0)
#: The step of the finite differences of the law in theta and theta' (rad, rad/s).
PROBE_STEP = 1e-4


def _probe(torque) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The law on the reference, ``u(t, (theta_ref, theta_ref'))``, and its slopes ``-du/dtheta``, ``-du/dtheta'``.

    Three calls per time of :data:`PROBE_TIMES` (12 in all), on top of the simulation's.
    """
    on_reference, stiffness, damping = [], [], []
    for time in PROBE_TIMES:
        theta_ref, rate, _ = TASK.reference(time)
        u0 = torque(time, [theta_ref, rate])
        on_reference.append(u0)
        stiffness.append(-(torque(time, [theta_ref + PROBE_STEP, rate]) - u0) / PROBE_STEP)
        damping.append(-(torque(time, [theta_ref, rate + PROBE_STEP]) - u0) / PROBE_STEP)
    return np.array(on_reference), np.array(stiffness), np.array(damping)


def _feedforward_mistake(residual: np.ndarray, stiffness: float, damping: float) -> str | None:
    """The usual mistake whose torque on the reference differs from the feedforward by ``residual``, if any."""
    gravity = TASK.m * TASK.g * TASK.L
    angles = np.array([TASK.reference(time)[0] for time in PROBE_TIMES])
    rates = np.array([TASK.reference(time)[1] for time in PROBE_TIMES])
    tolerance = 5e-3                                       # N·m; B theta_ref' on the ramp is 0.039 N·m
    if close_to(residual, -gravity * np.sin(angles), rtol=0.0, atol=tolerance):
        return "the gravity feedforward m g L sin(theta_ref) is missing: the joint sags under gravity."
    if close_to(residual, -TASK.B * rates, rtol=0.0, atol=tolerance):
        return ("the damping feedforward is missing: on the ramp the joint's damping B theta' needs a torque "
                "that the law does not give (the task asks to feed forward gravity and damping).")
    if close_to(residual, gravity * (np.cos(angles) - np.sin(angles)), rtol=0.0, atol=tolerance):
        return "the gravity feedforward uses the cosine of theta_ref: theta = 0 hangs down, so the arm of the weight is L sin(theta)."
    if close_to(residual, gravity * (np.sin(np.degrees(angles)) - np.sin(angles)), rtol=0.0, atol=tolerance):
        return "the gravity feedforward takes the sine of an angle in degrees: np.sin wants rad."
    scale = (math.degrees(1.0) - 1.0) * (stiffness * angles + damping * rates)
    if np.all(np.abs(scale) > 1.0) and close_to(residual, scale, rtol=0.3):
        return ("the feedback compares theta with a reference in degrees: task.reference(t) and the state x "
                "are in rad.")
    sines = np.sin(angles)
    extra_mass = float(sines @ residual / (sines @ sines)) / (TASK.g * TASK.L)
    if abs(extra_mass) > 1e-3 and close_to(residual, extra_mass * TASK.g * TASK.L * sines, rtol=0.0, atol=tolerance):
        return (f"the gravity feedforward is computed for a mass of {TASK.m + extra_mass:.3g} kg; the link's "
                f"mass is {TASK.m:g} kg.")
    if not close_to(residual, 0.0 * residual, rtol=0.0, atol=tolerance):
        worst = int(np.argmax(np.abs(residual)))
        return (f"on the reference itself, x = (theta_ref, theta_ref'), the feedback is zero and the law's torque "
                f"should be the feedforward alone; at t = {PROBE_TIMES[worst]:g} s it is off by "
                f"{residual[worst]:.3g} N·m. Check each term of the feedforward (on the reference, in rad).")
    return None


def task3(law) -> None:
    """Task 3: the PD + feedforward law ``law(t, x)`` on the joint, tracking the ramp.

    The law is probed on the reference (:func:`_probe`, 12 calls) and simulated on a grid of
    ``TASK.check_points`` points (RK4, two steps per interval, 1600 calls): within what the grader
    records of a function's calls in the student's kernel to replay them to this check.
    Feedforward + PD (either ``K_D`` of task 2) and feedback linearization both pass.

    Parameters
    ----------
    law : callable
        ``law(t, x)``, with ``x = (theta, theta_dot)``, returning the torque u in N·m.
    """
    with Check("Task 3 (ramp tracking with PD + feedforward)") as check:
        torque = _law("law", law)
        on_reference, stiffness, damping = _probe(torque)
        hold = PROBE_TIMES.index(3.0)                      # at 90° the gravity stiffness is zero on both routes
        check.require(stiffness[hold] > 0 and damping[hold] > -TASK.B,
                      "the feedback pushes theta away from the reference: with e = theta_ref - theta the torque "
                      "must grow with e and e' (check the signs of K_P e and K_D e').")
        feedforward = np.array([TASK.feedforward(time) for time in PROBE_TIMES])
        mistake = _feedforward_mistake(on_reference - feedforward, stiffness[hold], damping[hold])
        check.require(mistake is None, mistake or "")
        K_P = TASK.gains()[0]
        check.require(not close_to(stiffness[hold], TASK.omega0**2, rtol=0.02),
                      "the law's stiffness -du/dtheta is omega0² alone: use the K_P of task 2 (with J).")
        check.require(close_to(stiffness[hold], K_P, rtol=0.02),
                      f"the law's stiffness -du/dtheta at 90° is {stiffness[hold]:.3g} N·m/rad: use the K_P of task 2.")
        accepted = TASK.derivative_gains() + (TASK.derivative_gains()[1] - TASK.B,)   # the last: linearization
        check.require(any(close_to(damping[hold], K_D, rtol=0.02) for K_D in accepted),
                      f"the law's damping -du/dtheta' is {damping[hold]:.3g} N·m·s/rad: use the K_D of task 2.")
        t = sim.time_grid(TASK.t_final, TASK.check_points)
        given = TASK.response(torque, t=t)
        theta_ref = np.array([TASK.reference(time)[0] for time in t])
        tracked = f"the joint follows the ramp within {np.degrees(np.max(np.abs(given - theta_ref))):.2g}°"
        references = [TASK.response(TASK.law(K_D=K_D), t=t) for K_D in TASK.derivative_gains()]
        error = np.max(np.abs(theta_ref - references[0]))
        tolerance = max(0.15 * error, math.radians(0.1))
        if close_to(given, TASK.response(TASK.linearizing_law(), t=t), rtol=0.0, atol=tolerance):
            check.passed("gravity and damping cancelled on the measured state (computed torque) instead of "
                         "fed forward on the reference: the error dynamics are exactly J ë + K_D ė + K_P e = 0; "
                         + tracked)
            return
        distances = [np.max(np.abs(given - reference)) for reference in references]
        require_signal(check, t, given, references[int(np.argmin(distances))], "theta under law", tolerance,
                       "On the reference the law gives the right torque and gains, yet the joint moves "
                       "otherwise: check how the law depends on t and x away from the reference.", " rad")
        check.passed(tracked)


#: How close task 4's responses must be to a reference (rad): the two K_D of task 2 differ by 4e-4 rad,
#: a missing damping feedforward by 5e-4 rad; an integrator at rtol = 1e-6 is within 1e-5 rad.
TASK4_TOLERANCE = 1e-4


def _task4_pairs(**law_options) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(updated, stale) for both K_D of task 2, with ``law_options`` passed to :meth:`JointTask.law`."""
    double = 2 * TASK.m
    return {f"K_D = {K_D:.3g}": (TASK.response(TASK.law(m_model=double, K_D=K_D, **law_options), m_plant=double),
                                 TASK.response(TASK.law(K_D=K_D, **law_options), m_plant=double))
            for K_D in TASK.derivative_gains()}


def task4(theta_updated, theta_stale) -> None:
    """Task 4: twice the mass, the feedforward updated (``theta_updated``) and not (``theta_stale``), on TASK.t.

    Accepted: the law of task 3 with either K_D of task 2, or feedback linearization (its model mass
    updated and not), within :data:`TASK4_TOLERANCE`.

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
        pairs = _task4_pairs()
        pairs["feedback linearization"] = (TASK.response(TASK.linearizing_law(double), m_plant=double),
                                           TASK.response(TASK.linearizing_law(), m_plant=double))

        def near(given, expected, tolerance=TASK4_TOLERANCE):
            return close_to(given, expected, rtol=0.0, atol=tolerance)

        for name, (updated, stale) in pairs.items():
            if near(theta_updated, updated) and near(theta_stale, stale):
                check.passed(f"{name}: updated feedforward, the error stays below "
                             f"{np.degrees(np.max(np.abs(updated - TASK.theta_ref()))):.2g}°; stale, the joint "
                             f"ends {np.degrees(TASK.theta_ref()[-1] - theta_stale[-1]):.3g}° low")
                return
        loose = math.radians(0.5)
        if any(near(theta_updated, stale, loose) and near(theta_stale, updated, loose) for updated, stale in pairs.values()):
            raise CheckFailed("theta_updated and theta_stale are swapped.")
        nominal = TASK.response(TASK.law())
        check.require(not near(theta_updated, nominal, loose / 5),
                      "theta_updated is the response of the joint with the old mass: double m in the plant too.")
        check.require(not any(near(theta_stale, updated, loose) for updated, _ in pairs.values()),
                      "theta_stale follows the ramp as well as theta_updated: keep the feedforward at the old "
                      "mass while the plant has twice the mass.")
        for updated, stale in _task4_pairs(damping_feedforward=False).values():
            check.require(not (near(theta_updated, updated) and near(theta_stale, stale)),
                          "both responses lack the damping feedforward: the law of task 3 feeds forward "
                          "B theta_ref' as well as gravity.")
        for index, name in enumerate(("theta_updated", "theta_stale")):
            given = (theta_updated, theta_stale)[index]
            distances = [np.max(np.abs(given - pair[index])) for pair in pairs.values()]
            closest = list(pairs.values())[int(np.argmin(distances))][index]
            hint = ("Double m in both the plant and the gravity feedforward." if index == 0 else
                    "The plant has twice the mass, the feedforward (and the gains) still the old mass.")
            if min(distances) < 0.05:
                hint = ("Close, but not within the tolerance: tighten your integrator (rtol ≤ 1e-6, e.g. "
                        "solve_ivp(..., rtol=1e-8, atol=1e-10) or sim.simulate_feedback), and keep the law of "
                        "task 3 with the same gains. " + hint)
            require_signal(check, t, given, closest, name, TASK4_TOLERANCE, hint, " rad")
