"""Checks of lab 01, hands-on session 1: cruise control of a car.

The task (slides, lecture i): ``m dv/dt + b v + R(t) = tau`` with m = 1000 kg,
b = 400 N s/m, and a road force R = 0 up to 30 s and 15000 N after it. The
slides leave the commanded speed open; the lab uses a step to V = 20 m/s
(72 km/h) and looks at the first 60 s.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .. import design, loops, models
from . import Check, CheckFailed, as_number, as_signal

__all__ = ["CruiseTask", "TASK", "reference_loop", "reference_response", "task1", "task2", "task3"]


@dataclass(frozen=True)
class CruiseTask:
    """Values of hands-on session 1 (SI units)."""

    m: float = 1000.0        # kg
    b: float = 400.0         # N s/m
    R: float = 15000.0       # N, road force after t_R
    t_R: float = 30.0        # s
    V: float = 20.0          # m/s, commanded speed (the slides leave it open)
    t_final: float = 60.0    # s
    band: float = 0.02       # settling band, as a fraction of V

    def car(self) -> control.StateSpace:
        """The car of the task."""
        return models.cruise_car(m=self.m, b=self.b)

    def inputs(self, t, with_road_force: bool = True) -> np.ndarray:
        """Reference and road force over ``t``: rows ``(V(t), R(t))``."""
        t = np.asarray(t, dtype=float)
        road = np.where(t > self.t_R, self.R, 0.0) if with_road_force else np.zeros_like(t)
        return np.vstack([np.full_like(t, self.V), road])


#: The hands-on values every check of lab 01 uses.
TASK = CruiseTask()


def reference_loop(Kp: float, Ki: float) -> loops.ClosedLoop:
    """Closed cruise-control loop of the task with a PI controller (Ki = 0: P)."""
    return loops.close_loop(TASK.car(), design.pid(Kp, Ki), control_input="tau",
                            disturbance_input="R", output="v")


def reference_response(Kp: float, Ki: float, t, with_road_force: bool = True) -> np.ndarray:
    """Speed v(t) of the task's loop, simulated by python-control on the grid ``t``."""
    system = reference_loop(Kp, Ki).to_statespace()
    response = control.forced_response(system, timepts=np.asarray(t, dtype=float),
                                       inputs=TASK.inputs(t, with_road_force))
    return np.asarray(response.outputs[0])


def _gains(Kp, Ki=0.0) -> tuple[float, float]:
    return as_number("Kp", Kp), as_number("Ki", Ki)


def _time(t) -> np.ndarray:
    t = as_signal("t", t)
    if t[0] > 1e-9 or t[-1] < TASK.t_final - 1e-9 or np.any(np.diff(t) <= 0):
        raise CheckFailed(
            f"t should increase from 0 to at least {TASK.t_final:g} s, so that the road "
            f"force at {TASK.t_R:g} s and its aftermath are seen; e.g. t = np.linspace(0, 60, 601)."
        )
    return t


def _within_tube(v, expected, tolerance) -> tuple[bool, int]:
    """Whether ``v`` follows ``expected`` within ``tolerance``, forgiving a one-sample time shift.

    The one-sample tube either side forgives where exactly R switches on (t > 30 or t >= 30).
    Returns the verdict and the index of the worst point.
    """
    neighbours = np.vstack([np.roll(expected, 1), expected, np.roll(expected, -1)])
    neighbours[0, 0], neighbours[2, -1] = expected[0], expected[-1]
    outside = np.maximum(neighbours.min(axis=0) - v, v - neighbours.max(axis=0))
    worst = int(np.argmax(outside))
    return bool(outside[worst] <= tolerance), worst


def _diagnose(t, v, Kp, Ki, with_road_force: bool) -> str:
    """The likeliest reason why ``v`` is not the loop's response, as a hint."""
    if not np.all(np.isfinite(v)) or np.max(np.abs(v)) > 1e3 * TASK.V:
        return ("your response runs away: your loop is unstable. Check the feedback sign: "
                "the controller sees e = V - v.")
    candidates = [
        (reference_response(Kp, Ki, t, not with_road_force),
         "you simulated without the road force" if with_road_force
         else "you simulated with the road force; here R(t) = 0 (TASK.inputs(t, with_road_force=False))"),
        (reference_response(Kp, Ki, t, with_road_force) / TASK.V,
         f"your response is the one to a unit step; the command is V = TASK.V = {TASK.V:g} m/s"),
    ]
    if with_road_force:
        flipped = (2 * reference_response(Kp, Ki, t, False) - reference_response(Kp, Ki, t, True))
        candidates.append((flipped, "R brakes the car: m dv/dt + b v + R = tau, so it enters with a minus sign"))
    for expected, hint in candidates:
        if _within_tube(v, expected, 0.02 * max(1.0, float(np.max(np.abs(expected)))))[0]:
            return hint + "."
    return ("check when the road force switches on (30 s) and that u = C(V - v); if you integrate the ODE "
            "yourself, use a smaller step or control.forced_response.")


