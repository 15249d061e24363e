"""Feedback linearization and a nonlinear observer for the elastic joint with gravity (case study, section 5).

The arm (:func:`course_lib.models.elastic_joint_gravity`), states
``x = (theta_l, theta_l_dot, theta_m, theta_m_dot)``::

    Jl theta_l'' + Bl theta_l' + M g l sin(theta_l) + k (theta_l - theta_m) = 0
    Jm theta_m'' + Bm theta_m' - k (theta_l - theta_m) = u

In the link coordinates ``z = T(x)`` = (link position, velocity, acceleration, jerk)
the arm is the chain of four integrators ``z4' = a(x) + u / beta`` with
``beta = Jl Jm / k``; the law ``u = beta (v - a(x))`` makes it exactly linear (Su's
result, the report's equations 5.29–5.31). Because the nonlinearity depends on the
measured link angle only, the observer ``x_hat' = A x_hat + b u + phi(y) + G (y - C x_hat)``
has the linear error dynamics ``e' = (A - G C) e`` (Krener and Isidori; 5.40–5.45).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from .._validate import nonnegative, positive

__all__ = ["ElasticArm", "ArmRun", "arm_response", "closed_loop_dynamics"]


@dataclass(frozen=True)
class ElasticArm:
    """Parameters of the elastic joint with gravity, seen at the motor shaft (SI units).

    Parameters
    ----------
    k : float
        Joint stiffness in N m/rad (> 0).
    Bm, Bl : float
        Motor and link viscous damping in N m s/rad (>= 0).
    Jm, Jl : float
        Motor and link inertia in kg m^2 (> 0).
    M, l, g : float
        Link mass in kg, distance of its centre of mass in m, gravity in m/s^2 (>= 0).
    """

    k: float = 0.8
    Bm: float = 0.015
    Jm: float = 4e-4
    Bl: float = 0.0
    Jl: float = 4e-4
    M: float = 0.02
    l: float = 0.5
    g: float = 9.8065

    def __post_init__(self):
        positive("k (joint stiffness)", self.k, "in N m/rad")
        positive("Jm (motor inertia)", self.Jm, "in kg m^2")
        positive("Jl (link inertia)", self.Jl, "in kg m^2")
        for name, value in (("Bm (motor damping)", self.Bm), ("Bl (link damping)", self.Bl),
                            ("M (link mass)", self.M), ("l (distance of the centre of mass)", self.l),
                            ("g (gravitational acceleration)", self.g)):
            nonnegative(name, value)

    @property
    def mgl(self) -> float:
        """The largest gravitational torque ``M g l`` in N m."""
        return self.M * self.g * self.l

    @property
    def beta(self) -> float:
        """``Jl Jm / k``: the input reaches the link jerk's derivative as ``u / beta``."""
        return self.Jl * self.Jm / self.k

    def linear_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``A, b, C`` of the arm without gravity (report 4.6 and 5.42); ``x' = A x + b u + phi(y)``."""
        k, Bm, Jm, Bl, Jl = self.k, self.Bm, self.Jm, self.Bl, self.Jl
        A = np.array([[0.0, 1.0, 0.0, 0.0], [-k / Jl, -Bl / Jl, k / Jl, 0.0],
                      [0.0, 0.0, 0.0, 1.0], [k / Jm, 0.0, -k / Jm, -Bm / Jm]])
        return A, np.array([[0.0], [0.0], [0.0], [1.0 / Jm]]), np.array([[1.0, 0.0, 0.0, 0.0]])

    def output_injection(self, y: float) -> np.ndarray:
        """``phi(y) = (0, -M g l sin(y) / Jl, 0, 0)``: the nonlinearity, a function of the output only."""
        return np.array([0.0, -self.mgl * math.sin(y) / self.Jl, 0.0, 0.0])

    def dynamics(self, x, u: float) -> np.ndarray:
        """``x'`` of the arm at the state ``x`` under the torque ``u`` (equations 2.1–2.2)."""
        A, b, _ = self.linear_matrices()
        x = np.asarray(x, dtype=float)
        return A @ x + b[:, 0] * u + self.output_injection(x[0])

    def link_coordinates(self, x) -> np.ndarray:
        """``z = T(x)``: link position, velocity, acceleration and jerk (report 5.29)."""
        x1, x2, x3, x4 = (float(v) for v in x)
        acceleration = (-self.mgl * math.sin(x1) - self.Bl * x2 - self.k * (x1 - x3)) / self.Jl
        jerk = (-self.mgl * math.cos(x1) * x2 - self.Bl * acceleration - self.k * (x2 - x4)) / self.Jl
        return np.array([x1, x2, acceleration, jerk])

    def from_link_coordinates(self, z) -> np.ndarray:
        """``x = T^-1(z)`` (report 5.35): ``T`` is a global diffeomorphism."""
        z1, z2, z3, z4 = (float(v) for v in z)
        x3 = z1 + (self.Jl * z3 + self.mgl * math.sin(z1) + self.Bl * z2) / self.k
        x4 = z2 + (self.Jl * z4 + self.mgl * math.cos(z1) * z2 + self.Bl * z3) / self.k
        return np.array([z1, z2, x3, x4])

    def drift(self, x) -> float:
        """``a(x)`` in ``z4' = a(x) + u / beta`` (report 5.31)."""
        x1, x2, x3, x4 = (float(v) for v in x)
        _, _, z3, z4 = self.link_coordinates(x)
        return ((self.mgl * math.sin(x1) * x2 ** 2 - (self.mgl * math.cos(x1) + self.k) * z3 - self.Bl * z4)
                / self.Jl + self.k * (self.k * (x1 - x3) - self.Bm * x4) / (self.Jl * self.Jm))

    def linearizing_input(self, x, v: float) -> float:
        """The torque ``u = beta (v - a(x))`` that makes ``z4' = v`` (report 5.30)."""
        return self.beta * (float(v) - self.drift(x))


