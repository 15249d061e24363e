"""Joints with elasticity: two inertias joined by a spring (and a damper).

State order (documented per function): flexible joint ``(theta, theta_dot, q, q_dot)``,
elastic joint of the case study ``(theta_l, theta_l_dot, theta_m, theta_m_dot)``.
"""

from __future__ import annotations

import control
import numpy as np

from .._validate import nonnegative, positive

__all__ = ["flexible_joint", "elastic_joint", "elastic_joint_gravity", "compliant_joint", "rigid_joint_velocity", "flexible_joint_velocity"]


def _two_mass_matrices(
    m1: float, d1: float, m2: float, d2: float, k: float, g: float = 0.0,
) -> tuple[np.ndarray, np.ndarray]:
    """A and B of two inertias joined by a spring and a damper, the input acting on the first.

    ``m1 x1'' + d1 x1' + k (x1 - x2) + g (x1' - x2') = u`` and
    ``m2 x2'' + d2 x2' - k (x1 - x2) - g (x1' - x2') = 0``, with the state
    ordered ``(x1, x1', x2, x2')``.
    """
    A = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-k / m1, -(d1 + g) / m1, k / m1, g / m1],
        [0.0, 0.0, 0.0, 1.0],
        [k / m2, g / m2, -k / m2, -(d2 + g) / m2],
    ])
    B = np.array([[0.0], [1.0 / m1], [0.0], [0.0]])
    return A, B


def flexible_joint(
    m: float = 1.0, M: float = 0.5, d: float = 10.0, D: float = 1.0, K: float = 1000.0,
) -> control.StateSpace:
    """Fourth-order flexible joint (lecture ii and hands-on 4).

    ``m theta'' + d theta' + K (theta - q) = u`` (drive side) and
    ``M q'' + D q' - K (theta - q) = 0`` (load side).

    Parameters
    ----------
    m : float, optional
        Drive-side inertia (> 0).
    M : float, optional
        Load-side inertia (> 0).
    d : float, optional
        Drive-side viscous damping (>= 0).
    D : float, optional
        Load-side viscous damping (>= 0).
    K : float, optional
        Joint stiffness (> 0).

    Returns
    -------
    control.StateSpace
        States ``(theta, theta_dot, q, q_dot)``; input ``u`` (acting on ``m``);
        output ``q``.
    """
    m = positive("m (drive-side inertia)", m)
    M = positive("M (load-side inertia)", M)
    d = nonnegative("d (drive-side damping)", d)
    D = nonnegative("D (load-side damping)", D)
    K = positive("K (joint stiffness)", K)
    A, B = _two_mass_matrices(m, d, M, D, K)
    C = np.array([[0.0, 0.0, 1.0, 0.0]])
    return control.ss(
        A, B, C, [[0.0]],
        states=["theta", "theta_dot", "q", "q_dot"], inputs=["u"], outputs=["q"],
        name="flexible_joint",
    )


def elastic_joint(
    k: float = 0.8, Bm: float = 0.015, Jm: float = 4e-4, Bl: float = 0.0, Jl: float = 4e-4,
) -> control.StateSpace:
    """Linear single-link elastic joint of the case study (report, section 2).

    ``Jl theta_l'' + Bl theta_l' + k (theta_l - theta_m) = 0`` (link) and
    ``Jm theta_m'' + Bm theta_m' - k (theta_l - theta_m) = u`` (motor).

    Parameters
    ----------
    k : float, optional
        Joint stiffness in N m/rad (> 0).
    Bm : float, optional
        Motor-side viscous damping in N m s/rad (>= 0).
    Jm : float, optional
        Motor inertia in kg m^2 (> 0).
    Bl : float, optional
        Link-side viscous damping in N m s/rad (>= 0).
    Jl : float, optional
        Link inertia in kg m^2 (> 0).

    Returns
    -------
    control.StateSpace
        States ``(theta_l, theta_l_dot, theta_m, theta_m_dot)`` (rad, rad/s);
        input ``u`` (motor torque, N m); output ``theta_l`` (rad).
    """
    k = positive("k (joint stiffness)", k, "in N m/rad")
    Bm = nonnegative("Bm (motor damping)", Bm, "in N m s/rad")
    Jm = positive("Jm (motor inertia)", Jm, "in kg m^2")
    Bl = nonnegative("Bl (link damping)", Bl, "in N m s/rad")
    Jl = positive("Jl (link inertia)", Jl, "in kg m^2")
    # The driven mass (the motor) comes second in the report's state ordering.
    A_motor_first, B_motor_first = _two_mass_matrices(Jm, Bm, Jl, Bl, k)
    order = [2, 3, 0, 1]
    A = A_motor_first[np.ix_(order, order)]
    B = B_motor_first[order]
    C = np.array([[1.0, 0.0, 0.0, 0.0]])
    return control.ss(
        A, B, C, [[0.0]],
        states=["theta_l", "theta_l_dot", "theta_m", "theta_m_dot"],
        inputs=["u"], outputs=["theta_l"], name="elastic_joint",
    )


