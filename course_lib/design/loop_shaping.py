"""Loop shaping by the magnitude optimum (lecture vi).

A plant with real, stable poles ``G(s) = K_s / ((T_1 s + 1)(T_2 s + 1)...)`` under PI
control ``C(s) = K_p (T_i s + 1) / (T_i s)``: the integrator time constant ``T_i``
cancels the slowest pole ``T_1``, which leaves the loop

    L(s) = K / (s (T_sigma s + 1)),   K = K_p K_s / T_i,

with ``T_sigma`` the sum of the remaining time constants (the small ones replaced by
one first-order lag of the same sum). The magnitude optimum chooses ``K = 1 / (2 T_sigma)``:
the closed loop becomes ``1 / (2 T_sigma^2 s^2 + 2 T_sigma s + 1)``, a second-order system
with ``zeta = 1/sqrt(2)`` and ``omega_n = 1 / (sqrt(2) T_sigma)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from ..analysis import format_poles
from .pid import pid

__all__ = ["MagnitudeOptimumPI", "magnitude_optimum_pi"]


@dataclass(frozen=True)
class MagnitudeOptimumPI:
    """A PI controller tuned by the magnitude optimum, with the numbers behind it.

    Attributes
    ----------
    Kp : float
        Proportional gain.
    Ti : float
        Integrator time constant in s: the plant's largest time constant.
    plant_gain : float
        Static gain ``K_s = G(0)`` of the plant.
    time_constants : tuple of float
        The plant's time constants ``-1/p``, largest first, in s.
    T_sigma : float
        Sum of the time constants left after the cancellation, in s.
    """

    Kp: float
    Ti: float
    plant_gain: float
    time_constants: tuple[float, ...]
    T_sigma: float

    @property
    def Ki(self) -> float:
        """Integral gain ``Kp / Ti`` of the parallel form ``Kp + Ki / s``."""
        return self.Kp / self.Ti

    @property
    def loop_gain(self) -> float:
        """Gain ``K = 1 / (2 T_sigma)`` of the shaped loop ``K / (s (T_sigma s + 1))``, in 1/s."""
        return 1.0 / (2.0 * self.T_sigma)

    def controller(self, name: str = "controller") -> control.StateSpace:
        """The controller ``Kp (1 + 1 / (Ti s))`` as a state-space model, input ``e``, output ``u``."""
        return pid(self.Kp, self.Ki, name=name)


def magnitude_optimum_pi(plant) -> MagnitudeOptimumPI:
    """Tune a PI controller by the magnitude optimum for a plant of real, stable poles and no zeros.

    Parameters
    ----------
    plant : control.LTI
        A single-input single-output plant, e.g. ``control.tf(2, [1, 3, 2])`` or a
        state-space model.

    Returns
    -------
    MagnitudeOptimumPI
        ``Ti`` the largest time constant, ``Kp = Ti / (2 K_s T_sigma)``.

    Raises
    ------
    ValueError
        If the plant is not single-input single-output; has no pole, a single pole
        (nothing is left to shape once it is cancelled), a complex, unstable or
        integrating pole; or a finite zero.

    Examples
    --------
    >>> tuned = magnitude_optimum_pi(control.tf(1, [1, 11, 10]))   # time constants 1 s and 0.1 s
    >>> round(tuned.Ti, 3), round(tuned.Kp, 3)
    (1.0, 50.0)
    """
    if not isinstance(plant, control.LTI):
        raise ValueError(f"the plant must be a python-control system (tf or ss), got {type(plant).__name__}.")
    if (plant.ninputs, plant.noutputs) != (1, 1):
        raise ValueError(f"the magnitude optimum is for one input and one output; this plant has "
                         f"{plant.ninputs} inputs and {plant.noutputs} outputs: pick one channel.")
    transfer = control.tf(plant)
    poles = np.roots(np.atleast_1d(np.squeeze(transfer.den[0][0])))
    numerator = np.trim_zeros(np.atleast_1d(np.squeeze(transfer.num[0][0])), "f")
    zeros = np.roots(numerator) if numerator.size else np.array([])
    if poles.size == 0:
        raise ValueError("the plant has no pole (a static gain): there is no time constant to cancel.")
    if np.any(np.abs(poles.imag) > 1e-9 * np.maximum(1.0, np.abs(poles))):
        raise ValueError(f"the plant has complex poles {format_poles(poles)}: the magnitude optimum by time "
                         "constants needs real poles (an oscillating plant has no time constant to cancel).")
    poles = poles.real
    if np.any(poles >= 0.0):
        raise ValueError(f"the plant has poles at {format_poles(poles)}, not all in the left half-plane: cancelling an "
                         "unstable or integrating pole is not allowed (use the symmetric optimum instead).")
    if poles.size == 1:
        raise ValueError("the plant has one pole only: once the PI zero cancels it, no time constant is left "
                         "to set the gain against (any gain gives a first-order loop).")
    if zeros.size:
        raise ValueError(f"the plant has zeros at {format_poles(zeros)}: the sum of the small time constants "
                         "approximates a plant of poles only.")
    time_constants = tuple(sorted((-1.0 / poles).tolist(), reverse=True))
    Ti, T_sigma = time_constants[0], float(sum(time_constants[1:]))
    plant_gain = float(np.real(control.dcgain(transfer)))
    Kp = Ti / (2.0 * plant_gain * T_sigma)
    return MagnitudeOptimumPI(Kp=Kp, Ti=Ti, plant_gain=plant_gain, time_constants=time_constants, T_sigma=T_sigma)

