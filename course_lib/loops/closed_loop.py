"""A closed loop as matrices with named signals, which can simulate itself."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import control
import numpy as np

from .. import analysis, sim

__all__ = ["ClosedLoop", "Response"]


@dataclass(frozen=True)
class Response:
    """Signals of a simulated closed loop on a time grid.

    Read a signal by name, ``response["y"]``, or as an attribute where the name
    allows it, ``response.y``.

    Attributes
    ----------
    t : numpy.ndarray
        The time grid in s.
    signals : dict of str to numpy.ndarray
        Every output of the loop, and its inputs under their names, by name.
    """

    t: np.ndarray
    signals: dict

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.signals[name]
        except KeyError:
            raise KeyError(f"No signal {name!r}; the response has {list(self.signals)}.") from None

    def __getattr__(self, name: str) -> np.ndarray:
        signals = self.__dict__.get("signals", {})
        if name in signals:
            return signals[name]
        raise AttributeError(f"Response has no signal {name!r}; it has {list(signals)}.")


def _input_signal(name: str, value, t: np.ndarray) -> np.ndarray:
    """An input over ``t`` from a number (a step at t = 0), an array or a function of time."""
    if callable(value):
        value = value(t)
    signal = np.asarray(value, dtype=float)
    if signal.ndim == 0:
        return np.full(t.size, float(signal))
    if signal.shape != t.shape:
        raise ValueError(f"{name} must be a number, a function of t, or an array of {t.size} values "
                         f"(one per time point); got shape {signal.shape}.")
    return signal


@dataclass(frozen=True)
class ClosedLoop:
    """A closed loop ``x' = A x + B w, z = C x + D w`` with named inputs, outputs and states.

    Built by :func:`~course_lib.loops.close_loop`,
    :func:`~course_lib.loops.state_feedback_loop` and
    :func:`~course_lib.loops.observer_loop`; each says which signals it has.
    The inputs are at least the reference ``r`` and the disturbance ``d``; the
    outputs at least ``y``, ``u`` and ``e = r - y``.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...] = ("r", "d")
    outputs: tuple[str, ...] = ("y", "u", "e")
    name: str = "closed_loop"

    def poles(self) -> np.ndarray:
        """Closed-loop poles (eigenvalues of ``A``)."""
        return np.linalg.eigvals(self.A) if self.A.size else np.zeros(0, dtype=complex)

    def is_stable(self) -> bool:
        """Whether every closed-loop pole is in the open left half plane."""
        return analysis.is_stable(self.poles())

    def stability(self) -> str:
        """``"stable"``, ``"marginally stable"`` or ``"unstable"`` (see :func:`course_lib.analysis.stability`)."""
        return analysis.stability(self.poles())

    def dc_gain(self) -> np.ndarray:
        """Static gain from the inputs to the outputs, ``D - C A^-1 B`` (outputs x inputs).

        Meaningful for a stable loop, where it gives the steady state after steps.
        """
        return analysis.dc_gain(self.A, self.B, self.C, self.D)

    def gain(self, output: str, input: str) -> float:
        """Static gain of one channel, e.g. ``loop.gain("y", "r")``."""
        return float(self.dc_gain()[self._index("output", output), self._index("input", input)])

    def _index(self, kind: str, name: str) -> int:
        names = self.inputs if kind == "input" else self.outputs
        if name not in names:
            raise ValueError(f"The loop has no {kind} {name!r}; its {kind}s are {list(names)}.")
        return names.index(name)

    def to_statespace(self) -> control.StateSpace:
        """The closed loop as a named :class:`control.StateSpace`."""
        return control.ss(self.A, self.B, self.C, self.D, states=list(self.states),
                          inputs=list(self.inputs), outputs=list(self.outputs), name=self.name)

    def channel(self, output: str = "y", input: str = "r") -> control.StateSpace:
        """The SISO channel ``input -> output`` as a :class:`control.StateSpace`."""
        return analysis.channel(self.to_statespace(), input, output)

    def simulate(self, t, x0=None, **inputs: float | np.ndarray | Callable) -> Response:
        """Simulate the loop on the uniform grid ``t``, inputs held between grid points.

        Parameters
        ----------
        t : array_like
            Uniform, increasing time grid in s (:func:`course_lib.sim.time_grid`).
        x0 : array_like, optional
            Initial state in the order of :attr:`states` (zeros by default).
        **inputs : float, array_like or callable
            Each input by name (``r=1.0``, ``d=sim.step_input(t, 5.0, at=30.0)``,
            ``r=lambda t: np.sin(t)``): a number is constant from t = 0 (a
            step), an array gives a value per time point, a function is called
            with ``t``. Inputs left out are 0.

        Returns
        -------
        Response
            Every output and input of the loop by name; after the state leaves
            1e8 (a diverging loop) the outputs are ``nan``.

        Examples
        --------
        >>> from course_lib import design, loops, models, sim
        >>> loop = loops.close_loop(models.cruise_car(), design.pid(500.0, 100.0),
        ...                         control_input="tau", disturbance_input="R")
        >>> t = sim.time_grid(60.0)
        >>> response = loop.simulate(t, r=20.0, d=sim.step_input(t, 15000.0, at=30.0))
        >>> round(float(response.y[-1]), 1) > 15
        True
        """
        t = np.asarray(t, dtype=float)
        unknown = sorted(set(inputs) - set(self.inputs))
        if unknown:
            raise ValueError(f"The loop has no input {unknown[0]!r}; its inputs are {list(self.inputs)}.")
        u = np.vstack([_input_signal(name, inputs.get(name, 0.0), t) for name in self.inputs])
        if x0 is not None:
            x0 = np.asarray(x0, dtype=float).ravel()
            if x0.size != len(self.states):
                raise ValueError(f"x0 must hold {len(self.states)} values, one per state {list(self.states)}; "
                                 f"got {x0.size}.")
        z = sim.simulate(self.A, self.B, self.C, self.D, t, u, x0=x0)
        signals = dict(zip(self.outputs, z))
        signals.update((name, row) for name, row in zip(self.inputs, u) if name not in signals)
        return Response(t, signals)
