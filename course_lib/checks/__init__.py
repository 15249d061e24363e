"""Exercise checks: one line of verdict, and a hint when the answer is wrong.

A check cell of a lab calls one function of the lab's module here, e.g.
``checks.lab01.task1(Kp, Ki, t, v)``. It prints ``✅ ...`` when the answer holds,
and otherwise prints ``❌ ...`` and raises :class:`CheckFailed` (an
``AssertionError``) whose message says what is wrong and how to find out why.
References are always computed from the course's models with the task's own
values, never pasted in.

The helpers below are what those functions are built from.
"""

from __future__ import annotations

import numpy as np

__all__ = ["CheckFailed", "Check", "close_to"]


class CheckFailed(AssertionError):
    """A check found the answer wrong; the message holds the hint."""


class Check:
    """Collect the verdict of one exercise.

    Use it as a context manager: inside, call :meth:`require` for every
    condition; on leaving, a one-line verdict is printed, and a failed
    condition is raised as :class:`CheckFailed`.

    Parameters
    ----------
    title : str
        What is being checked, e.g. ``"Task 1 (PI design)"``.

    Examples
    --------
    >>> with Check("Task 0 (warm-up)") as check:
    ...     check.require(1 + 1 == 2, "1 + 1 should be 2.")
    ...     check.passed("arithmetic works")
    ✅ Task 0 (warm-up): arithmetic works
    """

    def __init__(self, title: str):
        self.title = title
        self._summary = "correct"

    def require(self, condition, message: str) -> None:
        """Fail the check with ``message`` (what is wrong, and a hint) unless ``condition``."""
        if not bool(condition):
            raise CheckFailed(message)

    def passed(self, summary: str) -> None:
        """Set the text printed after the title when the check passes."""
        self._summary = summary

    def __enter__(self) -> "Check":
        return self

    def __exit__(self, kind, error, _traceback) -> bool:
        if error is None:
            print(f"✅ {self.title}: {self._summary}")
            return False
        if isinstance(error, CheckFailed):
            print(f"❌ {self.title}: {error}")
            return False
        if isinstance(error, NotImplementedError):
            print(f"⏳ {self.title}: not answered yet")
            return False
        return False


def close_to(actual, expected, rtol: float = 1e-2, atol: float = 0.0) -> bool:
    """Whether ``actual`` matches ``expected`` elementwise within the tolerances.

    Unlike :func:`numpy.allclose` it is ``False`` (not an error) for mismatched
    shapes or values that are not numbers, so a check can turn it into a hint.
    """
    try:
        actual = np.asarray(actual, dtype=float)
        expected = np.asarray(expected, dtype=float)
    except (TypeError, ValueError):
        return False
    if actual.shape != expected.shape:
        return False
    return bool(np.all(np.isfinite(actual)) and np.allclose(actual, expected, rtol=rtol, atol=atol))


def as_number(name: str, value) -> float:
    """``value`` as a finite float, or :class:`CheckFailed` naming ``name``."""
    try:
        number = float(np.asarray(value, dtype=float).reshape(()))
    except (TypeError, ValueError):
        raise CheckFailed(f"{name} should be a single number, got {value!r}.") from None
    if not np.isfinite(number):
        raise CheckFailed(f"{name} should be a finite number, got {number!r}.")
    return number


def as_signal(name: str, value, length: int | None = None) -> np.ndarray:
    """``value`` as a 1-D float array (of ``length`` points), or :class:`CheckFailed`."""
    try:
        array = np.asarray(value, dtype=float).squeeze()
    except (TypeError, ValueError):
        raise CheckFailed(f"{name} should be an array of numbers.") from None
    if array.ndim != 1:
        raise CheckFailed(f"{name} should be one signal (a 1-D array), got shape {array.shape}.")
    if length is not None and array.size != length:
        raise CheckFailed(f"{name} has {array.size} points but the time vector has {length}.")
    return array
