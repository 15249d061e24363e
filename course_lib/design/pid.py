"""PID controllers, built as explicit state-space models.

A controller takes the control error ``e = r - y`` and returns the plant input
``u``. Terms with a zero gain add no state, so a P controller has no integrator
whose pole at zero would sit, unobservable, in the closed loop.
"""

from __future__ import annotations

import control
import numpy as np

from .._validate import finite, positive

__all__ = ["pid"]


def pid(Kp: float, Ki: float = 0.0, Kd: float = 0.0, Tf: float | None = None,
        name: str = "controller") -> control.StateSpace:
    """PID controller ``C(s) = Kp + Ki / s + Kd s / (Tf s + 1)``.

    Parameters
    ----------
    Kp : float
        Proportional gain.
    Ki : float, optional
        Integral gain (1/s times the unit of ``Kp``); 0 leaves the integrator out.
    Kd : float, optional
        Derivative gain (s times the unit of ``Kp``); 0 leaves the derivative out.
    Tf : float, optional
        Time constant of the derivative's low-pass filter in s (> 0); required
        when ``Kd`` is not zero, since a pure derivative is not realizable.
    name : str, optional
        Name of the system.

    Returns
    -------
    control.StateSpace
        Input ``e``, output ``u``; states ``x_i`` (integral of ``e``) and ``x_f``
        (filtered ``e`` of the derivative path), each only where its gain is not 0.

    Examples
    --------
    >>> pi = pid(Kp=1200.0, Ki=800.0)   # the PI cruise controller of lab 01
    """
    Kp = finite("Kp", Kp)
    Ki = finite("Ki", Ki)
    Kd = finite("Kd", Kd)
    if Kd != 0.0:
        if Tf is None:
            raise ValueError(
                "Tf (derivative filter time constant, in s) is needed when Kd is not 0: "
                "a pure derivative cannot be realized. Try Tf of a tenth of the "
                "fastest time constant you want the controller to act on."
            )
        Tf = positive("Tf (derivative filter time constant)", Tf, "in s")

    A, B, C, states = [], [], [], []
    D = Kp
    if Ki != 0.0:
        states.append("x_i")
        A.append([0.0])
        B.append(1.0)
        C.append(Ki)
    if Kd != 0.0:
        states.append("x_f")
        A.append([-1.0 / Tf])
        B.append(1.0 / Tf)
        C.append(-Kd / Tf)
        D += Kd / Tf
    n = len(states)
    A = np.diag([row[0] for row in A]) if n else np.zeros((0, 0))
    return control.ss(
        A, np.reshape(B, (n, 1)), np.reshape(C, (1, n)), [[D]],
        states=states, inputs=["e"], outputs=["u"], name=name,
    )
