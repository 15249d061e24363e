"""The DC motor of the hands-on sessions: armature circuit and rotor."""

from __future__ import annotations

import control
import numpy as np

from .._validate import nonnegative, one_of, positive

__all__ = ["dc_motor"]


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
