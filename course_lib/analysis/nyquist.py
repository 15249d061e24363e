"""The Nyquist criterion: encirclements of -1 counted on the curve, against the closed loop's poles.

:func:`nyquist_count` walks the Nyquist contour — up the imaginary axis, around
the loop's poles on it by small half circles to the right, and back along a large
half circle — and counts how often ``1 + L(s)`` turns around 0. By the argument
principle, ``Z = N + P``: the closed loop's unstable poles are the clockwise
encirclements of -1 plus the open loop's unstable poles.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .locus import _siso_matrices

__all__ = ["NyquistCount", "nyquist_count", "nyquist_contour"]


@dataclass(frozen=True)
class NyquistCount:
    """The Nyquist criterion for one loop transfer ``L(s)`` under unity negative feedback.

    Attributes
    ----------
    encirclements : int
        ``N``: clockwise encirclements of -1 by ``L`` along the Nyquist contour
        (negative: counter-clockwise).
    open_loop_unstable : int
        ``P``: poles of ``L`` in the open right half plane.
    closed_loop_unstable : int
        ``Z = N + P``: poles of the closed loop in the right half plane.
    indented : numpy.ndarray of complex
        The poles of ``L`` on the imaginary axis that the contour goes around.
    """

    encirclements: int
    open_loop_unstable: int
    closed_loop_unstable: int
    indented: np.ndarray

    @property
    def stable(self) -> bool:
        """Whether the criterion finds the closed loop stable (``Z = 0``)."""
        return self.closed_loop_unstable == 0


def _response_at(A, B, C, D, s) -> np.ndarray:
    """``C (s I - A)^-1 B + D`` at complex points ``s``, in one batched solve."""
    n = A.shape[0]
    if n == 0:
        return np.full(s.shape, D, dtype=complex)
    x = np.linalg.solve(s[:, None, None] * np.eye(n) - A, np.broadcast_to(B, (s.size, n, 1)))
    return (C @ x)[:, 0, 0] + D


def nyquist_contour(poles, zeros=(), points: int = 1500) -> np.ndarray:
    """Points ``s`` of the Nyquist contour for a loop with these poles and zeros, in order.

    Up the imaginary axis from ``-j W`` to ``+j W`` (logarithmically dense near the
    features of the loop), around each pole on the axis by a half circle of small
    radius to the right, then back to ``-j W`` along the half circle ``|s| = W``.

    Parameters
    ----------
    poles, zeros : array_like of complex
        Of the loop transfer.
    points : int, optional
        Frequencies on the positive imaginary axis.

    Returns
    -------
    numpy.ndarray of complex
    """
    poles = np.atleast_1d(np.asarray(poles, dtype=complex))
    zeros = np.atleast_1d(np.asarray(zeros, dtype=complex))
    features = np.abs(np.concatenate([poles, zeros]))
    features = features[np.isfinite(features) & (features > 1e-9)]
    low = features.min() if features.size else 1.0
    high = features.max() if features.size else 1.0
    scale = max(high, 1e-9)
    on_axis = poles[np.abs(poles.real) <= 1e-9 * max(1.0, scale)] if poles.size else poles
    frequencies = np.unique(np.round(on_axis.imag, 12))
    gaps = np.diff(np.unique(np.concatenate([frequencies, [0.0]]))) if frequencies.size else np.zeros(0)
    radius = 1e-3 * min([low] + [g for g in gaps if g > 0])
    radius = max(radius, 1e-12 * scale)
    top = 1e3 * scale
    omega = np.concatenate([[0.0], np.logspace(np.log10(low) - 4.0, np.log10(top), points)])
    axis = np.concatenate([-omega[:0:-1], omega])
    for w in frequencies:                   # dense around each pole on the axis too
        axis = np.concatenate([axis, w + radius * np.logspace(0.0, 3.0, 80), w - radius * np.logspace(0.0, 3.0, 80)])
    axis = np.sort(axis)
    keep = np.ones(axis.size, dtype=bool)
    for w in frequencies:
        keep &= np.abs(axis - w) > radius * (1.0 + 1e-9)
    axis = axis[keep]
    path = [1j * axis]
    for w in frequencies:                   # half circles to the right, from below to above
        theta = np.linspace(-np.pi / 2, np.pi / 2, 61)
        path.append(1j * w + radius * np.exp(1j * theta))
    s = np.concatenate(path)
    order = np.argsort(s.imag, kind="stable")
    s = s[order]
    closing = top * np.exp(1j * np.linspace(np.pi / 2, -np.pi / 2, 181))
    return np.concatenate([s, closing[1:]])


def nyquist_count(loop, gain: float = 1.0) -> NyquistCount:
    """Count the encirclements of -1 by ``gain * L`` along the Nyquist contour.

    The winding number of ``1 + gain L(s)`` around 0 along the contour of
    :func:`nyquist_contour` (clockwise around the right half plane) is ``N``;
    with ``P`` unstable open-loop poles the closed loop has ``Z = N + P``
    unstable poles. Where the phase of ``1 + k L`` moves by more than 45° between
    two points of the contour, more points are put in.

    Parameters
    ----------
    loop : control.LTI or tuple of array_like
        The loop transfer ``L(s)`` (SISO), or its matrices ``(A, B, C, D)``. A
        transfer function is evaluated from its polynomials (cheaper, for an
        explorer), a state-space model from its matrices.
    gain : float, optional
        A gain in front of it.

    Returns
    -------
    NyquistCount

    Raises
    ------
    ValueError
        If the Nyquist curve passes through -1 (a closed-loop pole on the imaginary axis).

    Examples
    --------
    >>> import control
    >>> nyquist_count(control.tf([6.0], [1.0, 3.0, 3.0, 1.0]), gain=2.0).closed_loop_unstable
    2
    """
    gain = float(gain)
    if isinstance(loop, control.TransferFunction):
        if loop.ninputs != 1 or loop.noutputs != 1:
            raise ValueError("The loop transfer must have one input and one output.")
        num, den = np.asarray(loop.num[0][0], dtype=float), np.asarray(loop.den[0][0], dtype=float)
        poles, zeros = np.roots(den), np.roots(num)
        response = lambda points: np.polyval(num, points) / np.polyval(den, points)
        closed = np.roots(np.polyadd(den, gain * num))
    else:
        if isinstance(loop, tuple):
            A, B, C, D = (np.atleast_2d(np.asarray(X, dtype=float)) for X in loop)
            D = float(D.reshape(()))
        else:
            A, B, C, D = _siso_matrices(loop)
        poles = np.linalg.eigvals(A) if A.size else np.zeros(0, dtype=complex)
        zeros = control.ss(A, B, C, [[D]]).zeros() if A.size else np.zeros(0)
        response = lambda points: _response_at(A, B, C, D, points)
        closed = np.linalg.eigvals(A - (gain / (1.0 + gain * D)) * B @ C) \
            if A.size and abs(1.0 + gain * D) > 1e-12 else np.zeros(0, dtype=complex)
    if closed.size and np.any(np.abs(closed.real) <= 1e-9 * max(1.0, float(np.max(np.abs(closed))))):
        raise ValueError("The Nyquist curve passes through -1: the closed loop has a pole on the imaginary axis.")
    s = nyquist_contour(poles, zeros)
    f = 1.0 + gain * response(s)
    for _ in range(6):                      # refine where the phase turns fast
        jumps = np.abs(np.angle(f[1:] / f[:-1]))
        fast = np.flatnonzero(jumps > np.pi / 4)
        if fast.size == 0:
            break
        middle = 0.5 * (s[fast] + s[fast + 1])
        s = np.insert(s, fast + 1, middle)
        f = np.insert(f, fast + 1, 1.0 + gain * response(middle))
    turns = float(np.sum(np.angle(f[1:] / f[:-1]))) / (2.0 * np.pi)
    clockwise = -int(round(turns))           # the contour goes clockwise: a clockwise encirclement is -1 turn
    scale_p = max(1.0, float(np.max(np.abs(poles)))) if poles.size else 1.0
    unstable = int(np.count_nonzero(poles.real > 1e-9 * scale_p))
    on_axis = poles[np.abs(poles.real) <= 1e-9 * scale_p]
    return NyquistCount(clockwise, unstable, clockwise + unstable, on_axis)
