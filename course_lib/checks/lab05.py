"""Checks of lab 05, hands-on session 5: the DC motor's state space, canonical forms and Kalman form.

The task (slides, lecture v): the DC motor without load ``M_L`` with R = 1, L = 0.0002,
Psi = 0.04, B = 0.0001, J = 0.00005. (1) The state-space model; (2) the controllable
canonical form; (3) the observable canonical form; (4) the Kalman canonical form and the
eigenvalues of the system matrix.

The checks compare invariants — the transfer function u -> omega, the eigenvalues, the
structure of a form — never one particular matrix where several are right. Both the
slides' convention (coefficients in the last row or column) and python-control's
(``canonical_form``: coefficients in the first row or column) are canonical forms.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .. import analysis, models
from . import Check, CheckFailed, as_state_space, compare_systems

__all__ = ["MotorTask", "TASK", "task1", "task2", "task3", "task4"]


@dataclass(frozen=True)
class MotorTask:
    """Values of hands-on session 5 (SI units: ohm, H, V s/rad, N m s/rad, kg m^2)."""

    R: float = 1.0
    L: float = 0.0002
    psi: float = 0.04
    B: float = 0.0001
    J: float = 0.00005

    def motor(self) -> control.StateSpace:
        """The motor without load: input ``u``, output ``omega``, states ``(i, omega)``."""
        full = models.dc_motor(R=self.R, L=self.L, psi=self.psi, B=self.B, J=self.J)
        return control.ss(full.A, full.B[:, :1], full.C, full.D[:, :1], states=["i", "omega"],
                          inputs=["u"], outputs=["omega"], name="dc_motor")

    def characteristic(self) -> np.ndarray:
        """``1, a1, a0`` of ``s^2 + a1 s + a0``, the motor's characteristic polynomial."""
        return np.poly(self.motor().A)


#: The hands-on values every check of lab 05 uses.
TASK = MotorTask()

_OMEGA = np.logspace(0, 6, 300)      # rad/s: the mechanical pole (34 rad/s) and the electrical one (5e3 rad/s)


def _system(name: str, A, B, C, D):
    return as_state_space(A, B, C, D, 2, f"the {name}", "current and speed")


def _same_motor(check: Check, name: str, A, B, C, D) -> None:
    """Require the poles and the transfer function u -> omega of the motor."""
    motor = TASK.motor()
    poles = np.sort_complex(np.linalg.eigvals(A))
    expected = np.sort_complex(motor.poles())
    check.require(np.allclose(poles, expected, rtol=1e-6),
                  f"the eigenvalues of A of the {name} are {analysis.format_poles(poles)}, not the motor's: "
                  "a similarity transformation keeps them (the characteristic polynomial is invariant).")
    comparison = compare_systems(control.ss(A, B, C, D), motor, omega=_OMEGA)
    if not comparison.same():
        ratio = comparison.dc_gain / comparison.expected_dc_gain
        given = analysis.frequency_response(A, B, C, D, _OMEGA)
        wanted = analysis.frequency_response(motor.A, motor.B, motor.C, motor.D, _OMEGA)
        if ratio != 0 and np.allclose(given, ratio * wanted, rtol=1e-6):
            sign = " and the sign" if ratio < 0 else ""
            raise CheckFailed(f"the {name} has the motor's poles and the shape of its response, but not its gain"
                              f"{sign}: check the input and output vectors (the numerator belongs in one of them, "
                              "once) and the signs and places of the coupling terms of A.")
        raise CheckFailed(f"the {name} has the motor's poles but another transfer function u → ω: check B and C.")


def task1(A, B, C, D) -> None:
    """Task 1: the motor's state-space model (any states), input u, output omega."""
    with Check("Task 1 (state-space model of the DC motor)") as check:
        A, B, C, D = _system("model", A, B, C, D)
        check.require(abs(D[0, 0]) < 1e-12, "D should be 0: the voltage reaches the speed only through the "
                                            "current and the rotor.")
        _same_motor(check, "model", A, B, C, D)
        check.passed("eigenvalues and the transfer function u → ω are the motor's")


