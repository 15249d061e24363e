"""Input validation shared by the public functions of :mod:`course_lib`.

Every check raises :class:`ValueError` with a sentence that names the parameter,
the value it got and what would have been valid, so that a student reading the
message knows what to change.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

__all__ = ["positive", "nonnegative", "finite", "one_of"]


def finite(name: str, value) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}.") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be a finite number, got {value!r}.")
    return number


def positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float, or raise if it is not finite and > 0."""
    number = finite(name, value)
    if number <= 0.0:
        unit_text = f" {unit}" if unit else ""
        raise ValueError(
            f"{name} must be a positive number{unit_text}, got {value!r}."
        )
    return number


def nonnegative(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float, or raise if it is not finite and >= 0."""
    number = finite(name, value)
    if number < 0.0:
        unit_text = f" {unit}" if unit else ""
        raise ValueError(
            f"{name} must be zero or positive{unit_text}, got {value!r}."
        )
    return number


def one_of(name: str, value, options: Iterable[str]) -> str:
    """Return ``value`` if it is one of ``options``, or raise listing them."""
    options = tuple(options)
    if value not in options:
        listed = ", ".join(repr(option) for option in options)
        raise ValueError(f"{name} must be one of {listed}; got {value!r}.")
    return value
