"""Read a student's answer as what a check needs, or fail with a sentence that says what was expected.

Every function here either returns the answer in a clean form (a float, a 1-D
float array, an increasing time grid, a python-control system, one channel of
it) or raises :class:`~course_lib.checks.CheckFailed` naming the variable, so
a check cell prints a hint instead of a traceback.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from .verdict import CheckFailed

if TYPE_CHECKING:                       # python-control is imported only where a system is checked,
    import control                      # so that checks of plain numbers stay quick to import

__all__ = ["as_number", "as_signal", "as_time_grid", "as_function", "as_system", "as_channel", "as_state_space"]


def as_number(name: str, value) -> float:
    """``value`` as a finite float.

    Parameters
    ----------
    name : str
        The variable's name in the notebook, used in the message.
    value : float or array_like of one element
        The answer.

    Returns
    -------
    float

    Raises
    ------
    CheckFailed
        If ``value`` is not one finite number.
    """
    try:
        number = float(np.asarray(value, dtype=float).reshape(()))
    except (TypeError, ValueError):
        raise CheckFailed(f"{name} should be a single number, got {value!r}.") from None
    if not np.isfinite(number):
        raise CheckFailed(f"{name} should be a finite number, got {number!r}.")
    return number


def as_signal(name: str, value, length: int | None = None) -> np.ndarray:
    """``value`` as one signal: a 1-D float array, of ``length`` points if given.

    Parameters
    ----------
    name : str
        The variable's name in the notebook, used in the message.
    value : array_like
        The answer; singleton dimensions (a ``(1, n)`` output of
        python-control) are squeezed away.
    length : int, optional
        The number of points it must have (that of its time vector).

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    CheckFailed
        If ``value`` is not numbers, not one signal, or has the wrong length.
    """
    try:
        array = np.asarray(value, dtype=float).squeeze()
    except (TypeError, ValueError):
        raise CheckFailed(f"{name} should be an array of numbers.") from None
    if array.ndim != 1:
        raise CheckFailed(f"{name} should be one signal (a 1-D array), got shape {array.shape}.")
    if length is not None and array.size != length:
        raise CheckFailed(f"{name} has {array.size} points but the time vector has {length}.")
    return array


def as_time_grid(value, until: float, why: str, example: str, name: str = "t") -> np.ndarray:
    """``value`` as a time grid: strictly increasing, from 0 to at least ``until`` seconds.

    The grid may be uniform or not and have any number of points; checks compare
    on the grid the student chose.

    Parameters
    ----------
    value : array_like
        The answer, time points in s.
    until : float
        The last time the grid must reach, in s.
    why : str
        Why it must reach ``until``, completing "... so that ...", e.g.
        ``"the step response has settled"``.
    example : str
        A grid that works, as code, e.g. ``"np.linspace(0, 60, 601)"``.
    name : str, optional
        The variable's name in the notebook.

    Returns
    -------
    numpy.ndarray

    Raises
    ------
    CheckFailed
        If the grid does not start at 0, stops early, or does not increase.
    """
    t = as_signal(name, value)
    if t.size < 2 or abs(t[0]) > 1e-9 or t[-1] < until - 1e-9 or np.any(np.diff(t) <= 0):
        raise CheckFailed(f"{name} should increase from 0 to at least {until:g} s, so that {why}; "
                          f"e.g. {name} = {example}.")
    return t


def as_function(name: str, value, signature: str) -> Callable:
    """``value`` if it can be called.

    Parameters
    ----------
    name : str
        The variable's name in the notebook.
    value : object
        The answer.
    signature : str
        How it is called, for the message, e.g. ``"y_free(t, y0)"``.

    Returns
    -------
    callable

    Raises
    ------
    CheckFailed
        If ``value`` cannot be called.
    """
    if not callable(value):
        raise CheckFailed(f"{name} should be a function {signature}, got {type(value).__name__}.")
    return value


def as_system(name: str, value, kinds: tuple[type, ...] | None = None, what: str = "") -> control.LTI:
    """``value`` as a python-control system of one of ``kinds``.

    Parameters
    ----------
    name : str
        The variable's name in the notebook.
    value : object
        The answer.
    kinds : tuple of type, optional
        Accepted classes, e.g. ``(control.TransferFunction,)``; by default any
        ``control.LTI``.
    what : str, optional
        How to build one, for the message, e.g. ``"control.tf"``.

    Returns
    -------
    control.LTI

    Raises
    ------
    CheckFailed
        If ``value`` is not such a system.
    """
    if kinds is None:
        import control

        kinds = (control.LTI,)
    if not isinstance(value, kinds):
        wanted = what or "a python-control system (control.tf, control.ss or control.interconnect)"
        raise CheckFailed(f"{name} should be {wanted}, got {type(value).__name__}.")
    return value


def as_channel(name: str, system: control.LTI, input: str, output: str) -> control.LTI:
    """The channel of ``system`` from the signal named ``input`` to the one named ``output``.

    Parameters
    ----------
    name : str
        The variable's name in the notebook.
    system : control.LTI
        The student's system, with named signals.
    input, output : str
        The signal names the task asks for.

    Returns
    -------
    control.LTI
        A single-input single-output system.

    Raises
    ------
    CheckFailed
        If the system has no such input or output.
    """
    inputs, outputs = list(system.input_labels), list(system.output_labels)
    if input not in inputs or output not in outputs:
        raise CheckFailed(f"{name} has the inputs {inputs} and the outputs {outputs}: the task asks for an "
                          f"input named {input!r} and an output named {output!r} (inputs=..., outputs=...).")
    return system[outputs.index(output), inputs.index(input)]


def as_state_space(A, B, C, D, states: int, what: str = "the model", state_names: str = "states"):
    """Four state-space matrices of a single-input single-output model, as float arrays.

    ``B`` and ``C`` may be given flat, ``D`` as a number; the shapes are made
    ``(n, n)``, ``(n, 1)``, ``(1, n)`` and ``(1, 1)``.

    Parameters
    ----------
    A, B, C, D : array_like
        The student's matrices.
    states : int
        How many states the task's system has.
    what : str, optional
        What the matrices are of, for the messages (``"the controllable canonical form"``).
    state_names : str, optional
        What the states are, for the message about their number (``"two angles and two speeds"``).

    Returns
    -------
    tuple of numpy.ndarray
        ``(A, B, C, D)``.

    Raises
    ------
    CheckFailed
        If a matrix holds complex numbers or no numbers, or the shapes do not fit.
    """
    matrices = (A, B, C, D)
    if any(not isinstance(X, str) and np.iscomplexobj(np.asarray(X)) for X in matrices):
        raise CheckFailed(f"the matrices of {what} should be real: a modal (diagonal) realization has complex "
                          "entries; write the equations in physical states instead.")
    try:
        A, B, C, D = (np.atleast_2d(np.asarray(X, dtype=float)) for X in matrices)
    except (TypeError, ValueError):
        raise CheckFailed(f"the matrices of {what} should be arrays (or nested lists) of numbers.") from None
    n = states
    if A.shape != (n, n):
        raise CheckFailed(f"the system has {n} states ({state_names}), so A of {what} should be {n} x {n}; "
                          f"got {A.shape}.")
    B = B.reshape(n, 1) if B.size == n else B
    C = C.reshape(1, n) if C.size == n else C
    D = D.reshape(1, 1) if D.size == 1 else D
    if B.shape != (n, 1) or C.shape != (1, n) or D.shape != (1, 1):
        raise CheckFailed(f"with one input and one output, B should be {n} x 1, C 1 x {n} and D 1 x 1; "
                          f"got {B.shape}, {C.shape} and {D.shape}.")
    if not all(np.all(np.isfinite(X)) for X in (A, B, C, D)):
        raise CheckFailed(f"the matrices of {what} should hold finite numbers only.")
    return A, B, C, D