def _companion_kind(A, B, C, kind: str) -> str | None:
    """Which convention a canonical form follows ('slides' or 'python-control'), or None."""
    n = A.shape[0]
    a = TASK.characteristic()[1:]                        # a(n-1), ..., a0
    ones_above, ones_below = np.eye(n, k=1), np.eye(n, k=-1)
    if kind == "controllable":
        slides = np.vstack([ones_above[:-1], -a[::-1]])
        first_row = np.vstack([-a, ones_below[1:]])
        e_last, e_first = np.eye(n)[-1], np.eye(n)[0]
        if np.allclose(A, slides, rtol=1e-8, atol=1e-9) and np.allclose(B.ravel(), e_last, atol=1e-12):
            return "slides"
        if np.allclose(A, first_row, rtol=1e-8, atol=1e-9) and np.allclose(B.ravel(), e_first, atol=1e-12):
            return "python-control"
    else:
        slides = np.hstack([ones_below[:, :-1], -a[::-1].reshape(n, 1)])
        first_column = np.hstack([-a.reshape(n, 1), ones_above[:, 1:]])
        e_last, e_first = np.eye(n)[-1], np.eye(n)[0]
        if np.allclose(A, slides, rtol=1e-8, atol=1e-9) and np.allclose(C.ravel(), e_last, atol=1e-12):
            return "slides"
        if np.allclose(A, first_column, rtol=1e-8, atol=1e-9) and np.allclose(C.ravel(), e_first, atol=1e-12):
            return "python-control"
    return None


def _form(name: str, kind: str, A, B, C, D) -> str:
    with Check(f"Task {2 if kind == 'controllable' else 3} ({name})") as check:
        A, B, C, D = _system(name, A, B, C, D)
        _same_motor(check, name, A, B, C, D)
        convention = _companion_kind(A, B, C, kind)
        vector = "B" if kind == "controllable" else "C"
        check.require(convention is not None,
                      f"the matrices describe the motor but are not in the {name}: A should be a companion "
                      f"matrix ({'ones above the diagonal, the coefficients in the last row' if kind == 'controllable' else 'ones below the diagonal, the coefficients in the last column'}) "
                      f"and {vector} a unit vector — see section {4 if kind == 'controllable' else 5} of the lab "
                      "for the transformation.")
        where = "the slides' convention" if convention == "slides" else "python-control's convention"
        check.passed(f"{name} in {where}, with the motor's transfer function")
    return convention


def task2(A_c, b_c, c_c, d_c) -> None:
    """Task 2: the controllable canonical form of the motor."""
    _form("controllable canonical form", "controllable", A_c, b_c, c_c, d_c)


def task3(A_o, b_o, c_o, d_o) -> None:
    """Task 3: the observable canonical form of the motor."""
    _form("observable canonical form", "observable", A_o, b_o, c_o, d_o)


def task4(A_k, B_k, C_k, sizes, eigenvalues) -> None:
    """Task 4: the Kalman canonical form (its matrices and the sizes of its four parts), and eig(A)."""
    with Check("Task 4 (Kalman canonical form and eigenvalues)") as check:
        A_k, B_k, C_k, _ = _system("Kalman form", A_k, B_k, C_k, 0.0)
        message = ("sizes should be four whole numbers: the states that are controllable and observable, "
                   "controllable only, observable only, neither.")
        if isinstance(sizes, str):
            raise CheckFailed(message)
        try:
            values = [float(s) for s in sizes]
        except (TypeError, ValueError):
            raise CheckFailed(message) from None
        if any(v != round(v) for v in values):
            raise CheckFailed(message)
        sizes = tuple(int(v) for v in values)
        check.require(len(sizes) == 4 and sum(sizes) == 2,
                      f"sizes should be four numbers that add up to the motor's 2 states; got {sizes}.")
        expected = analysis.kalman_decomposition(TASK.motor().A, TASK.motor().B, TASK.motor().C).sizes
        check.require(sizes == expected,
                      f"the parts have other sizes: compute the ranks of Cr and Ob for the motor first "
                      f"(got {sizes}).")
        _same_motor(check, "Kalman form", A_k, B_k, C_k, np.zeros((1, 1)))
        try:
            values = np.sort_complex(np.atleast_1d(np.asarray(eigenvalues, dtype=complex)).ravel())
        except (TypeError, ValueError):
            raise CheckFailed("eigenvalues should be an array of the two eigenvalues of A.") from None
        check.require(values.size == 2, f"eigenvalues should hold the two eigenvalues of A; got {values.size}.")
        check.require(np.allclose(values, np.sort_complex(TASK.motor().poles()), rtol=2e-3),
                      "eigenvalues should be those of the motor's system matrix A (numpy.linalg.eigvals), to "
                      "three significant digits at least.")
        check.passed(f"parts {sizes}, eigenvalues {analysis.format_poles(values)} 1/s")