def _coefficients(coefficients) -> tuple[float, float, float, float]:
    """``a1..a4`` of ``s^4 + a1 s^3 + a2 s^2 + a3 s + a4``, from those four or the five with the leading 1."""
    values = np.real_if_close(np.asarray(coefficients)).astype(float).ravel()
    if values.size == 5:
        values = values[1:] / values[0]
    if values.size != 4 or not np.all(np.isfinite(values)):
        raise ValueError(f"coefficients must be a1..a4 of s^4 + a1 s^3 + a2 s^2 + a3 s + a4, got {coefficients!r}.")
    return tuple(float(v) for v in values)


def closed_loop_dynamics(arm: ElasticArm, coefficients, G, r: float = 1.0, u_limit: float | None = None):
    """Right-hand side of the arm, the nonlinear observer and the linearizing law: 8 states.

    The state is ``(x, x_hat)``; the law is ``u = beta (v - a(x_hat))`` with
    ``v = a4 (r - z1) - a3 z2 - a2 z3 - a1 z4`` at ``z = T(x_hat)`` (report 5.37),
    clipped to ``±u_limit``; the observer measures ``y = theta_l``.

    Parameters
    ----------
    arm : ElasticArm
    coefficients : array_like
        ``a1..a4`` of the desired characteristic polynomial (or its five coefficients).
    G : array_like
        Observer gain, 4 numbers.
    r : float, optional
        Reference link angle in rad.
    u_limit : float, optional
        Torque limit in N m (none: no limit).

    Returns
    -------
    callable
        ``rhs(t, state)`` for :func:`scipy.integrate.solve_ivp`; ``rhs.torque(state)`` the law's torque.
    """
    a1, a2, a3, a4 = _coefficients(coefficients)
    A, b, _ = arm.linear_matrices()
    G = np.asarray(G, dtype=float).ravel()

    def torque(state) -> float:
        z = arm.link_coordinates(state[4:])
        u = arm.linearizing_input(state[4:], a4 * (r - z[0]) - a3 * z[1] - a2 * z[2] - a1 * z[3])
        return u if u_limit is None else min(max(u, -u_limit), u_limit)

    def rhs(t, state):
        x, x_hat = state[:4], state[4:]
        u = torque(state)
        y = x[0]
        observer = A @ x_hat + b[:, 0] * u + arm.output_injection(y) + G * (y - x_hat[0])
        return np.concatenate([arm.dynamics(x, u), observer])

    rhs.torque = torque
    return rhs


@dataclass(frozen=True)
class ArmRun:
    """A simulated run of the arm under the observer-based linearizing law.

    ``x`` and ``x_hat`` have shape ``(4, len(t))`` (states in the arm's order), ``u`` the torque in N m.
    """

    t: np.ndarray
    x: np.ndarray
    x_hat: np.ndarray
    u: np.ndarray


def error_trajectory(A_error: np.ndarray, error0, dt: float, steps: int) -> np.ndarray:
    """``e(j dt) = exp(A_error j dt) e0`` for ``j = 0..steps``, shape ``(4, steps + 1)``."""
    step = scipy.linalg.expm(A_error * dt)
    e = np.empty((4, steps + 1))
    e[:, 0] = np.asarray(error0, dtype=float)
    for j in range(steps):
        e[:, j + 1] = step @ e[:, j]
    return e


