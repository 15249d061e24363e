"""Checks of lab 06, hands-on session 6: PI speed control of the DC motor by the magnitude optimum.

The task (slides, lecture vi): the DC motor without load ``M_L`` with R = 1, L = 0.0002,
Psi = 0.04, B = 0.0001, J = 0.00005. (1) A PI controller of the speed by optimal loop
shaping: first the integrator time constant, then the gain; (2) the closed loop and its
speed step response.

The references come from :func:`course_lib.design.magnitude_optimum_pi` on the motor's model.
The tolerances admit the usual hand route — the time constants estimated as ``L/R`` and
``J R / (Psi^2 + R B)`` instead of computed from the poles (0.7 % and 1.3 % off) — and reject
the usual mistakes, each with its own hint.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import control
import numpy as np

from .. import analysis, design, loops, models, sim
from . import Check, CheckFailed, as_number, as_signal, as_time_grid, require_signal

__all__ = ["MotorTask", "TASK", "reference_loop", "task1", "task2", "task3"]


@dataclass(frozen=True)
class MotorTask:
    """Values of hands-on session 6 (SI units: ohm, H, V s/rad, N m s/rad, kg m^2)."""

    R: float = 1.0
    L: float = 0.0002
    psi: float = 0.04
    B: float = 0.0001
    J: float = 0.00005

    def parameters(self) -> dict:
        """The values by the names of :func:`course_lib.models.dc_motor`."""
        return asdict(self)

    def motor(self) -> control.StateSpace:
        """The motor without load: input ``u``, output ``omega``, states ``(i, omega)``."""
        full = models.dc_motor(**self.parameters())
        return control.ss(full.A, full.B[:, :1], full.C, full.D[:, :1], states=["i", "omega"],
                          inputs=["u"], outputs=["omega"], name="dc_motor")

    def tuning(self) -> design.MagnitudeOptimumPI:
        """The magnitude-optimum PI controller of the motor's speed."""
        return design.magnitude_optimum_pi(self.motor())


#: The hands-on values every check of lab 06 uses.
TASK = MotorTask()

_TI_TOLERANCE = 0.02      # relative: the estimate J R / (Psi^2 + R B) is 0.65 % off the slow time constant
_KP_TOLERANCE = 0.03      # relative: the estimated time constants give K_p 1.3 % off


def reference_loop(Kp: float | None = None, Ti: float | None = None) -> loops.ClosedLoop:
    """The speed loop of the motor under ``Kp (1 + 1/(Ti s))`` (by default the magnitude optimum's)."""
    tuned = TASK.tuning()
    Kp = tuned.Kp if Kp is None else Kp
    Ti = tuned.Ti if Ti is None else Ti
    return loops.close_loop(TASK.motor(), design.pid(Kp, Kp / Ti), control_input="u", output="omega")


def _relative(value: float, target: float) -> float:
    return abs(value - target) / abs(target)


def _require_ti(check: Check, Ti: float) -> None:
    tuned = TASK.tuning()
    slow, fast = tuned.time_constants
    check.require(Ti > 0, f"Ti = {Ti:.4g}: the integrator time constant is a positive time in s.")
    for wrong, hint in (
        (fast, "that is the fast (electrical) time constant. Cancel the slow pole: its lag is the one the "
               "integrator would otherwise fight, and the fast one is left for the gain to be set against."),
        (1.0 / slow, "that looks like the slow pole's corner frequency in rad/s; Ti is a time constant in s "
                     "(one over the pole's magnitude)."),
        (1.0 / fast, "that looks like the fast pole's frequency in rad/s; Ti is a time constant in s, and it "
                     "cancels the slow pole, not the fast one."),
    ):
        check.require(_relative(Ti, wrong) > 0.05, f"Ti = {Ti:.4g} s: {hint}")
    check.require(_relative(Ti, slow) <= _TI_TOLERANCE,
                  f"Ti = {Ti:.4g} s is not the motor's slow time constant: compute the motor's poles (or its "
                  "time constants) and let the PI zero cancel the slowest one.")


def _require_kp(check: Check, Kp: float) -> None:
    tuned = TASK.tuning()
    K_s, T_i, T_sigma = tuned.plant_gain, tuned.Ti, tuned.T_sigma
    for wrong, hint in (
        (T_i / (2.0 * T_sigma), "the plant's static gain K_s is missing: the loop gain is K_p K_s / T_i."),
        (T_i * K_s / (2.0 * T_sigma), "the plant's static gain multiplies K_p where it should divide: "
                                      "K_p K_s / T_i = 1 / (2 T_σ) solved for K_p."),
        (1.0 / (2.0 * T_sigma), "that is the loop gain K = 1/(2 T_σ) of L = K/(s (T_σ s + 1)), not the "
                                "controller's gain: the loop gain is K_p K_s / T_i."),
        (1.0 / (2.0 * K_s * T_sigma), "T_i is missing: with the slow pole cancelled the loop is "
                                      "K_p K_s / (T_i s (T_σ s + 1))."),
        (T_i / (K_s * T_sigma), "the factor 2 is missing: the magnitude optimum puts the loop gain at "
                                "1/(2 T_σ), which gives ζ = 1/√2."),
    ):
        check.require(_relative(Kp, wrong) > 0.05, f"Kp = {Kp:.4g}: {hint}")
    check.require(Kp > 0, f"Kp = {Kp:.4g}: a negative gain turns the feedback into positive feedback.")
    check.require(_relative(Kp, tuned.Kp) <= _KP_TOLERANCE,
                  f"Kp = {Kp:.4g} does not give the magnitude optimum: with the slow pole cancelled, set the "
                  "gain of L = K/(s (T_σ s + 1)) to K = 1/(2 T_σ), T_σ the time constant that is left.")


