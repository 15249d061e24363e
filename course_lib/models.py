"""The plants of the course as named python-control state-space models.

Each function builds its matrices explicitly from the physical parameters, so the
state ordering is the one written in the docstring on every machine (a
``tf2ss`` realization would depend on whether slycot is installed). States,
inputs and outputs carry names, so models can be connected with
:func:`control.interconnect` by signal name.

The nonlinear plants (the pendulum, the valve-controlled cylinder with its
orifice equations) are :func:`control.nlsys` systems with named signals too:
linearize them with :func:`control.linearize`, simulate them with
:func:`course_lib.sim.simulate_nonlinear`.

Units are SI throughout: metres, seconds, kilograms, newtons, radians, volts,
amperes, pascals.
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
    "pendulum",
    "compliant_joint",
    "hydraulic_cylinder",
    "hydraulic_cylinder_nonlinear",
    "rigid_joint_velocity",
    "flexible_joint_velocity",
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
