"""The root locus: closed-loop poles of ``1 + k L(s) = 0`` over the gain, as continuous branches."""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np
from scipy.optimize import linear_sum_assignment

from .structure import channel

__all__ = ["RootLocus", "closed_loop_poles", "root_locus"]


def _siso_matrices(loop) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    ss = channel(loop) if isinstance(loop, control.LTI) else loop
    if ss.ninputs != 1 or ss.noutputs != 1:
        raise ValueError("The loop transfer must have one input and one output.")
    return ss.A, ss.B, ss.C, float(ss.D[0, 0])


def closed_loop_poles(loop: control.LTI, gain: float) -> np.ndarray:
    """Poles of the unity negative feedback loop around ``gain * loop``.

    In state space: the eigenvalues of ``A - k B (1 + k D)^-1 C``.

    Parameters
    ----------
    loop : control.LTI
        The open-loop transfer ``L(s)`` (SISO).
    gain : float
        The gain ``k``.

    Returns
    -------
    numpy.ndarray of complex
    """
    A, B, C, D = _siso_matrices(loop)
    denominator = 1.0 + gain * D
    if abs(denominator) < 1e-12:
        raise ValueError(f"The loop is ill-posed at k = {gain:g}: 1 + k D = 0.")
    return np.linalg.eigvals(A - (gain / denominator) * B @ C) if A.size else np.zeros(0, dtype=complex)


@dataclass(frozen=True)
class RootLocus:
    """Closed-loop poles over a range of gains, sorted into continuous branches.

    Attributes
    ----------
    gains : numpy.ndarray
        Increasing gains ``k >= 0``, shape ``(m,)``.
    branches : numpy.ndarray of complex
        ``branches[i, j]`` is the pole of branch ``j`` at ``gains[i]``; a
        branch that heads for infinity keeps going, none jumps between two.
    open_loop_poles, open_loop_zeros : numpy.ndarray of complex
        Where the branches start (k = 0) and where the finite ones end.
    """

    gains: np.ndarray
    branches: np.ndarray
    open_loop_poles: np.ndarray
    open_loop_zeros: np.ndarray

    def nearest(self, point: complex) -> tuple[float, np.ndarray]:
        """The gain whose closed-loop poles come nearest ``point``, and those poles."""
        distance = np.abs(self.branches - point)
        row = int(np.unravel_index(np.nanargmin(distance), distance.shape)[0])
        return float(self.gains[row]), self.branches[row]


def _default_gains(A, B, C, D, points: int) -> np.ndarray:
    """Gains over six decades around the gain at which |k L| = 1 near the poles' frequencies."""
    magnitudes = np.abs(np.linalg.eigvals(A)) if A.size else np.zeros(0)
    magnitudes = magnitudes[magnitudes > 1e-9]
    omega = float(np.exp(np.mean(np.log(magnitudes)))) if magnitudes.size else 1.0
    try:
        response = complex((C @ np.linalg.solve(1j * omega * np.eye(A.shape[0]) - A, B))[0, 0] + D)
    except np.linalg.LinAlgError:
        response = 1.0
    reference = 1.0 / abs(response) if abs(response) > 1e-300 else 1.0
    return np.concatenate([[0.0], reference * np.logspace(-3.0, 3.0, points - 1)])


def root_locus(loop: control.LTI, gains=None, points: int = 400) -> RootLocus:
    """The root locus of ``1 + k L(s) = 0``: closed-loop poles for each gain, as branches.

    Consecutive pole sets are matched to each other by the assignment that
    moves the poles least (``scipy.optimize.linear_sum_assignment``), so each
    column of :attr:`RootLocus.branches` is one continuous branch that can be
    drawn as a line.

    Parameters
    ----------
    loop : control.LTI
        The open-loop transfer ``L(s)`` (SISO, proper).
    gains : array_like, optional
        Gains ``k >= 0`` (sorted here). By default 0 and ``points - 1`` gains
        over six decades around the gain that makes ``|k L| = 1`` near the
        open-loop poles.
    points : int, optional
        Number of default gains.

    Returns
    -------
    RootLocus

    Examples
    --------
    >>> import control
    >>> locus = root_locus(control.tf([1.0], [1.0, 3.0, 2.0]), gains=[0.0, 0.25, 10.0])
    >>> locus.branches.shape
    (3, 2)
    """
    A, B, C, D = _siso_matrices(loop)
    if gains is None:
        gains = _default_gains(A, B, C, D, int(points))
    gains = np.sort(np.asarray(gains, dtype=float).ravel())
    if gains.size == 0 or not np.all(np.isfinite(gains)) or gains[0] < 0:
        raise ValueError("gains must be finite numbers >= 0.")
    n = A.shape[0]
    branches = np.empty((gains.size, n), dtype=complex)
    for row, gain in enumerate(gains):
        denominator = 1.0 + gain * D
        poles = np.linalg.eigvals(A - (gain / denominator) * B @ C) if abs(denominator) > 1e-12 \
            else np.full(n, np.nan, dtype=complex)
        if row and n:
            previous = branches[row - 1]
            cost = np.abs(previous[:, None] - poles[None, :])
            cost = np.where(np.isfinite(cost), cost, 1e300)
            _, order = linear_sum_assignment(cost)
            poles = poles[order]
        branches[row] = poles
    zeros = np.asarray(control.ss(A, B, C, [[D]]).zeros(), dtype=complex) if n else np.zeros(0, dtype=complex)
    return RootLocus(gains, branches, np.linalg.eigvals(A) if n else np.zeros(0, dtype=complex), zeros)
