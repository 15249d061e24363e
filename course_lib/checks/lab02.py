"""Checks of lab 02, hands-on session 2: the DC motor, modelled two ways.

The task (slides, lecture ii): the DC motor ``L di/dt + R i = u - psi omega``,
``J domega/dt + B omega = psi i - M_L`` with R = 1 ohm, L = 0.0002 H,
psi = 0.04 V s/rad, B = 0.0001 N m s/rad and J = 0.00005 kg m^2. (1) build it
from blocks, the Simulink way; (2) as a transfer function and a state-space
model; (3) compare the step responses of both; (4) can the parameters make the
response oscillatory?
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import control
import numpy as np

from .. import analysis, models
from . import Check, CheckFailed, as_number, as_signal

__all__ = ["MotorTask", "TASK", "motor_poles", "reference_step", "task1", "task2", "task3", "task4",
           "PLAUSIBLE"]


@dataclass(frozen=True)
class MotorTask:
    """Values of hands-on session 2 (SI units)."""

    R: float = 1.0          # ohm, armature resistance
    L: float = 2e-4         # H, armature inductance
    psi: float = 0.04       # V s/rad = N m/A, motor constant
    B: float = 1e-4         # N m s/rad, viscous friction
    J: float = 5e-5         # kg m^2, rotor inertia
    t_final: float = 0.2    # s, long enough for the step response to settle

    def parameters(self) -> dict:
        """The motor's parameters by name (``R, L, psi, B, J``)."""
        values = asdict(self)
        values.pop("t_final")
        return values

    def motor(self) -> control.StateSpace:
        """The motor of the task (states ``(i, omega)``, inputs ``(u, M_L)``, output ``omega``)."""
        return models.dc_motor(**self.parameters())

    def speed_tf(self) -> control.TransferFunction:
        """``omega(s)/u(s) = psi / (L J s^2 + (J R + B L) s + B R + psi^2)`` of the slides."""
        R, L, psi, B, J = (self.R, self.L, self.psi, self.B, self.J)
        return control.tf([psi], [L * J, J * R + B * L, B * R + psi**2])


#: The hands-on values every check of lab 02 uses.
TASK = MotorTask()

#: Ranges a real DC motor's parameters lie in (SI units), from micro-motors to a few kilowatts.
PLAUSIBLE = {"R": (0.01, 50.0), "L": (1e-6, 1.0), "psi": (1e-3, 10.0), "B": (0.0, 1.0), "J": (1e-8, 10.0)}
#: Across parameters: some damping (a real motor has friction and eddy losses), and an electrical time
#: constant L/R of at most this many seconds.
MIN_DAMPING, MAX_ELECTRICAL_TIME_CONSTANT = 0.05, 0.1

_W = np.logspace(0, 6, 31)


def motor_poles(R, L, psi, B, J) -> np.ndarray:
    """Roots of the characteristic polynomial ``L J s^2 + (J R + B L) s + B R + psi^2``."""
    return np.roots([L * J, J * R + B * L, B * R + psi**2])


def reference_step(t) -> np.ndarray:
    """Speed omega(t) in rad/s after a 1 V step of u, by python-control on the grid ``t``."""
    t = np.asarray(t, dtype=float)
    response = control.forced_response(TASK.motor(), timepts=t, inputs=[np.ones_like(t), np.zeros_like(t)])
    return np.asarray(response.outputs).reshape(-1)


def _speed_channel(system, name: str) -> control.LTI:
    """The channel from the voltage ``u`` to the speed ``omega`` of the student's system."""
    if not isinstance(system, control.LTI):
        raise CheckFailed(f"{name} should be a python-control system (control.tf, control.ss or "
                          f"control.interconnect), got {type(system).__name__}.")
    if system.ninputs == 1 and system.noutputs == 1:
        return system
    inputs, outputs = system.input_labels, system.output_labels
    if "u" not in inputs or "omega" not in outputs:
        raise CheckFailed(f"{name} has inputs {inputs} and outputs {outputs}: name the voltage input 'u' "
                          "and the speed output 'omega' (or give a system with one input and one output).")
    return system[outputs.index("omega"), inputs.index("u")]


def _response(system) -> np.ndarray:
    return np.asarray(system.frequency_response(_W).complex).reshape(-1)