def compliant_joint(
    m: float = 1.0, d: float = 10.0, M: float = 0.5, D: float = 1.0, K: float = 1000.0, G: float = 2.0,
) -> control.StateSpace:
    """Joint with elasticity ``K`` and joint damping ``G`` (lecture ii, "joint with elasticities").

    ``m q'' + d q' + K (q - theta) + G (q' - theta') = u`` (the driven side ``q``) and
    ``M theta'' + D theta' - K (q - theta) - G (q' - theta') = 0`` (the load ``theta``).
    Note that here ``q`` is the driven side; the flexible joint of the slides
    (:func:`flexible_joint`) swaps the names. With ``G = 0`` the two models are
    the same system.

    Parameters
    ----------
    m, M : float, optional
        Inertia of the driven side and of the load (> 0).
    d, D : float, optional
        Viscous damping of the driven side and of the load (>= 0).
    K : float, optional
        Joint stiffness (> 0).
    G : float, optional
        Joint damping, acting on the deflection rate ``q' - theta'`` (>= 0). The
        slides give no values; the defaults are those of hands-on session 4 and
        ``G = 2``.

    Returns
    -------
    control.StateSpace
        States ``(q, q_dot, theta, theta_dot)``; input ``u`` (acting on ``m``);
        outputs ``(q, theta)``.
    """
    m = positive("m (driven-side inertia)", m)
    d = nonnegative("d (driven-side damping)", d)
    M = positive("M (load inertia)", M)
    D = nonnegative("D (load damping)", D)
    K = positive("K (joint stiffness)", K)
    G = nonnegative("G (joint damping)", G)
    A, B = _two_mass_matrices(m, d, M, D, K, G)
    C = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]])
    return control.ss(
        A, B, C, np.zeros((2, 1)),
        states=["q", "q_dot", "theta", "theta_dot"], inputs=["u"], outputs=["q", "theta"],
        name="compliant_joint",
    )


def rigid_joint_velocity(m: float = 1.0, M: float = 0.5, d: float = 10.0, D: float = 1.0) -> control.StateSpace:
    """The flexible joint with its elasticity neglected, ``q = theta`` (lecture ii, ``H_1``).

    ``(m + M) q'' + (d + D) q' = u``, seen at the velocity:
    ``H_1(s) = q_dot(s) / U(s) = 1 / ((m + M) s + d + D)``.

    Parameters
    ----------
    m, M : float, optional
        Drive-side and load-side inertia (> 0), as in :func:`flexible_joint`.
    d, D : float, optional
        Drive-side and load-side viscous damping (>= 0).

    Returns
    -------
    control.StateSpace
        State ``q_dot``; input ``u``; output ``q_dot``.
    """
    m = positive("m (drive-side inertia)", m)
    M = positive("M (load-side inertia)", M)
    d = nonnegative("d (drive-side damping)", d)
    D = nonnegative("D (load-side damping)", D)
    return control.ss(
        [[-(d + D) / (m + M)]], [[1.0 / (m + M)]], [[1.0]], [[0.0]],
        states=["q_dot"], inputs=["u"], outputs=["q_dot"], name="rigid_joint",
    )