def _same_response(check: Check, t, v, Kp, Ki, with_road_force: bool) -> np.ndarray:
    v = as_signal("v", v, len(t))
    expected = reference_response(Kp, Ki, t, with_road_force)
    tolerance = 0.01 * max(TASK.V, float(np.max(np.abs(expected))))
    close, worst = _within_tube(v, expected, tolerance)
    what = "with" if with_road_force else "without"
    if not close:
        check.require(False, (
            f"your v(t) is not the response of the loop with Kp = {Kp:g}, Ki = {Ki:g} {what} the road "
            f"force: at t = {t[worst]:.3g} s it is {v[worst]:.4g} m/s, the model gives "
            f"{expected[worst]:.4g} m/s. Likely: {_diagnose(t, v, Kp, Ki, with_road_force)}"))
    return expected


def _steady_state_error(Kp, Ki, with_road_force: bool) -> float:
    gain = reference_loop(Kp, Ki).dc_gain()   # rows (v, tau, e), columns (V, R)
    road = TASK.R if with_road_force else 0.0
    return float(TASK.V - (gain[0, 0] * TASK.V + gain[0, 1] * road))


def task1(Kp, Ki, t, v) -> None:
    """Task 1: a PI design that is stable and holds V = 20 m/s before and after the hill.

    Parameters
    ----------
    Kp, Ki : float
        The student's PI gains (N s/m and N/m).
    t, v : array_like
        The student's simulated step response: time in s and speed in m/s.
    """
    with Check("Task 1 (PI cruise control)") as check:
        Kp, Ki = _gains(Kp, Ki)
        check.require(Ki > 0, "a PI controller needs an integral gain Ki > 0.")
        loop = reference_loop(Kp, Ki)
        check.require(loop.is_stable(), f"the closed loop is unstable (poles {np.round(loop.poles(), 3)}); "
                      "with m s^2 + (b + Kp) s + Ki it needs b + Kp > 0 and Ki > 0.")
        t = _time(t)
        expected = _same_response(check, t, v, Kp, Ki, with_road_force=True)
        band = TASK.band * TASK.V
        before = (t >= 0.8 * TASK.t_R) & (t <= TASK.t_R)
        check.require(np.all(np.abs(expected[before] - TASK.V) <= band),
                      f"the speed is not within {TASK.band:.0%} of V = {TASK.V:g} m/s in the 6 s before the "
                      "hill: make the loop faster (larger Kp and Ki).")
        end = t >= TASK.t_final - 0.1 * (TASK.t_final - TASK.t_R)
        check.require(np.all(np.abs(expected[end] - TASK.V) <= band),
                      f"after the road force the speed is not back within {TASK.band:.0%} of V by "
                      f"{TASK.t_final:g} s: raise Ki (the integral removes the error, but slowly when Ki is small).")
        dip = TASK.V - float(np.min(expected[t > TASK.t_R]))
        check.passed(f"stable, settles at {TASK.V:g} m/s and recovers from the road force "
                     f"(dip of {dip:.2g} m/s).")


def task2(Kp, t, v, error_before, error_after) -> None:
    """Task 2: P control (Ki = 0) with the road force; the steady-state errors.

    Parameters
    ----------
    Kp : float
        The proportional gain used (N s/m).
    t, v : array_like
        The simulated response with Ki = 0, time in s and speed in m/s.
    error_before, error_after : float
        Steady-state speed error V - v (m/s) before and long after the road force.
    """
    with Check("Task 2 (P control with road force)") as check:
        Kp, _ = _gains(Kp)
        check.require(Kp > 0, f"use the Kp of task 1 (a positive gain), got Kp = {Kp:g}.")
        t = _time(t)
        _same_response(check, t, v, Kp, 0.0, with_road_force=True)
        for name, given, with_road in (("error_before", error_before, False), ("error_after", error_after, True)):
            given = as_number(name, given)
            expected = _steady_state_error(Kp, 0.0, with_road)
            check.require(abs(given - expected) <= 1e-3 * max(1.0, abs(expected)),
                          f"{name} = {given:.4g} m/s does not follow from the model: set the derivatives "
                          "to zero in m dv/dt + (b + Kp) v + R = Kp V and solve for e = V - v.")
        check.passed(f"e_ss = {_steady_state_error(Kp, 0.0, False):.3g} m/s before and "
                     f"{_steady_state_error(Kp, 0.0, True):.3g} m/s after the road force — never zero without Ki.")


def task3(Kp, t, v, error) -> None:
    """Task 3: P control (Ki = 0) without road force; the steady-state error.

    Parameters
    ----------
    Kp : float
        The proportional gain used (N s/m).
    t, v : array_like
        The simulated response with Ki = 0 and R = 0.
    error : float
        Steady-state speed error V - v in m/s.
    """
    with Check("Task 3 (P control, no road force)") as check:
        Kp, _ = _gains(Kp)
        check.require(Kp > 0, f"use the Kp of task 1 (a positive gain), got Kp = {Kp:g}.")
        t = _time(t)
        _same_response(check, t, v, Kp, 0.0, with_road_force=False)
        given = as_number("error", error)
        expected = _steady_state_error(Kp, 0.0, False)
        check.require(abs(given - expected) <= 1e-3 * max(1.0, abs(expected)),
                      f"error = {given:.4g} m/s does not follow from the model: set the derivatives to "
                      "zero in m dv/dt + (b + Kp) v = Kp V (no road force) and solve for e = V - v.")
        check.passed(f"e_ss = b V / (b + Kp) = {expected:.3g} m/s on a flat road; "
                     "only an infinite Kp would remove it.")
