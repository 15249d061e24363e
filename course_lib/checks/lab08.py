"""Checks of lab 08, hands-on session 8: P position control of the DC motor, Routh and root locus.

The task (slides, lecture viii): the DC motor with the position output phi, R = 1,
L = 0.0002, Psi = 0.04, B = 0.0001, J = 0.00005. (1) The loop transfer function of
proportional position control, ``L(s) = Kp P(s)``, with ``Kp > 0`` unknown; (2) the
range of ``Kp`` for which the closed loop is stable, by Routh's criterion; (3) the same
range from the root locus: the gain at which the branches cross the imaginary axis,
and the frequency of the crossing.

The references are computed here from the motor model (the Routh bound with sympy),
never pasted. Any route passes — symbolic, numeric bisection, the root locus, the gain
margin of ``L`` at ``Kp = 1`` read at the phase crossover — and the usual slips (the
speed output, the closed loop instead of the loop, a sign lost, rounded coefficients,
the inequality turned round, the arguments swapped, a bound in dB or in Hz, a complex
pole instead of its frequency, the margin read at the gain crossover) get a hint that
names them.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .. import analysis, models
from . import Check, CheckFailed, as_number, as_system

__all__ = ["PositionTask", "TASK", "task1", "task2", "task3"]


@dataclass(frozen=True)
class PositionTask:
    """Values of hands-on session 8 (SI units: ohm, H, V s/rad, N m s/rad, kg m^2)."""

    R: float = 1.0
    L: float = 0.0002
    psi: float = 0.04
    B: float = 0.0001
    J: float = 0.00005

    def motor(self, output: str = "position") -> control.StateSpace:
        """The motor from the voltage ``u`` to ``phi`` (states i, omega, phi), or to another output."""
        full = models.dc_motor(R=self.R, L=self.L, psi=self.psi, B=self.B, J=self.J, output=output)
        return analysis.channel(full, "u", full.output_labels[0])

    def loop(self, Kp: float) -> control.StateSpace:
        """The loop transfer ``L(s) = Kp P(s)`` of P position control."""
        return float(Kp) * self.motor()

    def characteristic(self, Kp):
        """Coefficients of ``L J s^3 + (R J + B L) s^2 + (R B + psi^2) s + Kp psi`` (Kp may be a symbol)."""
        R, L, psi, B, J = self.R, self.L, self.psi, self.B, self.J
        return [L * J, R * J + B * L, R * B + psi**2, Kp * psi]

    def routh_range(self) -> tuple[float, float]:
        """The Routh range ``Kp_min < Kp < Kp_max`` of the closed loop, computed with sympy."""
        import sympy

        Kp = sympy.Symbol("K_p", positive=True)
        exact = lambda x: sympy.Rational(repr(float(x)))         # the decimal values, exactly
        coefficients = [exact(c) for c in self.characteristic(1.0)[:3]] + [Kp * exact(self.psi)]
        column = analysis.routh_table(coefficients)[:, 0]
        bounds = [sympy.solve(sympy.Eq(c, 0), Kp) for c in column if c.free_symbols]
        upper = min(float(b) for found in bounds for b in found if float(b) > 0)
        return 0.0, upper

    def crossing(self) -> tuple[float, float]:
        """Where the root locus crosses the imaginary axis: the gain and the frequency (rad/s) there."""
        a3, a2, a1, _ = self.characteristic(1.0)
        omega = float(np.sqrt(a1 / a3))             # a3 (j w)^3 + a1 (j w) = 0 on the axis
        return self.routh_range()[1], omega


#: The hands-on values every check of lab 08 uses.
TASK = PositionTask()

_OMEGA = np.logspace(0, 5, 120)        # rad/s: the mechanical (34 rad/s) and the electrical pole (5e3 rad/s)
_GAINS = (1.0, 50.0, 300.0)            # Kp at which a function of Kp is called: below and above the bound


def _response(system, omega=_OMEGA) -> np.ndarray:
    return analysis.system_response(control.ss(system), omega)


def _multiple_of(given: np.ndarray, reference: np.ndarray) -> complex | None:
    """The constant c with given = c * reference on the grid, or None."""
    with np.errstate(all="ignore"):
        ratio = given / reference
    if not np.all(np.isfinite(ratio)):
        return None
    c = complex(np.median(ratio.real) + 1j * np.median(ratio.imag))
    return c if c != 0 and np.allclose(ratio, c, rtol=1e-6, atol=1e-9 * abs(c)) else None


def _what_it_is(response: np.ndarray, Kp: float | None) -> str:
    """A hint for a response that is not ``Kp P``: the usual slips, recognised by their frequency response."""
    position = _response(TASK.motor())
    speed = _response(TASK.motor("speed"))
    if _multiple_of(response, speed) is not None:
        return ("that is a multiple of the transfer function to the speed ω: the output is the angle φ, the "
                "integral of ω (one more pole, at s = 0).")
    with np.errstate(all="ignore"):
        opened = response / (1.0 - response)        # if response = T = L / (1 + L), this is L
        opened_positive = response / (1.0 + response)   # if response = L / (1 - L), this is L
    if _multiple_of(opened, position) is not None:
        return ("that is the closed loop L/(1 + L) (the transfer from the reference to φ): the loop transfer "
                "function is the open loop, controller times plant, L = Kp P(s).")
    if _multiple_of(opened_positive, position) is not None:
        return ("that is the closed loop of positive feedback, L/(1 − L): the sign at the summing point is wrong, "
                "and the loop transfer function is the open loop, controller times plant, L = Kp P(s).")
    c = _multiple_of(response, position)
    if c is not None and abs(c.imag) <= 1e-6 * abs(c) and c.real < 0:
        return ("that is −Kp P(s): the sign is wrong. The minus of negative feedback belongs to the summing point "
                "(1 + L in the closed loop), not to L = Kp P(s).")
    if c is not None and Kp is not None:
        return (f"at Kp = {Kp:g} it is the motor's transfer function u → φ times {c.real:.4g}, not times Kp: "
                "L(s) = Kp P(s) (the controller's gain in front of the plant).")
    with np.errstate(all="ignore"):
        ratio = response / (position * (1.0 if Kp is None else Kp))
    if np.all(np.isfinite(ratio)):
        c = np.median(ratio)
        deviation = float(np.max(np.abs(ratio / c - 1.0))) if c != 0 else np.inf
        if deviation < 0.05 and abs(c.imag) <= 0.05 * abs(c) and c.real > 0:
            return (f"close to Kp P(s) but not equal (it differs by up to {100 * deviation:.2g} % over the "
                    "frequencies): rounded coefficients? Keep the exact values of R, L, ψ, B, J through the "
                    "derivation.")
    return ("it is not the loop transfer function of P position control: L(s) = Kp ψ / (s ((L s + R)(J s + B) + "
            "ψ²)); check the output (φ), the back-EMF term ψ² and the input (the voltage u, not M_L).")


def _siso(name: str, value) -> control.LTI:
    system = as_system(name, value)
    if system.ninputs != 1 or system.noutputs != 1:
        raise CheckFailed(f"{name} should have one input (the control error, or u) and one output (φ); "
                          f"it has {system.ninputs} inputs and {system.noutputs} outputs: take the channel u → φ.")
    return system


def task1(loop_transfer) -> None:
    """Task 1: ``loop_transfer(Kp)``, a function returning ``L(s) = Kp P(s)`` — or ``L`` at one gain ``Kp``."""
    with Check("Task 1 (loop transfer function of P position control)") as check:
        position = _response(TASK.motor())
        if callable(loop_transfer) and not isinstance(loop_transfer, control.LTI):
            for Kp in _GAINS:
                try:
                    system = _siso(f"loop_transfer({Kp:g})", loop_transfer(Kp))
                except CheckFailed:
                    raise
                except Exception as error:          # the student's function failed: say where
                    raise CheckFailed(f"loop_transfer({Kp:g}) raised {type(error).__name__}: {error}") from None
                response = _response(system)
                if not np.allclose(response, Kp * position, rtol=1e-6, atol=0.0):
                    raise CheckFailed(f"loop_transfer({Kp:g}): " + _what_it_is(response, Kp))
            check.passed("L(s) = Kp ψ / (s ((L s + R)(J s + B) + ψ²)) for every Kp tried")
            return
        system = _siso("loop_transfer", loop_transfer)
        response = _response(system)
        c = _multiple_of(response, position)
        if c is None or abs(c.imag) > 1e-6 * abs(c) or c.real <= 0:
            raise CheckFailed("loop_transfer: " + _what_it_is(response, None))
        check.passed(f"L(s) = Kp P(s) with Kp = {c.real:.4g} (a function of Kp shows the whole task)")


def _refuse_complex(name: str, value, what: str) -> None:
    """A complex answer (a pole, an entry of ``np.roots``) gets a sentence before any cast drops its imaginary part."""
    if isinstance(value, (str, bytes)) or value is None:
        return
    try:
        complex_valued = np.iscomplexobj(np.asarray(value))
    except (TypeError, ValueError):
        return
    if complex_valued:
        raise CheckFailed(f"{name} = {value!r} is a complex number; {what}")


def _as_bound(name: str, value) -> float:
    """A bound: a finite number, or infinity (``np.inf``) for "no bound"."""
    _refuse_complex(name, value, "a bound on the gain is a real number.")
    try:
        number = float(np.asarray(value, dtype=float).reshape(()))
    except (TypeError, ValueError):
        raise CheckFailed(f"{name} should be a single number, got {value!r}.") from None
    if np.isnan(number):
        raise CheckFailed(f"{name} should be a number, got {value!r}.")
    return number


def task2(Kp_min, Kp_max) -> None:
    """Task 2: the Routh range ``Kp_min < Kp < Kp_max`` of stable closed loops."""
    with Check("Task 2 (Routh range of Kp)") as check:
        low, high = _as_bound("Kp_min", Kp_min), _as_bound("Kp_max", Kp_max)
        _, upper = TASK.routh_range()
        near = lambda value, reference, rtol=3e-3: np.isfinite(value) and abs(value - reference) <= rtol * abs(reference)
        if near(low, upper) and abs(high) <= 1e-3 * upper:
            raise CheckFailed("Kp_min and Kp_max are swapped: the lower end of the range comes first, "
                              "task2(Kp_min, Kp_max).")
        if near(low, -upper) and abs(high) <= 1e-3 * upper or near(high, -upper):
            raise CheckFailed("the range has the wrong sign: Kp > 0 is given, and with Kp > 0 every first-column "
                              "element must be positive (the last one is Kp ψ).")
        if near(low, upper) and not np.isfinite(high):
            raise CheckFailed("the inequality is turned round: those gains make the first column change sign "
                              "(two roots in the right half plane); the stable range lies below the bound.")
        check.require(abs(low) <= 1e-3 * upper,
                      f"Kp_min = {low:.4g}: the lower end comes from the last element of the first column, "
                      "Kp ψ > 0.")
        if not np.isfinite(high):
            raise CheckFailed("with position output the range has an upper bound: the closed-loop polynomial is of "
                              "third order (an integrator more than with the speed output); see the s^1 row.")
        if near(high, 20.0 * np.log10(upper)):
            raise CheckFailed("Kp_max looks like a value in dB: a gain bound is a factor, 10^(dB/20).")
        if near(high, upper * TASK.psi):
            raise CheckFailed("Kp_max looks like the bound on Kp ψ (the last coefficient of the polynomial): "
                              "divide by ψ to get the bound on Kp.")
        a3, a2, a1, _ = TASK.characteristic(1.0)
        without_emf = a2 * TASK.R * TASK.B / (a3 * TASK.psi)
        if near(high, without_emf):
            raise CheckFailed("Kp_max is what the s^1 row gives without the back-EMF: the coefficient of s is "
                              "R B + ψ², not R B.")
        check.require(near(high, upper),
                      f"Kp_max = {high:.4g} is not where the s^1 row of the Routh array changes sign: write the "
                      "characteristic polynomial as a0 s^3 + a1 s^2 + a2 s + a3 (a3 holds Kp), form the array and "
                      "require the first element of the s^1 row to be positive.")
        check.passed(f"the closed loop is stable for {low:.4g} < Kp < {high:.6g}")


def task3(Kp_crit, omega_crit) -> None:
    """Task 3: from the root locus, the gain where the branches cross the imaginary axis and the frequency there."""
    with Check("Task 3 (the crossing of the root locus)") as check:
        _refuse_complex("Kp_crit", Kp_crit, "the gain is a real number (take the real part if the imaginary part "
                                            "is only rounding).")
        _refuse_complex("omega_crit", omega_crit, "the crossing is at s = ±jω: take the imaginary part of the "
                                                  "pole, a frequency in rad/s.")
        gain, omega = as_number("Kp_crit", Kp_crit), as_number("omega_crit", omega_crit)
        reference_gain, reference_omega = TASK.crossing()
        near = lambda value, reference, rtol=0.02: abs(value - reference) <= rtol * abs(reference)
        if near(gain, reference_omega) and near(omega, reference_gain):
            raise CheckFailed("Kp_crit and omega_crit are swapped: the gain comes first, task3(Kp_crit, omega_crit).")
        if near(gain, 20.0 * np.log10(reference_gain)):
            raise CheckFailed("Kp_crit looks like a gain margin in dB: the gain at the crossing is a factor, "
                              "10^(dB/20).")
        check.require(gain > 0, "Kp_crit should be the positive gain at which two branches reach the imaginary "
                                "axis.")
        check.require(near(gain, reference_gain),
                      f"at Kp = {gain:.4g} the closed-loop poles are not on the imaginary axis: find the gain at "
                      "which the real part of the complex pair changes sign (or the gain margin of L at Kp = 1, "
                      "read where the phase is -180°).")
        check.require(omega > 0, "omega_crit should be the positive frequency ω of the crossing s = ±jω, in rad/s.")
        if near(omega, reference_omega / (2.0 * np.pi)):
            raise CheckFailed("omega_crit looks like a frequency in Hz: the imaginary part of the pole is in rad/s.")
        if near(omega, reference_omega**2):
            raise CheckFailed("omega_crit looks like ω²: the crossing is at s = ±jω, take the square root.")
        with np.errstate(all="ignore"):
            margins = analysis.loop_margins(control.tf(TASK.loop(1.0)))
        if near(omega, margins.gain_crossover):
            raise CheckFailed("omega_crit is the gain crossover of L at Kp = 1 (where |L| = 1): the crossing of the "
                              "locus is where the phase of L is -180° (the phase crossover).")
        check.require(near(omega, reference_omega),
                      f"omega_crit = {omega:.4g} rad/s is not where the branches cross the imaginary axis: it is "
                      "the imaginary part of the closed-loop poles at Kp_crit.")
        check.passed(f"the branches cross the imaginary axis at Kp ≈ {gain:.4g}, s = ±j {omega:.4g} rad/s")
