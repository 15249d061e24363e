"""The valve-controlled hydraulic cylinder of lecture ii, linearized and nonlinear."""

from __future__ import annotations

import control
import numpy as np

from .._validate import nonnegative, positive

__all__ = ["hydraulic_cylinder", "hydraulic_cylinder_nonlinear"]


def hydraulic_cylinder(
    A: float = 2e-3, kq: float = 5e-4, kqp: float = 2e-12, beta: float = 1.4e9,
    V0: float = 1e-3, m: float = 500.0, alpha: float = 5000.0,
) -> control.StateSpace:
    """Linearized, lumped valve-controlled hydraulic cylinder (lecture ii, third order).

    The slides' three equations, with the load pressure ``p`` (the difference of
    the chamber pressures)::

        Q + kqp p = kq v                  (valve)
        V0 / (4 beta) p' + A x' = Q       (flow and pressure, continuity)
        m x'' + alpha x' = A p            (motion)

    so that ``x(s)/v(s) = 4 A kq beta / (m V0 s^3 + (V0 alpha + 4 kqp beta m) s^2
    + (4 A^2 beta + 4 kqp alpha beta) s)``.

    The slides give no values. The defaults are this library's choice for a
    small crane cylinder: 50 mm bore (``A = 2e-3`` m^2), 1 litre of oil in both
    chambers, 500 kg moved, a valve passing 30 l/min at full opening, oil with a
    bulk modulus of 1.4 GPa; its hydraulic resonance is near 210 rad/s (34 Hz).

    Parameters
    ----------
    A : float, optional
        Piston area in m^2 (> 0).
    kq : float, optional
        Flow gain of the valve in m^3/s per unit of spool opening (> 0).
    kqp : float, optional
        Flow-pressure coefficient (valve plus leakage) in m^3/(s Pa) (>= 0).
    beta : float, optional
        Bulk modulus of the oil in Pa (> 0); the slides write ``beta = E``.
    V0 : float, optional
        Total oil volume of both chambers in m^3 (> 0).
    m : float, optional
        Moved mass in kg (> 0).
    alpha : float, optional
        Viscous friction of piston and load in N s/m (>= 0).

    Returns
    -------
    control.StateSpace
        States ``(x, x_dot, p)`` (m, m/s, Pa); input ``v`` (spool opening, a
        fraction of full stroke, -1 to 1); output ``x`` (piston stroke, m).
    """
    A = positive("A (piston area)", A, "in m^2")
    kq = positive("kq (valve flow gain)", kq, "in m^3/s")
    kqp = nonnegative("kqp (flow-pressure coefficient)", kqp, "in m^3/(s Pa)")
    beta = positive("beta (bulk modulus)", beta, "in Pa")
    V0 = positive("V0 (oil volume)", V0, "in m^3")
    m = positive("m (moved mass)", m, "in kg")
    alpha = nonnegative("alpha (viscous friction)", alpha, "in N s/m")
    c = 4.0 * beta / V0                      # pressure rise per unit of net flow, Pa/m^3
    Amat = np.array([
        [0.0, 1.0, 0.0],
        [0.0, -alpha / m, A / m],
        [0.0, -c * A, -c * kqp],
    ])
    Bmat = np.array([[0.0], [0.0], [c * kq]])
    return control.ss(
        Amat, Bmat, [[1.0, 0.0, 0.0]], [[0.0]],
        states=["x", "x_dot", "p"], inputs=["v"], outputs=["x"], name="hydraulic_cylinder",
    )


