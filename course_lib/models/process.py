"""First-order plants of lecture i: the bath and the car (mass flow, force, speed)."""

from __future__ import annotations

import control
import numpy as np

from .._validate import nonnegative, positive

__all__ = ["bath_tank", "cruise_car"]


def bath_tank(A: float = 1.2, rho: float = 1000.0) -> control.StateSpace:
    """Water level in a bath filled at a controlled mass flow (lecture i, Example 1).

    The level ``h`` of water in a bath of cross-section ``A`` rises with the mass
    inflow ``u``: ``A rho dh/dt = u``.

    Parameters
    ----------
    A : float, optional
        Cross-section area of the bath in m^2 (> 0). The slides give no value;
        1.2 m^2 is a bath tub of 1.6 m by 0.75 m.
    rho : float, optional
        Density of water in kg/m^3 (> 0).

    Returns
    -------
    control.StateSpace
        State ``h`` (m); input ``u`` (inflow, kg/s); output ``h`` (m).
    """
    A = positive("A (cross-section area)", A, "in m^2")
    rho = positive("rho (density)", rho, "in kg/m^3")
    return control.ss(
        [[0.0]], [[1.0 / (A * rho)]], [[1.0]], [[0.0]],
        states=["h"], inputs=["u"], outputs=["h"], name="bath_tank",
    )


def cruise_car(m: float = 1000.0, b: float = 400.0) -> control.StateSpace:
    """Longitudinal car dynamics for cruise control (lecture i, Example 2).

    ``m dv/dt + b v + R = tau``, where ``tau`` is the traction force and ``R`` a
    resisting force such as the down-hill component of gravity on an incline.

    Parameters
    ----------
    m : float, optional
        Mass of the car in kg (> 0).
    b : float, optional
        Viscous (air and rolling) friction coefficient in N s/m (>= 0).

    Returns
    -------
    control.StateSpace
        State ``v`` (m/s); inputs ``(tau, R)`` (N); output ``v`` (m/s).
    """
    m = positive("m (mass)", m, "in kg")
    b = nonnegative("b (friction coefficient)", b, "in N s/m")
    return control.ss(
        [[-b / m]], [[1.0 / m, -1.0 / m]], [[1.0]], [[0.0, 0.0]],
        states=["v"], inputs=["tau", "R"], outputs=["v"], name="cruise_car",
    )
