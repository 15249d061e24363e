"""Simulation of linear systems on a fixed time grid.

:func:`simulate` is exact for inputs that are constant between grid points
(steps, switching disturbances), like :func:`control.forced_response` with a
zero-order hold, but it stops cleanly when an unstable system diverges: from the
moment the state leaves a bound it returns ``nan`` instead of numbers near
1e300, so a plot shows a clipped response and no overflow warning appears.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ._validate import finite, positive

__all__ = ["time_grid", "step_input", "zoh_matrices", "simulate"]


def time_grid(t_final: float, n_points: int = 601) -> np.ndarray:
    """Uniform time grid from 0 to ``t_final`` seconds with ``n_points`` points."""
    t_final = positive("t_final (simulation end time)", t_final, "in s")
    if int(n_points) != n_points or n_points < 2:
        raise ValueError(f"n_points must be a whole number of at least 2, got {n_points!r}.")
    return np.linspace(0.0, t_final, int(n_points))


def step_input(t, amplitude: float = 1.0, at: float = 0.0) -> np.ndarray:
    """Step of height ``amplitude`` switched on at time ``at`` (s): 0 before, amplitude from then on."""
    amplitude = finite("amplitude", amplitude)
    at = finite("at (step time)", at)
    t = np.asarray(t, dtype=float)
    # A small tolerance keeps a step at a grid point on that point despite rounding.
    return np.where(t >= at - 1e-9 * max(1.0, abs(at)), amplitude, 0.0)


def zoh_matrices(A, B, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order-hold discretization ``(Ad, Bd)`` of ``x' = A x + B u`` for step ``dt``.

    Uses one matrix exponential of the augmented matrix ``[[A, B], [0, 0]] dt``,
    which also works when ``A`` is singular (integrators).
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    B = np.asarray(B, dtype=float).reshape(A.shape[0], -1)
    n, m = B.shape
    augmented = np.zeros((n + m, n + m))
    augmented[:n, :n] = A * dt
    augmented[:n, n:] = B * dt
    exponential = scipy.linalg.expm(augmented)
    return exponential[:n, :n], exponential[:n, n:]


def simulate(A, B, C, D, t, u, x0=None, bound: float = 1e8) -> np.ndarray:
    """Response of ``x' = A x + B u, y = C x + D u`` on the uniform grid ``t``.

    Parameters
    ----------
    A, B, C, D : array_like
        State-space matrices (``n`` states, ``m`` inputs, ``p`` outputs).
    t : array_like
        Uniform, increasing time grid in s.
    u : array_like
        Inputs, shape ``(m, len(t))`` (or ``(len(t),)`` for one input), held
        constant from each grid point to the next.
    x0 : array_like, optional
        Initial state (zeros by default).
    bound : float, optional
        When any state exceeds this magnitude the system counts as diverged and
        the remaining outputs are ``nan``.

    Returns
    -------
    numpy.ndarray
        Outputs, shape ``(p, len(t))``.
    """
    A = np.atleast_2d(np.asarray(A, dtype=float))
    C = np.atleast_2d(np.asarray(C, dtype=float))
    n = A.shape[0]
    B = np.asarray(B, dtype=float).reshape(n, -1)
    D = np.asarray(D, dtype=float).reshape(C.shape[0], B.shape[1])
    t = np.asarray(t, dtype=float)
    u = np.atleast_2d(np.asarray(u, dtype=float))
    if u.shape != (B.shape[1], t.size):
        raise ValueError(f"u must have shape ({B.shape[1]}, {t.size}), one row per input; got {u.shape}.")
    dt = t[1] - t[0]
    if dt <= 0 or not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-12):
        raise ValueError("t must be a uniform, increasing time grid (use sim.time_grid).")
    x = np.zeros(n) if x0 is None else np.asarray(x0, dtype=float).reshape(n)
    Ad, Bd = zoh_matrices(A, B, dt)
    forced = (Bd @ u).T          # one row per time step
    states = np.empty((t.size, n))
    chunk = 32                   # steps between divergence checks
    with np.errstate(over="ignore", invalid="ignore"):
        for start in range(0, t.size, chunk):
            for k in range(start, min(start + chunk, t.size)):
                states[k] = x
                x = Ad @ x + forced[k]
            block = states[start:k + 1]
            outside = ~(np.abs(block) <= bound).all(axis=1)   # also catches nan
            if outside.any():
                states[start + int(np.argmax(outside)):] = np.nan
                break
    return C @ states.T + D @ u