def arm_response(arm: ElasticArm, coefficients, G, t, r: float = 1.0, error0=(0.0, 0.0, 0.0, 0.0),
                 x0=(0.0, 0.0, 0.0, 0.0), u_limit: float | None = None, errors=None) -> ArmRun:
    """The arm under the observer-based linearizing law, by a fixed-step Runge–Kutta on the grid ``t``.

    The same system as :func:`closed_loop_dynamics`, integrated fast enough for an
    explorer: the estimation error ``e = x - x_hat`` obeys ``e' = (A - G C) e``
    exactly, whatever the mass, so it is computed once by a matrix exponential and
    only the arm's four states are integrated (classical Runge–Kutta, one step per
    grid interval, plain floats).

    Parameters
    ----------
    arm : ElasticArm
    coefficients, G, r, u_limit
        As in :func:`closed_loop_dynamics`.
    t : array_like
        Equally spaced time points in s, from 0; the step is their spacing (a fraction of
        the fastest time constant, e.g. 0.5 ms for poles at -200).
    error0 : array_like, optional
        Initial estimation error ``x(0) - x_hat(0)``.
    x0 : array_like, optional
        Initial state of the arm.
    errors : numpy.ndarray, optional
        The error trajectory on the half-step grid (``error_trajectory(A - G C, error0,
        dt / 2, 2 (len(t) - 1))``), when the caller has it already.

    Returns
    -------
    ArmRun
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2 or t[0] != 0.0 or not np.allclose(np.diff(t), t[1] - t[0]):
        raise ValueError("t must be an equally spaced time grid starting at 0 (sim.time_grid gives one).")
    a1, a2, a3, a4 = _coefficients(coefficients)
    G = np.asarray(G, dtype=float).ravel()
    dt = float(t[1] - t[0])
    steps = t.size - 1
    if errors is None:
        A, _, C = arm.linear_matrices()
        errors = error_trajectory(A - np.outer(G, C[0]), error0, dt / 2.0, 2 * steps)
    E = errors.T.tolist()
    k, Bm, Jm, Bl, Jl, mgl = arm.k, arm.Bm, arm.Jm, arm.Bl, arm.Jl, arm.mgl
    beta, coupling = arm.beta, arm.k / (arm.Jl * arm.Jm)
    limit = math.inf if u_limit is None else float(u_limit)
    sin, cos = math.sin, math.cos

    def law(x1, x2, x3, x4, e):
        h1, h2, h3, h4 = x1 - e[0], x2 - e[1], x3 - e[2], x4 - e[3]
        s, c = sin(h1), cos(h1)
        z3 = (-mgl * s - Bl * h2 - k * (h1 - h3)) / Jl
        z4 = (-mgl * c * h2 - Bl * z3 - k * (h2 - h4)) / Jl
        drift = (mgl * s * h2 * h2 - (mgl * c + k) * z3 - Bl * z4) / Jl + coupling * (k * (h1 - h3) - Bm * h4)
        u = beta * (a4 * (r - h1) - a3 * h2 - a2 * z3 - a1 * z4 - drift)
        return -limit if u < -limit else limit if u > limit else u

    def f(x1, x2, x3, x4, u):
        spring = k * (x1 - x3)
        return x2, (-mgl * sin(x1) - Bl * x2 - spring) / Jl, x4, (spring - Bm * x4 + u) / Jm

    x = np.empty((4, t.size))
    u_out = np.empty(t.size)
    x1, x2, x3, x4 = (float(v) for v in x0)
    for j in range(steps + 1):
        e = E[2 * j]
        u = law(x1, x2, x3, x4, e)
        x[:, j] = (x1, x2, x3, x4)
        u_out[j] = u
        if j == steps:
            break
        if not abs(x1) + abs(x3) < 1e6:
            x[:, j:] = np.nan
            u_out[j:] = np.nan
            break
        h = dt
        k1 = f(x1, x2, x3, x4, u)
        y = (x1 + h / 2 * k1[0], x2 + h / 2 * k1[1], x3 + h / 2 * k1[2], x4 + h / 2 * k1[3])
        k2 = f(*y, law(*y, E[2 * j + 1]))
        y = (x1 + h / 2 * k2[0], x2 + h / 2 * k2[1], x3 + h / 2 * k2[2], x4 + h / 2 * k2[3])
        k3 = f(*y, law(*y, E[2 * j + 1]))
        y = (x1 + h * k3[0], x2 + h * k3[1], x3 + h * k3[2], x4 + h * k3[3])
        k4 = f(*y, law(*y, E[2 * j + 2]))
        x1 += h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        x2 += h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        x3 += h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2])
        x4 += h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3])
    return ArmRun(t, x, x - errors[:, ::2], u_out)