def flexible_joint_velocity(
    m: float = 1.0, M: float = 0.5, d: float = 10.0, D: float = 1.0, K: float = 1000.0,
) -> control.StateSpace:
    """The flexible joint seen at its velocities (lecture ii, ``H_2`` and ``H_3``).

    The equations of :func:`flexible_joint`, written with the spring deflection
    ``delta = theta - q`` instead of the two angles, so that the integrator of
    the position (a pole at 0 that the velocities do not see) is left out::

        m theta_dot' = -d theta_dot - K delta + u
        M q_dot'     = -D q_dot + K delta
        delta'       = theta_dot - q_dot

    Parameters
    ----------
    m, M, d, D, K : float, optional
        As in :func:`flexible_joint`.

    Returns
    -------
    control.StateSpace
        States ``(theta_dot, q_dot, delta)``; input ``u``; outputs
        ``(q_dot, theta_dot)`` (load-side velocity first: ``H(s) = q_dot(s)/U(s)``).
    """
    m = positive("m (drive-side inertia)", m)
    M = positive("M (load-side inertia)", M)
    d = nonnegative("d (drive-side damping)", d)
    D = nonnegative("D (load-side damping)", D)
    K = positive("K (joint stiffness)", K)
    A = np.array([
        [-d / m, 0.0, -K / m],
        [0.0, -D / M, K / M],
        [1.0, -1.0, 0.0],
    ])
    B = np.array([[1.0 / m], [0.0], [0.0]])
    C = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    return control.ss(
        A, B, C, np.zeros((2, 1)),
        states=["theta_dot", "q_dot", "delta"], inputs=["u"], outputs=["q_dot", "theta_dot"],
        name="flexible_joint_velocity",
    )


def elastic_joint_gravity(
    k: float = 0.8, Bm: float = 0.015, Jm: float = 4e-4, Bl: float = 0.0, Jl: float = 4e-4,
    M: float = 0.02, l: float = 0.5, g: float = 9.8065,
) -> control.NonlinearIOSystem:
    """Nonlinear single-link elastic joint with gravity (report, equations 2.1–2.2).

    ``Jl theta_l'' + Bl theta_l' + M g l sin(theta_l) + k (theta_l - theta_m) = 0`` (link) and
    ``Jm theta_m'' + Bm theta_m' - k (theta_l - theta_m) = u`` (motor). The angle
    ``theta_l = 0`` is the link hanging down. All quantities are those seen at the
    motor shaft; ``M`` is the mass whose gravitational torque ``M g l sin(theta_l)``
    acts there (the report takes M = 0.02 kg for a 2 kg link behind a 100:1 gear).
    With ``M = 0`` it is :func:`elastic_joint`.

    Parameters
    ----------
    k, Bm, Jm, Bl, Jl : float, optional
        As in :func:`elastic_joint` (N m/rad, N m s/rad, kg m^2).
    M : float, optional
        Link mass in kg (>= 0).
    l : float, optional
        Distance of the centre of mass from the axis in m (>= 0).
    g : float, optional
        Gravitational acceleration in m/s^2 (>= 0).

    Returns
    -------
    control.NonlinearIOSystem
        States ``(theta_l, theta_l_dot, theta_m, theta_m_dot)`` (rad, rad/s); input
        ``u`` (motor torque, N m); output ``theta_l`` (rad). Equilibria with
        ``u = 0``: ``theta_l = theta_m = n pi`` (hanging down for even ``n``).
    """
    k = positive("k (joint stiffness)", k, "in N m/rad")
    Bm = nonnegative("Bm (motor damping)", Bm, "in N m s/rad")
    Jm = positive("Jm (motor inertia)", Jm, "in kg m^2")
    Bl = nonnegative("Bl (link damping)", Bl, "in N m s/rad")
    Jl = positive("Jl (link inertia)", Jl, "in kg m^2")
    mgl = nonnegative("M (link mass)", M, "in kg") * nonnegative("l (distance of the centre of mass)", l, "in m") \
        * nonnegative("g (gravitational acceleration)", g, "in m/s^2")

    def dynamics(t, x, u, params):
        spring = k * (x[0] - x[2])
        return np.array([
            x[1],
            (-mgl * np.sin(x[0]) - Bl * x[1] - spring) / Jl,
            x[3],
            (spring - Bm * x[3] + u[0]) / Jm,
        ])

    return control.nlsys(
        dynamics, lambda t, x, u, params: x[:1], states=["theta_l", "theta_l_dot", "theta_m", "theta_m_dot"],
        inputs=["u"], outputs=["theta_l"], name="elastic_joint_gravity")