def _diagnose(given: control.LTI) -> str:
    """A hint naming the typical mistake whose frequency response the wrong model has."""
    R, L, psi, B, J = (TASK.R, TASK.L, TASK.psi, TASK.B, TASK.J)
    mistakes = {
        "the back-EMF psi*omega is added to the voltage instead of subtracted (positive feedback)":
            ([psi], [L * J, J * R + B * L, B * R - psi**2]),
        "the back-EMF feedback psi*omega is missing": ([psi], [L * J, J * R + B * L, B * R]),
        "the torque constant psi appears only once: the motor torque is psi*i and the back-EMF psi*omega":
            ([1.0], [L * J, J * R + B * L, B * R + psi]),
        "L and R are swapped in the armature: it is 1/(L s + R)": ([psi], [R * J, L * J + B * R, B * L + psi**2]),
        "the term B L of the s coefficient J R + B L is missing": ([psi], [L * J, J * R, B * R + psi**2]),
    }
    with np.errstate(all="ignore"):
        response = _response(given)
        for mistake, (num, den) in mistakes.items():
            wrong = _response(control.tf(num, den))
            if np.all(np.isfinite(response)) and np.max(np.abs(response - wrong) / np.abs(wrong)) <= 1e-3:
                return f"it looks as if {mistake}."
        gain = complex(np.asarray(given.frequency_response([1e-6]).complex).reshape(-1)[0])
    expected = float(np.real(control.dcgain(TASK.speed_tf())))
    if abs(gain - expected) <= 1e-3 * abs(expected):
        return ("its static gain is right but its dynamics are not: compare the coefficients of the "
                "denominator with L J, J R + B L and B R + psi^2.")
    return (f"its static gain is {abs(gain):.4g} rad/(V s), the motor's {expected:.4g}. Check each block: "
            "armature 1/(L s + R) from u - psi*omega to i, torque psi*i, rotor 1/(J s + B) from the torque "
            "to omega, and the task's values.")


def _require_motor(check: Check, system, name: str) -> control.LTI:
    channel = _speed_channel(system, name)
    given = _response(channel)
    expected = _response(TASK.speed_tf())
    error = np.max(np.abs(given - expected) / np.abs(expected)) if np.all(np.isfinite(given)) else np.inf
    check.require(error <= 1e-6, f"{name} is not the DC motor of the task from u to omega: " + _diagnose(channel))
    return channel


def task1(motor_blocks) -> None:
    """Task 1: the motor as an interconnection of blocks (the Simulink way).

    Parameters
    ----------
    motor_blocks : control.LTI
        The interconnected system, from the voltage ``u`` to the speed ``omega``
        (named so when it has more inputs or outputs).
    """
    with Check("Task 1 (motor from blocks)") as check:
        channel = _require_motor(check, motor_blocks, "motor_blocks")
        poles = channel.poles() if isinstance(channel, control.StateSpace) else control.ss(channel).poles()
        kind = "interconnection" if isinstance(motor_blocks, control.InterconnectedSystem) else "system"
        check.passed(f"your {kind} is the DC motor: poles {analysis.format_poles(poles)} 1/s.")


def task2(G, motor) -> None:
    """Task 2: the motor as a transfer function and as a state-space model.

    Parameters
    ----------
    G : control.TransferFunction
        ``omega(s)/u(s)`` written from the slides' formula.
    motor : control.StateSpace
        The state-space model (e.g. ``models.dc_motor`` with the task's values).
    """
    with Check("Task 2 (transfer function and state space)") as check:
        check.require(isinstance(G, control.TransferFunction),
                      f"G should be a transfer function (control.tf), got {type(G).__name__}.")
        check.require(isinstance(motor, control.StateSpace),
                      f"motor should be a state-space model (control.ss or models.dc_motor), got "
                      f"{type(motor).__name__}.")
        _require_motor(check, G, "G")
        _require_motor(check, motor, "motor")
        reference = models.dc_motor(**TASK.parameters())
        check.require(motor.nstates == 2 and np.allclose(motor.A, reference.A, rtol=1e-9),
                      "motor has the right behaviour but not the states (i, omega) in this order: row 1 is "
                      "L di/dt = -R i - psi omega + u, row 2 is J domega/dt = psi i - B omega - M_L.")
        gain = float(np.real(control.dcgain(TASK.speed_tf())))
        check.passed(f"G(s) and the state-space model are the same motor; static gain "
                     f"psi/(B R + psi^2) = {gain:.4g} rad/(V s).")


#: Agreement levels a verdict may name (words, so that they print the same everywhere).
_BOUNDS = ((1e-9, "1e-9"), (1e-6, "1e-6"), (1e-3, "1e-3"))


def _time(t) -> np.ndarray:
    t = as_signal("t", t)
    settle = 0.15
    if abs(t[0]) > 1e-12 or t[-1] < settle or np.any(np.diff(t) <= 0):
        raise CheckFailed(f"t should increase from 0 to at least {settle:g} s, so that the step response "
                          f"has settled; e.g. t = np.linspace(0, TASK.t_final, 1001).")
    return t


