"""Composite control of a two-time-scale system by singular perturbation (case study, report section 6).

A singularly perturbed system has slow states ``x`` and fast states ``z``::

    x'     = A11 x + A12 z + B1 u
    eps z' = A21 x + A22 z + B2 u

with a small ``eps > 0``. Under ``u = G1 x + G2 z`` a change of variables
``eta = z + L x`` (Chang's transformation) makes the closed loop block triangular,
so its poles are those of a slow matrix ``As + Bs Gs`` and, in the fast time scale
``tau = t / eps``, of a fast matrix ``Af + Bf Gf`` with ``G1 = Gs + Gf L``,
``G2 = Gf``. ``L`` solves::

    A22 L = A21 + B2 Gs + eps L (A11 - A12 L + B1 Gs)

and depends on ``Gs``, which in turn is placed on matrices that depend on ``L``.
:func:`composite_control` breaks that circle the way Kokotovic, Khalil and
O'Reilly do (*Singular Perturbation Methods in Control*, 1986, section 3.5): with
``L`` to first order in ``eps`` (``order=2``, the report's procedure (6.28)-(6.36)),
with ``L`` at ``eps = 0`` (``order=1``), or exactly, by iterating the two to a
fixed point (``order="exact"``), which places every pole where it was asked for.

The gains here use the report's sign: ``u = G (x, z)``, the closed loop is
``A + B G``. :func:`course_lib.design.place_poles` returns ``K`` for ``A - B K``,
so ``G = -K``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import nonnegative, positive
from .state_feedback import place_poles

_EXACT_TOLERANCE = 1e-12
_EXACT_ITERATIONS = 200


@dataclass(frozen=True)
class TwoTimeScale:
    """The standard singularly perturbed form ``x' = A11 x + A12 z + B1 u``, ``eps z' = A21 x + A22 z + B2 u``.

    Attributes
    ----------
    A11, A12, A21, A22 : numpy.ndarray
        Blocks of the system matrix (``n`` slow and ``m`` fast states).
    B1, B2 : numpy.ndarray
        Input columns of the slow (``n x 1``) and fast (``m x 1``) equations.
    eps : float
        The small parameter (> 0); the fast equations are divided by it in real time.
    to_original : numpy.ndarray or None
        Matrix ``T`` with ``(x, z) = T q`` for the states ``q`` of the model this form
        was made from (``None`` if there is none).
    """

    A11: np.ndarray
    A12: np.ndarray
    A21: np.ndarray
    A22: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    eps: float
    to_original: np.ndarray | None = None

    def __post_init__(self):
        positive("eps (the small parameter)", self.eps)
        n, m = np.shape(self.A11)[0], np.shape(self.A22)[0]
        shapes = {"A11": (n, n), "A12": (n, m), "A21": (m, n), "A22": (m, m), "B1": (n, 1), "B2": (m, 1)}
        for name, shape in shapes.items():
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != shape:
                raise ValueError(f"{name} must be {shape[0]} x {shape[1]} for {n} slow and {m} fast states, "
                                 f"not {' x '.join(map(str, value.shape))}.")
            object.__setattr__(self, name, value)
        if abs(np.linalg.det(self.A22)) < 1e-12 * max(1.0, np.linalg.norm(self.A22)) ** m:
            raise ValueError("A22 is singular: the fast subsystem has no quasi-steady state, and the slow "
                             "subsystem is not defined.")

    @property
    def full(self) -> tuple[np.ndarray, np.ndarray]:
        """``(A, B)`` of the whole system in real time ``t``, states ``(x, z)``."""
        A = np.block([[self.A11, self.A12], [self.A21 / self.eps, self.A22 / self.eps]])
        return A, np.vstack([self.B1, self.B2 / self.eps])

    @property
    def reduced(self) -> tuple[np.ndarray, np.ndarray]:
        """``(As, Bs)`` of the slow subsystem at ``eps = 0`` (the fast states at their quasi-steady state)."""
        solve = np.linalg.solve
        return (self.A11 - self.A12 @ solve(self.A22, self.A21),
                self.B1 - self.A12 @ solve(self.A22, self.B2))


def elastic_joint_two_time_scale(k: float = 0.8, Bm: float = 0.015, Jm: float = 4e-4, Bl: float = 0.0,
                                 Jl: float = 4e-4, k1: float = 10.0) -> TwoTimeScale:
    """The elastic joint in singular-perturbation form (report, (6.1)-(6.7)).

    Slow states ``x = (theta_l, theta_l')``, fast states ``z1 = k (theta_l - theta_m)``
    (the spring torque) and ``z2 = eps z1'``, with ``k = k1 k2`` and ``eps = 1/sqrt(k1)``.
    At ``eps -> 0`` the slow subsystem is the rigid joint
    ``(Jm + Jl) theta'' + (Bm + Bl) theta' = u`` (6.11).

    Parameters
    ----------
    k, Bm, Jm, Bl, Jl : float, optional
        As in :func:`course_lib.models.elastic_joint` (N m/rad, N m s/rad, kg m^2).
    k1 : float, optional
        The factor of the stiffness that sets ``eps = 1/sqrt(k1)`` (the report's listing uses 10).

    Returns
    -------
    TwoTimeScale
        With ``to_original`` mapping ``(theta_l, theta_l', theta_m, theta_m')`` to ``(x, z)``.
    """
    k = positive("k (joint stiffness)", k, "in N m/rad")
    Bm = nonnegative("Bm (motor damping)", Bm, "in N m s/rad")
    Jm = positive("Jm (motor inertia)", Jm, "in kg m^2")
    Bl = nonnegative("Bl (link damping)", Bl, "in N m s/rad")
    Jl = positive("Jl (link inertia)", Jl, "in kg m^2")
    k1 = positive("k1 (the stiffness factor of eps)", k1)
    eps, k2 = 1.0 / np.sqrt(k1), k / k1
    T = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [k, 0.0, -k, 0.0], [0.0, eps * k, 0.0, -eps * k]])
    return TwoTimeScale(
        A11=np.array([[0.0, 1.0], [0.0, -Bl / Jl]]),
        A12=np.array([[0.0, 0.0], [-1.0 / Jl, 0.0]]),
        A21=np.array([[0.0, 0.0], [0.0, k2 * (Bm / Jm - Bl / Jl)]]),
        A22=np.array([[0.0, 1.0], [-k2 * (1.0 / Jm + 1.0 / Jl), -eps * Bm / Jm]]),
        B1=np.zeros((2, 1)), B2=np.array([[0.0], [-k2 / Jm]]), eps=eps, to_original=T)


@dataclass(frozen=True)
class CompositeControl:
    """A composite state feedback ``u = G (x, z)`` and the pieces it was made of.

    Attributes
    ----------
    gain : numpy.ndarray
        ``G = (Gs + Gf L, Gf)``, shape ``(1, n + m)``; the closed loop is ``A + B G``.
    slow_gain, fast_gain : numpy.ndarray
        ``Gs`` (``1 x n``) and ``Gf`` (``1 x m``).
    L : numpy.ndarray
        The approximation of Chang's ``L`` (``m x n``) the gain was built with.
    order : int or str
        1, 2 or ``"exact"``.
    system : TwoTimeScale
        The system it was designed for.
    slow_poles, fast_poles : numpy.ndarray
        The poles asked for: slow in real time, fast in the fast time scale ``tau = t / eps``.
    """

    gain: np.ndarray
    slow_gain: np.ndarray
    fast_gain: np.ndarray
    L: np.ndarray
    order: int | str
    system: TwoTimeScale
    slow_poles: np.ndarray
    fast_poles: np.ndarray

    @property
    def closed_loop(self) -> np.ndarray:
        """``A + B G`` of the whole system in real time."""
        A, B = self.system.full
        return A + B @ self.gain

    @property
    def poles(self) -> np.ndarray:
        """The closed-loop poles the gain gives, in real time."""
        return np.linalg.eigvals(self.closed_loop)

    @property
    def intended_poles(self) -> np.ndarray:
        """The poles asked for, in real time: the slow ones and the fast ones divided by ``eps``."""
        return np.concatenate([self.slow_poles, self.fast_poles / self.system.eps])

    @property
    def original_gain(self) -> np.ndarray:
        """The gain on the states ``q`` of the original model, ``u = G T q``."""
        if self.system.to_original is None:
            raise ValueError("this two-time-scale system was not made from another model (to_original is None).")
        return self.gain @ self.system.to_original


def _place(A, B, poles, which: str) -> np.ndarray:
    """``G`` with ``eig(A + B G) = poles`` for the ``which`` ("slow" or "fast") subsystem."""
    if len(poles) != A.shape[0]:
        raise ValueError(f"the {which} subsystem has {A.shape[0]} states, so {which}_poles needs {A.shape[0]} "
                         f"poles, not {len(poles)}.")
    try:
        return -place_poles(A, B, poles)
    except ValueError as error:
        raise ValueError(f"the {which} subsystem: {error}") from None


def _slow_matrices(system: TwoTimeScale, L: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``As`` and ``Bs`` of (6.25) for a given ``L``."""
    s = system
    solve = np.linalg.solve
    As = s.A11 - s.A12 @ solve(s.A22, s.A21 + s.eps * L @ (s.A11 - s.A12 @ L))
    Bs = s.B1 - s.A12 @ solve(s.A22, s.B2 + s.eps * L @ s.B1)
    return As, Bs


def _next_L(system: TwoTimeScale, L: np.ndarray, Gs: np.ndarray) -> np.ndarray:
    """One step of ``L = A22^-1 (A21 + B2 Gs + eps L (A11 - A12 L + B1 Gs))``."""
    s = system
    return np.linalg.solve(s.A22, s.A21 + s.B2 @ Gs + s.eps * L @ (s.A11 - s.A12 @ L + s.B1 @ Gs))


def composite_control(system: TwoTimeScale, slow_poles, fast_poles, order: int | str = 2) -> CompositeControl:
    """Place the slow and the fast poles of a two-time-scale system separately.

    Parameters
    ----------
    system : TwoTimeScale
        The singularly perturbed system (one input).
    slow_poles : array_like of complex
        The ``n`` poles of the slow subsystem, in real time ``t``.
    fast_poles : array_like of complex
        The ``m`` poles of the fast subsystem in the fast time scale ``tau = t / eps``
        (in real time they are these divided by ``eps``).
    order : {1, 2, "exact"}, optional
        How ``L`` is approximated: 1 uses ``L`` at ``eps = 0`` for the slow and the fast
        design; 2 (the default, the report's (6.28)-(6.36)) corrects the slow and the fast
        matrices and ``L`` to first order in ``eps``; ``"exact"`` iterates ``L`` and ``Gs``
        to the fixed point, so the closed loop has exactly the poles asked for.

    Returns
    -------
    CompositeControl

    Raises
    ------
    ValueError
        For an unknown ``order``, a wrong number of poles, an uncontrollable slow or
        fast subsystem, or an exact iteration that does not converge (``eps`` too large
        for the time scales to separate).
    """
    s = system
    slow_poles = np.atleast_1d(np.asarray(slow_poles, dtype=complex))
    fast_poles = np.atleast_1d(np.asarray(fast_poles, dtype=complex))
    if not (order == "exact" or (type(order) is int and order in (1, 2))):
        raise ValueError(f"order must be 1, 2 or 'exact', not {order!r}.")
    As0, Bs0 = s.reduced
    Gs = _place(As0, Bs0, slow_poles, "slow")                            # (6.28)-(6.29)
    L = np.linalg.solve(s.A22, s.A21 + s.B2 @ Gs)                        # (6.30)
    if order == 1:
        Gf = _place(s.A22, s.B2, fast_poles, "fast")
    elif order == 2:
        As, Bs = _slow_matrices(s, L)                                    # (6.32), first order in eps
        Gs = _place(As, Bs, slow_poles, "slow")
        Gf = _place(s.A22 + s.eps * L @ s.A12, s.B2 + s.eps * L @ s.B1, fast_poles, "fast")   # (6.33)-(6.34)
        L = np.linalg.solve(s.A22, s.A21 + s.B2 @ Gs) + s.eps * np.linalg.solve(
            s.A22, L @ (s.A11 - s.A12 @ L + s.B1 @ Gs))                  # (6.36)
    else:
        not_converged = ValueError(
            f"the exact design did not converge in {_EXACT_ITERATIONS} iterations: for eps = {s.eps:.3g} and "
            "these poles the slow and the fast time scales do not separate (place the fast poles further from "
            "the slow ones).")
        with np.errstate(over="ignore", invalid="ignore"):
            for _ in range(_EXACT_ITERATIONS):
                try:
                    Gs = _place(*_slow_matrices(s, L), slow_poles, "slow")
                    L_next = _next_L(s, L, Gs)
                except (ValueError, np.linalg.LinAlgError):
                    raise not_converged from None
                if not np.all(np.isfinite(L_next)):
                    raise not_converged
                if np.linalg.norm(L_next - L) <= _EXACT_TOLERANCE * max(1.0, np.linalg.norm(L_next)):
                    L = L_next
                    break
                L = L_next
            else:
                raise not_converged
        Gs = _place(*_slow_matrices(s, L), slow_poles, "slow")
        Gf = _place(s.A22 + s.eps * L @ s.A12, s.B2 + s.eps * L @ s.B1, fast_poles, "fast")
    return CompositeControl(gain=np.hstack([Gs + Gf @ L, Gf]), slow_gain=Gs, fast_gain=Gf, L=L, order=order,
                            system=s, slow_poles=slow_poles, fast_poles=fast_poles)
