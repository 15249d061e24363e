"""Analysis of linear systems: stability, step-response metrics, margins.

These wrap python-control where it has the routine (``step_info``,
``stability_margins``) and add what the course needs around it: a verdict on
stability with a tolerance, metrics of a response that was simulated already
(for example the part of a run before a disturbance arrives), and a fast
frequency response on a fixed grid for the explorers.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

__all__ = [
    "StepMetrics",
    "Margins",
    "is_stable",
    "step_metrics",
    "loop_margins",
    "frequency_response",
    "format_poles",
]

#: Real parts above ``-STABILITY_TOL`` count as not asymptotically stable.
STABILITY_TOL = 1e-9


def is_stable(poles, tol: float = STABILITY_TOL) -> bool:
    """Whether all ``poles`` lie strictly in the left half plane.

    Parameters
    ----------
    poles : array_like of complex, or control.LTI
        Poles, or a system whose poles are taken.
    tol : float, optional
        A pole with real part above ``-tol`` counts as unstable (a pole on the
        imaginary axis is not asymptotically stable).

    Returns
    -------
    bool
    """
    if isinstance(poles, control.LTI):
        poles = poles.poles()
    poles = np.asarray(poles)
    return bool(poles.size == 0 or np.all(poles.real < -tol))


@dataclass(frozen=True)
class StepMetrics:
    """Numbers that describe a step response (times in s, overshoot in %).

    ``settling_time`` is ``nan`` when the response has not entered and stayed in
    the 2 % band by the end of the data; ``rise_time`` is ``nan`` when it never
    reaches 90 % of the final value.
    """

    overshoot: float
    rise_time: float
    settling_time: float
    peak: float
    final_value: float
    steady_state_error: float


def step_metrics(t, y, final_value: float, reference: float | None = None,
                 settling_band: float = 0.02) -> StepMetrics:
    """Metrics of a simulated step response, measured against its final value.

    Parameters
    ----------
    t : array_like
        Time points in s, increasing, starting at the step.
    y : array_like
        Response at the time points.
    final_value : float
        The value the response settles to (for a stable loop, the DC gain times
        the step size). The overshoot and the settling band refer to it.
    reference : float, optional
        The commanded value; the steady-state error is ``reference - final_value``.
        Defaults to ``final_value`` (error 0).
    settling_band : float, optional
        Half-width of the settling band as a fraction of the step (0.02 = 2 %).

    Returns
    -------
    StepMetrics
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1 or t.size < 2:
        raise ValueError("t and y must be 1-D arrays of the same length (at least 2 points).")
    if reference is None:
        reference = final_value
    error = float(reference - final_value)
    if not np.all(np.isfinite(y)):
        nan = float("nan")
        return StepMetrics(nan, nan, nan, nan, final_value, error)
    step = final_value - y[0]
    progress = (y - y[0]) / step if step != 0 else np.zeros_like(y)
    if not np.any(progress >= 0.9):
        # Never reaches 90 % of the step: no rise or settling time (step_info cannot say so).
        nan = float("nan")
        return StepMetrics(0.0, nan, nan, float(np.max(np.abs(y))), float(final_value), error)
    info = control.step_info(y, timepts=t - t[0], final_output=final_value,
                             SettlingTimeThreshold=settling_band)
    settled = abs(y[-1] - final_value) <= settling_band * abs(step)
    return StepMetrics(
        overshoot=float(info["Overshoot"]),
        rise_time=float(info["RiseTime"]),
        settling_time=float(info["SettlingTime"]) if settled else float("nan"),
        peak=float(info["Peak"]),
        final_value=float(final_value),
        steady_state_error=error,
    )


@dataclass(frozen=True)
class Margins:
    """Stability margins of a loop transfer function.

    ``gain_margin`` is a factor (``inf`` when the phase never crosses -180 deg),
    ``phase_margin`` in degrees (``inf`` when |L| never crosses 1); the crossover
    frequencies are in rad/s (``nan`` when there is no crossover).
    """

    gain_margin: float
    phase_margin: float
    phase_crossover: float
    gain_crossover: float

    @property
    def gain_margin_db(self) -> float:
        """Gain margin in dB."""
        with np.errstate(divide="ignore"):
            return float(20.0 * np.log10(self.gain_margin))


def loop_margins(loop: control.LTI) -> Margins:
    """Gain and phase margins of the loop transfer ``loop`` (L = C P).

    Parameters
    ----------
    loop : control.LTI
        The open-loop transfer from the control error to the measured output.

    Returns
    -------
    Margins
    """
    gm, pm, _, w_pc, w_gc, _ = control.stability_margins(loop)
    return Margins(float(gm), float(pm), float(w_pc), float(w_gc))


def frequency_response(A, B, C, D, omega) -> np.ndarray:
    """Complex frequency response ``C (j w I - A)^-1 B + D`` of a SISO system.

    Solves all frequencies in one batched linear solve, which is what makes a
    Bode plot cheap to refresh while a slider moves.

    Parameters
    ----------
    A, B, C, D : array_like
        State-space matrices of a single-input single-output system.
    omega : array_like
        Frequencies in rad/s.

    Returns
    -------
    numpy.ndarray
        The complex response at each frequency.
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    B = np.asarray(B, dtype=float).reshape(-1, 1)
    C = np.asarray(C, dtype=float).reshape(1, -1)
    D = float(np.asarray(D, dtype=float).reshape(()))
    omega = np.asarray(omega, dtype=float)
    n = A.shape[0]
    if n == 0:
        return np.full(omega.shape, D, dtype=complex)
    s_minus_a = 1j * omega[:, None, None] * np.eye(n) - A
    with np.errstate(all="ignore"):
        x = np.linalg.solve(s_minus_a, np.broadcast_to(B, (omega.size, n, 1)))
    return (C @ x)[:, 0, 0] + D


def format_poles(poles, digits: int = 3) -> str:
    """Poles as text a student reads: real ones as numbers, complex pairs as ``a ± bj``.

    Values are rounded to ``digits`` significant digits, and a negative zero
    prints as 0, so the text is the same on every machine.

    Parameters
    ----------
    poles : array_like of complex
        The poles.
    digits : int, optional
        Significant digits.

    Returns
    -------
    str
        For example ``"-0.8 ± 0.4j"`` or ``"-1, -1"``; ``"none"`` for no poles.
    """
    def number(value: float) -> str:
        text = f"{value:.{digits}g}"
        return "0" if float(text) == 0.0 else text

    poles = np.atleast_1d(np.asarray(poles, dtype=complex))
    shown = []
    for pole in sorted(poles, key=lambda p: (-round(p.real, 9), -p.imag)):
        if abs(pole.imag) <= 1e-9 * max(1.0, abs(pole)):
            shown.append(number(pole.real))
        elif pole.imag > 0:
            shown.append(f"{number(pole.real)} ± {number(pole.imag)}j")
    return ", ".join(shown) if shown else "none"
