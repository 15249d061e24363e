"""Robot joints and arms of lecture ix, and the environment they touch.

- :func:`rigid_joint` — the single rigid joint of hands-on 9 under gravity (nonlinear);
  states ``(theta, theta_dot)``.
- :func:`two_link_arm` — a two-link planar arm (:class:`TwoLinkArm`): its inertia matrix
  ``H(q)``, Coriolis and centrifugal matrix ``C(q, q_dot)`` and gravity torques
  ``tau_g(q)`` written out; states ``(q1, q2, q1_dot, q2_dot)``.
- :func:`wall` — a contact environment (:class:`Wall`): a spring (and damper) that
  pushes back only while it is compressed.
- :func:`contact_mass` — the 1-DOF mass of Example 20, ``M x'' = u - F``, against a wall;
  states ``(x, x_dot)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from .._validate import finite, nonnegative, positive

__all__ = ["rigid_joint", "TwoLinkArm", "two_link_arm", "Wall", "wall", "contact_mass"]


def rigid_joint(J: float = 0.1, B: float = 0.05, m: float = 5.0, L: float = 1.0,
                g: float = 9.8) -> control.NonlinearIOSystem:
    """Single rigid robotic joint under gravity (hands-on session 9).

    ``J theta'' + B theta' + m g L sin(theta) = u``, with ``theta = 0`` hanging
    straight down (the gravity torque ``m g L sin(theta)`` is largest at 90°, the
    link horizontal).

    Parameters
    ----------
    J : float, optional
        Total lumped inertia in kg m^2 (> 0).
    B : float, optional
        Viscous damping in N m s/rad (>= 0).
    m : float, optional
        Mass of the link in kg (> 0).
    L : float, optional
        Distance from the joint axis to the centre of gravity in m (> 0).
    g : float, optional
        Gravitational acceleration in m/s^2 (> 0).

    Returns
    -------
    control.NonlinearIOSystem
        States ``(theta, theta_dot)`` (rad, rad/s); input ``u`` (driving torque,
        N m); output ``theta`` (rad). ``params`` holds ``J``, ``B``, ``m``, ``L``, ``g``.

    Examples
    --------
    >>> import numpy as np
    >>> joint = rigid_joint()
    >>> float(joint.dynamics(0.0, [np.pi / 2, 0.0], [49.0])[1])   # 49 N m holds the link horizontal
    0.0
    """
    J = positive("J (lumped inertia)", J, "in kg m^2")
    B = nonnegative("B (viscous damping)", B, "in N m s/rad")
    m = positive("m (link mass)", m, "in kg")
    L = positive("L (distance to the centre of gravity)", L, "in m")
    g = positive("g (gravitational acceleration)", g, "in m/s^2")
    gravity = m * g * L

    def update(_t, x, u, _params):
        return np.array([x[1], (u[0] - B * x[1] - gravity * np.sin(x[0])) / J])

    def output(_t, x, _u, _params):
        return x[:1]

    return control.nlsys(update, output, states=["theta", "theta_dot"], inputs=["u"], outputs=["theta"],
                         params={"J": J, "B": B, "m": m, "L": L, "g": g}, name="rigid_joint")


@dataclass(frozen=True)
class TwoLinkArm:
    """A two-link planar arm in a vertical plane: ``H(q) q'' + C(q, q') q' + tau_g(q) = tau``.

    The joint angles ``q = (q1, q2)`` are in rad: ``q1`` of the first link from the
    horizontal, ``q2`` of the second link relative to the first. Each link ``i`` has
    mass ``m_i`` (kg), length ``l_i`` (m), its centre of mass at ``lc_i`` (m) from its
    joint and inertia ``I_i`` (kg m^2) about that centre. With
    ``h = -m2 l1 lc2 sin(q2)``::

        H11 = m1 lc1² + I1 + m2 (l1² + lc2² + 2 l1 lc2 cos q2) + I2
        H12 = H21 = m2 (lc2² + l1 lc2 cos q2) + I2,      H22 = m2 lc2² + I2
        C = [[h q2',  h (q1' + q2')], [-h q1', 0]]
        tau_g = [(m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2),  m2 lc2 g cos(q1 + q2)]

    ``C`` is built from the Christoffel symbols, so ``H' - 2 C`` is skew-symmetric.
    """

    m1: float
    m2: float
    l1: float
    l2: float
    lc1: float
    lc2: float
    I1: float
    I2: float
    g: float

    def H(self, q) -> np.ndarray:
        """Inertia matrix ``H(q)`` (2 × 2, symmetric, positive definite), kg m^2."""
        c2 = np.cos(q[1])
        h22 = self.m2 * self.lc2**2 + self.I2
        h12 = h22 + self.m2 * self.l1 * self.lc2 * c2
        h11 = (self.m1 * self.lc1**2 + self.I1 + self.m2 * (self.l1**2 + self.lc2**2 + 2 * self.l1 * self.lc2 * c2)
               + self.I2)
        return np.array([[h11, h12], [h12, h22]])

    def C(self, q, q_dot) -> np.ndarray:
        """Coriolis and centrifugal matrix ``C(q, q')`` (2 × 2): the torques are ``C q'``."""
        h = -self.m2 * self.l1 * self.lc2 * np.sin(q[1])
        return np.array([[h * q_dot[1], h * (q_dot[0] + q_dot[1])], [-h * q_dot[0], 0.0]])

    def H_dot(self, q, q_dot) -> np.ndarray:
        """Time derivative of ``H(q(t))`` along a motion with velocity ``q'``."""
        rate = -self.m2 * self.l1 * self.lc2 * np.sin(q[1]) * q_dot[1]
        return np.array([[2 * rate, rate], [rate, 0.0]])

    def tau_g(self, q) -> np.ndarray:
        """Gravity torques ``tau_g(q)`` in N m (the gradient of :meth:`potential_energy`)."""
        outer = self.m2 * self.lc2 * self.g * np.cos(q[0] + q[1])
        return np.array([(self.m1 * self.lc1 + self.m2 * self.l1) * self.g * np.cos(q[0]) + outer, outer])

    def kinetic_energy(self, q, q_dot) -> float:
        """``q'^T H(q) q' / 2`` in J."""
        q_dot = np.asarray(q_dot, dtype=float)
        return float(0.5 * q_dot @ self.H(q) @ q_dot)

    def potential_energy(self, q) -> float:
        """Height energy of both links in J (zero with the arm horizontal)."""
        return float((self.m1 * self.lc1 + self.m2 * self.l1) * self.g * np.sin(q[0])
                     + self.m2 * self.lc2 * self.g * np.sin(q[0] + q[1]))

    def acceleration(self, q, q_dot, tau) -> np.ndarray:
        """Joint accelerations ``q'' = H^-1 (tau - C q' - tau_g)`` in rad/s^2."""
        q_dot = np.asarray(q_dot, dtype=float)
        return np.linalg.solve(self.H(q), np.asarray(tau, dtype=float) - self.C(q, q_dot) @ q_dot - self.tau_g(q))

    def system(self) -> control.NonlinearIOSystem:
        """The arm as a python-control system: states ``(q1, q2, q1_dot, q2_dot)``, inputs ``tau1, tau2`` (N m),
        outputs ``q1, q2`` (rad)."""

        def update(_t, x, u, _params):
            return np.concatenate([x[2:], self.acceleration(x[:2], x[2:], u)])

        def output(_t, x, _u, _params):
            return x[:2]

        return control.nlsys(update, output, states=["q1", "q2", "q1_dot", "q2_dot"], inputs=["tau1", "tau2"],
                             outputs=["q1", "q2"], name="two_link_arm")


def two_link_arm(m1: float = 1.0, m2: float = 1.0, l1: float = 1.0, l2: float = 1.0, lc1: float | None = None,
                 lc2: float | None = None, I1: float | None = None, I2: float | None = None,
                 g: float = 9.81) -> TwoLinkArm:
    """A two-link planar arm (see :class:`TwoLinkArm` for ``H``, ``C`` and ``tau_g``).

    Parameters
    ----------
    m1, m2 : float, optional
        Link masses in kg (> 0).
    l1, l2 : float, optional
        Link lengths in m (> 0).
    lc1, lc2 : float, optional
        Distance of each link's centre of mass from its joint in m (default: half the length).
    I1, I2 : float, optional
        Inertia of each link about its centre of mass in kg m^2 (default: a slender rod, ``m l^2 / 12``).
    g : float, optional
        Gravitational acceleration in m/s^2 (>= 0; 0 is an arm in a horizontal plane).

    Returns
    -------
    TwoLinkArm
        Its ``system()`` has states ``(q1, q2, q1_dot, q2_dot)``, inputs ``tau1, tau2``, outputs ``q1, q2``.
    """
    m1 = positive("m1 (mass of link 1)", m1, "in kg")
    m2 = positive("m2 (mass of link 2)", m2, "in kg")
    l1 = positive("l1 (length of link 1)", l1, "in m")
    l2 = positive("l2 (length of link 2)", l2, "in m")
    lc1 = l1 / 2 if lc1 is None else nonnegative("lc1 (centre of mass of link 1)", lc1, "in m")
    lc2 = l2 / 2 if lc2 is None else nonnegative("lc2 (centre of mass of link 2)", lc2, "in m")
    I1 = m1 * l1**2 / 12 if I1 is None else nonnegative("I1 (inertia of link 1)", I1, "in kg m^2")
    I2 = m2 * l2**2 / 12 if I2 is None else nonnegative("I2 (inertia of link 2)", I2, "in kg m^2")
    g = nonnegative("g (gravitational acceleration)", g, "in m/s^2")
    return TwoLinkArm(m1, m2, l1, l2, lc1, lc2, I1, I2, g)


@dataclass(frozen=True)
class Wall:
    """A contact environment at ``x_e`` (m): ``F = K_e (x - x_e) + B_e x'`` while ``x > x_e`` and that is > 0.

    It pushes back only: out of contact, or while the surface would pull, ``F = 0``.
    """

    K_e: float
    x_e: float
    B_e: float = 0.0

    def force(self, x, x_dot=0.0):
        """Contact force in N (array in, array out)."""
        x, x_dot = np.asarray(x, dtype=float), np.asarray(x_dot, dtype=float)
        push = self.K_e * (x - self.x_e) + self.B_e * x_dot
        return np.where(x > self.x_e, np.maximum(push, 0.0), 0.0)


def wall(K_e: float = 1e4, x_e: float = 0.0, B_e: float = 0.0) -> Wall:
    """A contact environment: stiffness ``K_e`` (N/m, > 0) at the position ``x_e`` (m), damping ``B_e`` (N s/m, >= 0)."""
    return Wall(positive("K_e (environment stiffness)", K_e, "in N/m"), finite("x_e (wall position)", x_e),
                nonnegative("B_e (environment damping)", B_e, "in N s/m"))


def contact_mass(M: float = 1.0, environment: Wall | None = None) -> control.NonlinearIOSystem:
    """The 1-DOF mass of Example 20 against an environment: ``M x'' = u - F(x, x')``.

    Parameters
    ----------
    M : float, optional
        Mass in kg (> 0).
    environment : Wall, optional
        What it touches (default :func:`wall` with its defaults).

    Returns
    -------
    control.NonlinearIOSystem
        States ``(x, x_dot)`` (m, m/s); input ``u`` (force, N); outputs ``x`` (m) and
        ``F`` (contact force, N).
    """
    M = positive("M (mass)", M, "in kg")
    environment = wall() if environment is None else environment
    if not isinstance(environment, Wall):
        raise ValueError(f"environment must be a models.Wall (models.wall(...)), got {type(environment).__name__}.")

    def update(_t, x, u, _params):
        return np.array([x[1], (u[0] - float(environment.force(x[0], x[1]))) / M])

    def output(_t, x, _u, _params):
        return np.array([x[0], float(environment.force(x[0], x[1]))])

    return control.nlsys(update, output, states=["x", "x_dot"], inputs=["u"], outputs=["x", "F"],
                         params={"M": M}, name="contact_mass")
