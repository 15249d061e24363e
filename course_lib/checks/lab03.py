"""Checks of lab 03, hands-on session 3: a first-order ODE three ways.

The task (slides, lecture iii): ``2 y'(t) + y(t) = u(t)``, ``y(0) = 0``, excited
by a unit step ``u(t) = h(t)``. (1) Solve it in the time domain; (2) solve it in
the Laplace domain (partial fractions); (3) implement the back-transformed
solution and compare it with a simulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .answers import as_function, as_signal, as_time_grid
from .compare import agreement, require_signal
from .verdict import Check, CheckFailed

__all__ = ["FirstOrderTask", "TASK", "task1", "task2", "task3"]


@dataclass(frozen=True)
class FirstOrderTask:
    """Values of hands-on session 3: ``a y' + b y = u`` with a step of height ``step``."""

    a: float = 2.0          # s, coefficient of y'
    b: float = 1.0          # coefficient of y
    y0: float = 0.0         # initial value y(0)
    step: float = 1.0       # height of the input step
    t_final: float = 15.0   # s, over seven time constants

    @property
    def tau(self) -> float:
        """Time constant ``a / b`` in s."""
        return self.a / self.b

    def system(self) -> control.TransferFunction:
        """``G(s) = Y(s)/U(s) = 1 / (a s + b)``."""
        return control.tf([1.0], [self.a, self.b])



#: The hands-on values every check of lab 03 uses.
TASK = FirstOrderTask()


def _laplace_of_response(s):
    """``Y(s) = (step/s + a y0) / (a s + b)``, the transform of the task's response."""
    s = np.asarray(s, dtype=complex)
    return (TASK.step / s + TASK.a * TASK.y0) / (TASK.a * s + TASK.b)


def _reference_solution(t, y0: float | None = None, step: float | None = None) -> np.ndarray:
    """``y(t) = y0 e^(-t/tau) + (step/b) (1 - e^(-t/tau))``, the solution of the task's ODE."""
    t = np.asarray(t, dtype=float)
    y0 = TASK.y0 if y0 is None else y0
    step = TASK.step if step is None else step
    decay = np.exp(-t / TASK.tau)
    return y0 * decay + step / TASK.b * (1.0 - decay)


def _number(value: float) -> str:
    """A short number that prints the same on every machine (no -0, no rounding noise)."""
    return f"{round(float(value), 9) + 0.0:.3g}"


def _time(t) -> np.ndarray:
    return as_time_grid(t, 5 * TASK.tau, f"the response has settled (five time constants, {5 * TASK.tau:g} s)",
                        "np.linspace(0, TASK.t_final, 301)")


def task1(y_free, y_step, t) -> None:
    """Task 1: the solution in the time domain.

    Parameters
    ----------
    y_free : callable
        ``y_free(t, y0)``: the solution of the homogeneous ODE ``2 y' + y = 0``
        from ``y(0) = y0`` (the free, own dynamics).
    y_step : array_like
        The solution of ``2 y' + y = h(t)``, ``y(0) = 0`` at the points ``t``
        (from the homogeneous solution by variation of constants).
    t : array_like
        Time points in s, from 0.
    """
    with Check("Task 1 (time domain)") as check:
        t = _time(t)
        as_function("y_free", y_free, "y_free(t, y0)")
        for y0 in (1.0, -3.0, 0.5):
            try:
                free = np.asarray(y_free(t, y0), dtype=float)
            except (TypeError, ValueError) as error:
                raise CheckFailed(f"y_free(t, {y0:g}) failed: {error}. t is an array: use numpy "
                                  "functions such as np.exp, not math.exp.") from None
            require_signal(check, t, free, _reference_solution(t, y0=y0, step=0.0), f"y_free(t, {y0:g})", 1e-6,
                           "Try y = C e^(lambda t) in the homogeneous ODE: which lambda makes a y' + b y vanish, "
                           "and which C gives y(0) = y0?")
        require_signal(check, t, y_step, _reference_solution(t), "y_step", 1e-3,
                       "Put y = k(t) y_h(t) into the ODE: the terms with k cancel and leave k' = u / (a y_h); "
                       "integrate that with k(0) = y(0), analytically if you can.")
        check.passed(f"y(t) = 1 - e^(-t/{TASK.tau:g}): free dynamics e^(-t/{TASK.tau:g}) plus the forced "
                     f"response, which settles at {TASK.step / TASK.b:g}.")


def _adds_up(s, residues, poles, constant, expected) -> bool:
    """Whether ``sum r / (s - p) + constant`` equals ``expected`` at the test points ``s``."""
    given = np.sum(residues[None, :] / (s[:, None] - poles[None, :]), axis=1) + constant
    return bool(np.allclose(given, expected, rtol=1e-8, atol=1e-12))


