"""The gravity pendulum of lecture ii (Examples 6 and 7), a nonlinear system."""

from __future__ import annotations

import control
import numpy as np

from .._validate import nonnegative, positive

__all__ = ["pendulum"]


def pendulum(l: float = 1.0, k_over_m: float = 0.0, g: float = 9.81) -> control.NonlinearIOSystem:
    """Gravity pendulum, damped and torque-driven (lecture ii, Examples 6 and 7).

    Example 6 writes ``m l theta'' = -m g sin(theta) - k l theta'`` and Example 7
    ``theta'' + (g / l) sin(theta) = T_c / (m l^2)``. Together, with the slides'
    input ``u = T_c / (m l^2)``::

        theta'' = -(g / l) sin(theta) - (k / m) theta' + u

    Parameters
    ----------
    l : float, optional
        Length of the pendulum in m (> 0).
    k_over_m : float, optional
        Viscous friction coefficient over mass, ``k / m``, in 1/s (>= 0); 0 is
        Example 7's undamped pendulum.
    g : float, optional
        Gravitational acceleration in m/s^2 (> 0).

    Returns
    -------
    control.NonlinearIOSystem
        States ``(theta, theta_dot)`` (rad, rad/s; theta = 0 hangs down);
        input ``u = T_c / (m l^2)`` (rad/s^2); output ``theta`` (rad).
        ``params`` holds ``l``, ``k_over_m`` and ``g``.
    """
    l = positive("l (pendulum length)", l, "in m")
    k_over_m = nonnegative("k_over_m (friction over mass)", k_over_m, "in 1/s")
    g = positive("g (gravitational acceleration)", g, "in m/s^2")
    w0_squared = g / l

    def update(_t, x, u, _params):
        return np.array([x[1], -w0_squared * np.sin(x[0]) - k_over_m * x[1] + u[0]])

    def output(_t, x, _u, _params):
        return x[:1]

    return control.nlsys(
        update, output, states=["theta", "theta_dot"], inputs=["u"], outputs=["theta"],
        params={"l": l, "k_over_m": k_over_m, "g": g}, name="pendulum",
    )