def _require_design(check: Check, Kp, Ti) -> tuple[float, float]:
    Kp, Ti = as_number("Kp", Kp), as_number("Ti", Ti)
    _require_ti(check, Ti)
    _require_kp(check, Kp)
    return Kp, Ti


def task1(Kp, Ti) -> None:
    """Task 1: the PI controller of the speed by the magnitude optimum (gain ``Kp``, ``Ti`` in s)."""
    with Check("Task 1 (PI controller by the magnitude optimum)") as check:
        Kp, Ti = _require_design(check, Kp, Ti)
        check.passed(f"Ti cancels the slow pole and Kp = {Kp:.4g} puts the loop at the magnitude optimum")


def task2(Kp, Ti, t, omega, u) -> None:
    """Task 2: the speed ``omega`` and the voltage ``u`` of the closed loop after a unit speed step, over ``t``."""
    with Check("Task 2 (closed loop and its speed step response)") as check:
        try:
            Kp, Ti = _require_design(check, Kp, Ti)
        except CheckFailed as failure:
            raise CheckFailed(f"task 1 first — {failure}") from None
        t = as_time_grid(t, 0.003, "the step response has settled (it takes about 2 ms)",
                         "np.linspace(0, 0.005, 2001)", name="t_step")
        omega = as_signal("omega_step", omega, t.size)
        u = as_signal("u_step", u, t.size)
        loop = reference_loop(Kp, Ti)
        response = loop.simulate(t, r=1.0)
        motor = TASK.motor()
        open_step = sim.simulate(motor.A, motor.B, motor.C, motor.D, t, np.ones(t.size))[0]
        check.require(not np.allclose(omega, open_step, rtol=0.02, atol=1e-3),
                      "omega_step is the motor's open-loop response to 1 V: close the loop (the controller "
                      "acts on the error r − ω) and step the reference.")
        check.require(not np.allclose(omega, response.u, rtol=0.02, atol=1e-3),
                      "omega_step looks like the control voltage: the speed is the loop's output y.")
        require_signal(check, t, omega, response.y, "omega_step", 0.01,
                       "simulate the closed loop of your controller and the motor (input the reference, "
                       "output ω) for a unit step of the reference.", " rad/s")
        require_signal(check, t, u, response.u, "u_step", 0.01 * max(1.0, float(np.max(np.abs(response.u)))),
                       "u is the controller's output, K_p (e + ∫e/T_i), with e = r − ω.", " V")
        check.passed("the speed follows the reference step, with the controller's voltage")


def task3(Kp, Ti, overshoot, settling_time) -> None:
    """Task 3: the overshoot in % and the settling time (±2 % band) in s of the speed step response."""
    with Check("Task 3 (overshoot and settling time)") as check:
        try:
            Kp, Ti = _require_design(check, Kp, Ti)
        except CheckFailed as failure:
            raise CheckFailed(f"task 1 first — {failure}") from None
        overshoot = as_number("overshoot", overshoot)
        settling_time = as_number("settling_time", settling_time)
        t = np.linspace(0.0, 0.01, 20001)
        metrics = analysis.step_metrics(t, reference_loop(Kp, Ti).simulate(t, r=1.0).y, final_value=1.0)
        check.require(not (abs(overshoot - metrics.overshoot / 100.0) < 0.003),
                      f"overshoot = {overshoot:.3g}: give it in %, not as a fraction.")
        check.require(not (abs(overshoot - (100.0 + metrics.overshoot)) < 0.3),
                      f"overshoot = {overshoot:.3g} %: that is the peak in % of the final value; the overshoot "
                      "is how far the peak goes beyond it.")
        check.require(abs(overshoot - metrics.overshoot) <= 0.3,
                      f"overshoot = {overshoot:.3g} % is not that of your response: (peak − final value) / final "
                      "value, in %.")
        check.require(not (abs(settling_time / 1000.0 - metrics.settling_time) < 0.05 * metrics.settling_time),
                      f"settling_time = {settling_time:.3g}: that looks like milliseconds; give it in s.")
        check.require(abs(settling_time - metrics.settling_time) <= 0.05 * metrics.settling_time,
                      f"settling_time = {settling_time:.3g} s is not when your response enters the ±2 % band "
                      "around its final value for good (the last time it is outside the band).")
        check.passed(f"{overshoot:.2f} % overshoot (the magnitude optimum's e^(−π) = 4.3 %), settled in "
                     f"{1e3 * settling_time:.2f} ms")
