"""Output feedback: the standard loop of the course, assembled from plant and controller.

::

                 d
                 |
    r --(+)--e--[C]--u--[P]--+--> y
         -|                  |
          +------------------+

The controller ``C`` sees the error ``e = r - y`` and drives the plant's control
input ``u``; ``d`` enters at another input of the plant (a load torque, a road
force). :func:`close_loop` writes the closed loop from ``(r, d)`` to
``(y, u, e)`` directly as matrices, which is the same as
``control.interconnect`` of the named blocks (the tests hold it to that) but
about a hundred times cheaper, so the explorers can rebuild it on every slider
move.
"""

from __future__ import annotations

import control
import numpy as np

from ..analysis import signal_index
from ._plant import plant_channels
from .closed_loop import ClosedLoop

__all__ = ["close_loop", "loop_transfer"]


def _as_siso_ss(controller) -> control.StateSpace:
    if not isinstance(controller, control.LTI):
        raise ValueError(f"controller must be a python-control system, got {type(controller).__name__}.")
    controller = control.ss(controller) if not isinstance(controller, control.StateSpace) else controller
    if controller.ninputs != 1 or controller.noutputs != 1:
        raise ValueError("controller must have one input (the error e) and one output (u).")
    return controller


def close_loop(plant: control.StateSpace, controller, control_input=0,
               disturbance_input=None, output=0) -> ClosedLoop:
    """Close the unity negative feedback loop around ``plant`` with ``controller``.

    Parameters
    ----------
    plant : control.StateSpace
        The plant, with named inputs and outputs.
    controller : control.LTI
        SISO controller from the error ``e`` to the control input ``u``.
    control_input : str or int, optional
        The plant input that the controller drives.
    disturbance_input : str or int, optional
        The plant input where the disturbance ``d`` enters; ``None`` for none (the
        ``d`` column of the result is then zero).
    output : str or int, optional
        The plant output that is measured and fed back.

    Returns
    -------
    ClosedLoop

    Raises
    ------
    ValueError
        If a signal is unknown, or the loop has no solution because plant and
        controller feedthroughs cancel (``1 + Dc Dp = 0``).
    """
    p = plant_channels(plant, control_input, disturbance_input, output)
    controller = _as_siso_ss(controller)
    Ap, Cp, Bu, Du, Bd, Dd = p.A, p.C, p.Bu, p.Du, p.Bd, p.Dd
    Ac, Bc, Cc, Dc = controller.A, controller.B, controller.C, float(controller.D[0, 0])
    npl, nc = Ap.shape[0], Ac.shape[0]

    denominator = 1.0 + Dc * Du
    if abs(denominator) < 1e-12:
        raise ValueError("The loop is ill-posed: controller and plant feedthroughs give 1 + Dc*Dp = 0.")
    # u = Ku_x x + Ku_r r + Ku_d d with x = (x_plant, x_controller), solving the algebraic loop.
    Ku_x = np.hstack([-Dc * Cp, Cc]) / denominator
    Ku_r = np.array([[Dc]]) / denominator
    Ku_d = np.array([[-Dc * Dd]]) / denominator
    # y = Cp x_p + Du u + Dd d
    Ky_x = np.hstack([Cp, np.zeros((1, nc))]) + Du * Ku_x
    Ky_r = Du * Ku_r
    Ky_d = Dd + Du * Ku_d
    # e = r - y
    Ke_x, Ke_r, Ke_d = -Ky_x, 1.0 - Ky_r, -Ky_d

    A = np.zeros((npl + nc, npl + nc))
    A[:npl, :npl] = Ap
    A[:npl] += Bu @ Ku_x
    A[npl:] = np.hstack([np.zeros((nc, npl)), Ac]) + Bc @ Ke_x
    B = np.vstack([
        np.hstack([Bu @ Ku_r, Bu @ Ku_d + Bd]),
        np.hstack([Bc @ Ke_r, Bc @ Ke_d]),
    ])
    C = np.vstack([Ky_x, Ku_x, Ke_x])
    D = np.vstack([
        np.hstack([Ky_r, Ky_d]),
        np.hstack([Ku_r, Ku_d]),
        np.hstack([Ke_r, Ke_d]),
    ])
    states = p.states + tuple(f"controller.{s}" for s in controller.state_labels)
    return ClosedLoop(A, B, C, D, states)


def loop_transfer(plant: control.StateSpace, controller, control_input=0,
                  output=0) -> control.StateSpace:
    """Open-loop transfer ``L = P C`` from the error ``e`` to the output ``y``.

    Parameters
    ----------
    plant : control.StateSpace
        The plant.
    controller : control.LTI
        SISO controller from ``e`` to ``u``.
    control_input, output : str or int, optional
        The plant input the controller drives, and the output fed back.

    Returns
    -------
    control.StateSpace
        State: the controller's, then the plant's.
    """
    controller = _as_siso_ss(controller)
    iu = signal_index(plant, "input", control_input)
    iy = signal_index(plant, "output", output)
    Ap, Bu = plant.A, plant.B[:, iu:iu + 1]
    Cp, Du = plant.C[iy:iy + 1, :], plant.D[iy:iy + 1, iu:iu + 1]
    Ac, Bc, Cc, Dc = controller.A, controller.B, controller.C, controller.D
    nc, npl = Ac.shape[0], Ap.shape[0]
    A = np.block([[Ac, np.zeros((nc, npl))], [Bu @ Cc, Ap]])
    B = np.vstack([Bc, Bu @ Dc])
    C = np.hstack([Du @ Cc, Cp])
    D = Du @ Dc
    return control.ss(A, B, C, D, inputs=["e"], outputs=["y"], name="loop")
