"""The plants of the course as named python-control state-space models.

Each function builds its matrices explicitly from the physical parameters, so the
state ordering is the one written in the docstring on every machine (a
``tf2ss`` realization would depend on whether slycot is installed). States,
inputs and outputs carry names, so models can be connected with
:func:`control.interconnect` by signal name.

Units are SI throughout: metres, seconds, kilograms, newtons, radians, volts,
amperes.
"""

from __future__ import annotations

import control
import numpy as np

from ._validate import nonnegative, one_of, positive

__all__ = [
    "bath_tank",
    "cruise_car",
    "dc_motor",
    "flexible_joint",
    "elastic_joint",
]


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


_DC_MOTOR_OUTPUTS = ("speed", "position", "current")


def dc_motor(
    R: float = 1.0,
    L: float = 2e-4,
    psi: float = 0.04,
    B: float = 1e-4,
    J: float = 5e-5,
    output: str = "speed",
) -> control.StateSpace:
    """Armature circuit and rotor of a DC motor (lecture ii, hands-on 2).

    ``L di/dt + R i = u - psi omega`` and ``J domega/dt + B omega = psi i - M_L``,
    so that ``omega(s)/u(s) = psi / (L J s^2 + (J R + B L) s + B R + psi^2)``.

    Parameters
    ----------
    R : float, optional
        Armature resistance in ohm (> 0).
    L : float, optional
        Armature inductance in H (> 0).
    psi : float, optional
        Magneto-mechanical coupling (torque and back-EMF constant) in V s/rad,
        equal to N m/A (> 0).
    B : float, optional
        Viscous friction of the rotor in N m s/rad (>= 0).
    J : float, optional
        Rotor inertia in kg m^2 (> 0).
    output : {"speed", "position", "current"}, optional
        Which signal is the output: the angular speed ``omega`` (rad/s), the angle
        ``phi`` (rad, which adds ``phi`` as a third state) or the current ``i`` (A).

    Returns
    -------
    control.StateSpace
        States ``(i, omega)``, or ``(i, omega, phi)`` for ``output="position"``;
        inputs ``(u, M_L)`` (V, N m); one output named ``omega``, ``phi`` or ``i``.
    """
    R = positive("R (armature resistance)", R, "in ohm")
    L = positive("L (armature inductance)", L, "in H")
    psi = positive("psi (motor constant)", psi, "in V s/rad")
    B = nonnegative("B (viscous friction)", B, "in N m s/rad")
    J = positive("J (rotor inertia)", J, "in kg m^2")
    one_of("output", output, _DC_MOTOR_OUTPUTS)

    A = np.array([[-R / L, -psi / L], [psi / J, -B / J]])
    Bmat = np.array([[1.0 / L, 0.0], [0.0, -1.0 / J]])
    states = ["i", "omega"]
    if output == "position":
        A = np.block([[A, np.zeros((2, 1))], [np.array([[0.0, 1.0, 0.0]])]])
        Bmat = np.vstack([Bmat, np.zeros((1, 2))])
        states.append("phi")
    signal = {"speed": "omega", "position": "phi", "current": "i"}[output]
    C = np.zeros((1, len(states)))
    C[0, states.index(signal)] = 1.0
    return control.ss(
        A, Bmat, C, np.zeros((1, 2)),
        states=states, inputs=["u", "M_L"], outputs=[signal], name="dc_motor",
    )


def _two_mass_matrices(
    m1: float, d1: float, m2: float, d2: float, k: float,
) -> tuple[np.ndarray, np.ndarray]:
    """A and B of two inertias joined by a spring, the input acting on the first.

    ``m1 x1'' + d1 x1' + k (x1 - x2) = u`` and ``m2 x2'' + d2 x2' - k (x1 - x2) = 0``,
    with the state ordered ``(x1, x1', x2, x2')``.
    """
    A = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-k / m1, -d1 / m1, k / m1, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [k / m2, 0.0, -k / m2, -d2 / m2],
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