def hydraulic_cylinder_nonlinear(
    A: float = 2e-3, K: float = 5e-4 / np.sqrt(5e6), P_S: float = 1e7, P_T: float = 0.0,
    E: float = 1.4e9, V_A: float = 5e-4, V_B: float = 5e-4, C_L: float = 2e-12,
    m: float = 500.0, alpha: float = 5000.0,
) -> control.NonlinearIOSystem:
    """Valve-controlled cylinder with the orifice and continuity equations (lecture ii).

    Orifice equations of the valve for the spool opening ``z`` (here ``z = v``)::

        Q_A = z K sqrt(P_S - P_A)  (z > 0),   z K sqrt(P_A - P_T)  (z < 0)
        Q_B = -z K sqrt(P_B - P_T) (z > 0),  -z K sqrt(P_S - P_B)  (z < 0)

    continuity of the oil in the chambers (volumes held at mid-stroke)::

        P_A' = E / V_A (Q_A - A x' - C_L (P_A - P_B))
        P_B' = E / V_B (Q_B + A x' - C_L (P_B - P_A))

    and the motion ``m x'' + alpha x' = A (P_A - P_B) - F_L`` of a double-rod
    cylinder (equal areas). Linearized at ``z = 0``, ``P_A = P_B`` and equal
    chambers it is :func:`hydraulic_cylinder` with ``kq = K sqrt((P_S - P_T)/2)``,
    ``kqp = C_L``, ``beta = E`` and ``V0 = V_A + V_B``. The defaults are this
    library's choice and give the defaults of :func:`hydraulic_cylinder`.

    Parameters
    ----------
    A : float, optional
        Piston area in m^2 (> 0).
    K : float, optional
        Orifice coefficient in m^3/(s sqrt(Pa)) per unit of opening (> 0).
    P_S, P_T : float, optional
        Supply and tank pressure in Pa (``P_S > P_T >= 0``).
    E : float, optional
        Bulk modulus of the oil in Pa (> 0).
    V_A, V_B : float, optional
        Oil volumes of the chambers in m^3 (> 0).
    C_L : float, optional
        Leakage coefficient across the piston in m^3/(s Pa) (>= 0).
    m : float, optional
        Moved mass in kg (> 0).
    alpha : float, optional
        Viscous friction in N s/m (>= 0).

    Returns
    -------
    control.NonlinearIOSystem
        States ``(x, x_dot, P_A, P_B)`` (m, m/s, Pa, Pa); inputs ``z`` (spool
        opening, -1 to 1) and ``F_L`` (load force against the motion, N);
        output ``x`` (m).
    """
    A = positive("A (piston area)", A, "in m^2")
    K = positive("K (orifice coefficient)", K, "in m^3/(s sqrt(Pa))")
    P_T = nonnegative("P_T (tank pressure)", P_T, "in Pa")
    P_S = positive("P_S (supply pressure)", P_S, "in Pa")
    if P_S <= P_T:
        raise ValueError(f"P_S (supply pressure) must be above P_T = {P_T!r} Pa, got {P_S!r}.")
    E = positive("E (bulk modulus)", E, "in Pa")
    V_A = positive("V_A (chamber volume A)", V_A, "in m^3")
    V_B = positive("V_B (chamber volume B)", V_B, "in m^3")
    C_L = nonnegative("C_L (leakage coefficient)", C_L, "in m^3/(s Pa)")
    m = positive("m (moved mass)", m, "in kg")
    alpha = nonnegative("alpha (viscous friction)", alpha, "in N s/m")

    def root(pressure_drop):
        return np.sqrt(max(pressure_drop, 0.0))

    def update(_t, x, u, _params):
        _, v, p_a, p_b = x
        z, load = u
        if z >= 0.0:
            q_a, q_b = z * K * root(P_S - p_a), -z * K * root(p_b - P_T)
        else:
            q_a, q_b = z * K * root(p_a - P_T), -z * K * root(P_S - p_b)
        leak = C_L * (p_a - p_b)
        return np.array([
            v,
            (A * (p_a - p_b) - alpha * v - load) / m,
            E / V_A * (q_a - A * v - leak),
            E / V_B * (q_b + A * v + leak),
        ])

    def output(_t, x, _u, _params):
        return x[:1]

    return control.nlsys(
        update, output, states=["x", "x_dot", "P_A", "P_B"], inputs=["z", "F_L"], outputs=["x"],
        name="hydraulic_cylinder_nonlinear",
    )