def _leading_coefficients(poles) -> np.ndarray:
    """The leading coefficient of each pole's factor in s (a s + b): a for the pole of G, 1 for the step's."""
    return np.where(np.abs(poles) < 1e-12, 1.0, TASK.a)


def task2(residues, poles, direct=0.0) -> None:
    """Task 2: the solution in the Laplace domain, as partial fractions.

    ``Y(s) = sum_i residues[i] / (s - poles[i]) + direct``, as
    ``scipy.signal.residue`` returns it (``direct`` may be its empty array):
    each term over a monic ``s - p``. A residue read off a term ``r / (a s + b)``
    (for example from the factor ``2 s + 1``) is named as such in the hint:
    that term is ``(r / a) / (s + b / a)``.

    Parameters
    ----------
    residues, poles : array_like
        Residues and poles of ``Y(s) = U(s) G(s)``.
    direct : float or array_like, optional
        The polynomial (here constant) part; 0 for a strictly proper ``Y(s)``.
    """
    with Check("Task 2 (Laplace domain)") as check:
        try:
            residues = np.atleast_1d(np.asarray(residues, dtype=complex))
            poles = np.atleast_1d(np.asarray(poles, dtype=complex))
            direct = np.atleast_1d(np.asarray(direct, dtype=complex))
        except (TypeError, ValueError):
            raise CheckFailed("residues, poles and direct should be numbers or arrays of numbers.") from None
        check.require(residues.ndim == poles.ndim == 1 and residues.size == poles.size,
                      "residues and poles should be two arrays of the same length, one residue per pole.")
        check.require(direct.size <= 1, "Y(s) is strictly proper: there is no polynomial part beyond a constant.")
        constant = complex(direct[0]) if direct.size else 0.0
        expected_poles = np.array([0.0, -TASK.b / TASK.a])
        check.require(
            poles.size == 2 and np.allclose(np.sort_complex(poles), np.sort_complex(expected_poles), atol=1e-9),
            "Y(s) = U(s) G(s) has the poles of G(s) and those of the step's transform U(s); you gave "
            f"{[_number(p.real) if abs(p.imag) < 1e-12 else str(np.round(p, 6)) for p in poles]}.")
        s = np.array([0.3 + 1.0j, 2.0, -1.0 + 0.5j, 5.0j, -3.0])
        expected = _laplace_of_response(s)
        check.require(not _adds_up(s, residues / _leading_coefficients(poles), poles, constant, expected)
                      or _adds_up(s, residues, poles, constant, expected),
                      f"your numbers are the numerators over the factors s and {TASK.a:g} s + {TASK.b:g} (a term "
                      f"r/({TASK.a:g} s + {TASK.b:g})); a residue is the numerator over a monic s - p. Divide "
                      "numerator and denominator by the leading coefficient: r/(a s + b) = (r/a)/(s + b/a).")
        check.require(_adds_up(s, residues, poles, constant, expected),
                      "the partial fractions do not add up to Y(s) = 1/(s (2 s + 1)): compute each residue as "
                      "lim (s - p) Y(s) for s -> p (cover-up rule), or use scipy.signal.residue.")
        pairs = sorted(zip(residues, poles), key=lambda pair: -pair[1].real)
        shown = ", ".join(f"residue {_number(r.real)} at s = {_number(p.real)}" for r, p in pairs)
        check.passed(f"{shown}: y(t) = 1 - e^(-t/{TASK.tau:g}).")


def task3(t, y_laplace, y_sim) -> None:
    """Task 3: the back-transformed solution, implemented, against a simulation.

    Parameters
    ----------
    t : array_like
        Time points in s, from 0.
    y_laplace : array_like
        The inverse transform of task 2, evaluated at ``t``.
    y_sim : array_like
        A simulation of the system (e.g. ``control.step_response`` or
        ``scipy.integrate.solve_ivp``) at ``t``.
    """
    with Check("Task 3 (implementation against simulation)") as check:
        t = _time(t)
        expected = _reference_solution(t)
        require_signal(check, t, y_laplace, expected, "y_laplace", 1e-6,
                       "y(t) is the sum of residue * e^(pole t) over the partial fractions of task 2.")
        require_signal(check, t, y_sim, expected, "y_sim", 1e-3,
                       f"Simulate G(s) = 1/({TASK.a:g} s + {TASK.b:g}) with a unit step on the same time points; "
                       "with scipy's solve_ivp, tighten rtol and atol (e.g. 1e-8), or use control.step_response.")
        difference = float(np.max(np.abs(as_signal("y_laplace", y_laplace) - as_signal("y_sim", y_sim))))
        check.passed(f"the formula and the simulation agree to {agreement(difference)}.")