def task3(t, omega_blocks, omega_model) -> None:
    """Task 3: the step responses of both models (a 1 V step of u), compared.

    Parameters
    ----------
    t : array_like
        Time points in s, from 0.
    omega_blocks, omega_model : array_like
        Speed in rad/s of the block model (task 1) and of the transfer
        function or state-space model (task 2) at ``t``.
    """
    with Check("Task 3 (step responses compared)") as check:
        t = _time(t)
        expected = reference_step(t)
        final = float(expected[-1])
        for name, given in (("omega_blocks", omega_blocks), ("omega_model", omega_model)):
            given = as_signal(name, given, t.size)
            error = np.abs(given - expected)
            worst = int(np.argmax(error))
            check.require(
                error[worst] <= 5e-3 * abs(final),
                f"{name} is not the motor's response to a 1 V step: at t = {t[worst]:.3g} s it is "
                f"{given[worst]:.4g} rad/s, the model gives {expected[worst]:.4g} rad/s. Simulate the u -> omega "
                "channel with a unit step (control.step_response or control.forced_response).")
        difference = float(np.max(np.abs(np.asarray(omega_blocks, float).reshape(-1)
                                          - np.asarray(omega_model, float).reshape(-1))))
        relative = difference / abs(final)
        agreement = next((f"within {text}" for bound, text in _BOUNDS if relative < bound),
                         f"to {relative:.1g}")
        check.passed(f"both responses settle at {final:.4g} rad/s and agree {agreement} of the final value.")


def _sample_motors(count: int = 80, seed: int = 2) -> list[dict]:
    """Parameter sets spread over the plausible ranges (log-uniform), plus the task's own."""
    rng = np.random.default_rng(seed)
    sets = [TASK.parameters()]
    while len(sets) < count:
        values = {name: float(10 ** rng.uniform(np.log10(max(low, 1e-6)), np.log10(high)))
                  for name, (low, high) in PLAUSIBLE.items()}
        R, L, psi, B, J = (values[k] for k in ("R", "L", "psi", "B", "J"))
        discriminant = (J * R + B * L) ** 2 - 4 * L * J * (B * R + psi**2)
        if abs(discriminant) > 1e-3 * (J * R + B * L) ** 2:     # not too close to the boundary
            sets.append(values)
    return sets


def _oscillatory(values: dict) -> bool:
    return bool(np.any(np.abs(motor_poles(**values).imag) > 0.0))


def task4(is_oscillatory, params) -> None:
    """Task 4: when is the step response oscillatory, and a plausible motor for which it is.

    Parameters
    ----------
    is_oscillatory : callable
        ``is_oscillatory(R, L, psi, B, J) -> bool``, the condition derived from
        the characteristic polynomial.
    params : dict
        A physically plausible parameter set ``{"R", "L", "psi", "B", "J"}``
        (SI units) whose step response oscillates.
    """
    with Check("Task 4 (oscillatory motor)") as check:
        check.require(callable(is_oscillatory),
                      "is_oscillatory should be a function of (R, L, psi, B, J) that returns True or False.")
        for values in _sample_motors():
            try:
                verdict = bool(is_oscillatory(**values))
            except TypeError as error:
                raise CheckFailed(f"is_oscillatory(R=..., L=..., psi=..., B=..., J=...) failed: {error}") from None
            expected = _oscillatory(values)
            shown = ", ".join(f"{k} = {v:.3g}" for k, v in values.items())
            check.require(verdict == expected,
                          f"is_oscillatory says {verdict} for {shown}, but its poles are "
                          f"{analysis.format_poles(motor_poles(**values))}. The poles are complex when the "
                          "discriminant of L J s^2 + (J R + B L) s + B R + psi^2 is negative.")
        check.require(isinstance(params, dict) and set(params) == set(PLAUSIBLE),
                      f"params should be a dict with the keys {sorted(PLAUSIBLE)}.")
        values = {name: as_number(f"params[{name!r}]", value) for name, value in params.items()}
        for name, (low, high) in PLAUSIBLE.items():
            unit = {"R": "ohm", "L": "H", "psi": "V s/rad", "B": "N m s/rad", "J": "kg m^2"}[name]
            check.require(low <= values[name] <= high and (values[name] > 0 or name == "B"),
                          f"{name} = {values[name]:.3g} {unit} is outside what real DC motors have "
                          f"({low:g} to {high:g} {unit}).")
        check.require(values["L"] / values["R"] <= MAX_ELECTRICAL_TIME_CONSTANT,
                      f"L/R = {values['L'] / values['R']:.3g} s: an armature that slow is not a real motor "
                      f"(at most {MAX_ELECTRICAL_TIME_CONSTANT:g} s).")
        poles = motor_poles(**values)
        check.require(_oscillatory(values),
                      f"with these parameters the poles {analysis.format_poles(poles)} are real: the response "
                      "does not oscillate. Make the electrical time constant L/R larger than about a quarter "
                      "of the mechanical one J R/psi^2 (more L or psi, less J or R).")
        zeta = float(-poles[0].real / abs(poles[0]))
        check.require(zeta >= MIN_DAMPING, f"the damping ratio is {zeta:.3f}: a motor that barely damps its "
                      f"ringing is not plausible (at least {MIN_DAMPING:g}); keep some friction and resistance.")
        check.passed(f"the condition holds for all {len(_sample_motors())} test motors, and your motor has "
                     f"poles {analysis.format_poles(poles)} 1/s (damping ratio {zeta:.2f}).")
