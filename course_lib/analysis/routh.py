"""The Routh array: how many roots of a polynomial lie in the right half plane, without solving for them.

A teaching re-derivation (lecture viii): :func:`routh_table` builds the array for
numbers (a numpy array) or for symbols (a sympy matrix, the gain as a symbol), with
both special cases of the textbook — a zero first element (replaced by a small
``epsilon > 0``) and a row of zeros (replaced by the derivative of the auxiliary
polynomial). :func:`routh_count` reads it: sign changes in the first column are the
roots in the right half plane. Both are tested against ``numpy.roots``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["routh_table", "routh_count", "RouthCount", "EPSILON", "ZERO_TOLERANCE"]

#: The small positive number that replaces a zero first element in a numeric array, relative to the
#: largest coefficient: small enough for the signs that follow, large enough for double precision.
EPSILON = 1e-7

#: A computed entry of a numeric array counts as 0 when it is this small relative to the two
#: products it is the difference of, ``(|b1 c(j+1)| + |c1 b(j+1)|) / |b1|``: what is left of them
#: after rounding (roots on the imaginary axis given as floats leave such a residue of a zero row).
ZERO_TOLERANCE = 1e-9


def _is_symbolic(coefficients, with_symbols: bool = False) -> bool:
    """Whether a coefficient is a sympy object (``with_symbols``: one that holds a symbol)."""
    import sys

    sympy = sys.modules.get("sympy")          # none was given if sympy was never imported
    if sympy is None:
        return False
    return any(isinstance(c, sympy.Basic) and (not with_symbols or not c.is_number) for c in coefficients)


def _coefficient_list(coefficients) -> list:
    if isinstance(coefficients, (str, bytes)):
        raise ValueError("coefficients must be the polynomial's coefficients, highest power first, "
                         f"e.g. [1, 5, 3, 2] for s^3 + 5 s^2 + 3 s + 2; got {coefficients!r}.")
    try:
        values = list(np.ravel(np.asarray(coefficients, dtype=object)))
    except TypeError:
        raise ValueError("coefficients must be a sequence of numbers (or sympy expressions), highest "
                         f"power first; got {coefficients!r}.") from None
    if not values:
        raise ValueError("coefficients must hold at least one coefficient.")
    return values


@dataclass
class _Rules:
    """How one kind of entries (floats or sympy expressions) is computed with and tested for zero."""

    zero: object
    epsilon: object
    simplify: object
    is_zero: object


def _numeric_rules(values) -> tuple[list, _Rules]:
    try:
        numbers = [float(v) for v in values]
    except (TypeError, ValueError):
        raise ValueError(f"coefficients must be real numbers (or sympy expressions); got {values!r}.") from None
    if not all(np.isfinite(numbers)):
        raise ValueError(f"coefficients must be finite numbers; got {numbers!r}.")
    scale = max(abs(v) for v in numbers) or 1.0
    return numbers, _Rules(0.0, EPSILON * scale, float, None)


def _symbolic_rules(values) -> tuple[list, _Rules]:
    import sympy

    # Every float, alone or inside an expression (0.04*K), becomes the rational of its shortest decimal
    # form (5.002e-5 -> 2501/50000000): exact arithmetic, and no surd guessed from a float
    # (1.4142135623730951 stays that number, not sqrt(2)).
    def exact(value):
        expression = sympy.sympify(value)
        return expression.xreplace({f: sympy.Rational(repr(float(f))) for f in expression.atoms(sympy.Float)})

    entries = [exact(v) for v in values]
    return entries, _Rules(sympy.Integer(0), sympy.Symbol("epsilon", positive=True),
                           lambda x: sympy.factor(sympy.cancel(x)), lambda x: sympy.simplify(x) == 0)


def _build(values, rules: _Rules, symbolic: bool):
    """The array as a list of rows, and what happened: the special cases and the auxiliary polynomials."""
    n = len(values) - 1
    width = n // 2 + 1
    rows = [list(values[0::2]) + [rules.zero] * (width - len(values[0::2])),
            list(values[1::2]) + [rules.zero] * (width - len(values[1::2]))]
    # Below what size each entry counts as 0: a coefficient of the polynomial against the largest one,
    # a computed entry against the two products it is the difference of (ZERO_TOLERANCE).
    given = 1e-12 * max(abs(v) for v in values) if not symbolic else 0.0
    thresholds = [[given] * width, [given] * width]
    events = []

    def zero(x, threshold) -> bool:
        if symbolic:
            return rules.is_zero(x)
        return abs(x) <= threshold

    rows, thresholds = rows[:n + 1], thresholds[:n + 1]
    i = 1
    while i <= n:
        if i >= len(rows):
            above, above2 = rows[i - 1], rows[i - 2]
            pivot = above[0]
            rows.append([rules.simplify((pivot * above2[j + 1] - above2[0] * above[j + 1]) / pivot)
                         if j + 1 < width else rules.zero for j in range(width)])
            thresholds.append([0.0] * width if symbolic else      # (|b1 c(j+1)| + |c1 b(j+1)|) / |b1|
                              [ZERO_TOLERANCE * (abs(above2[j + 1]) + abs(above2[0] * above[j + 1] / pivot))
                               if j + 1 < width else 0.0 for j in range(width)])
        row, above = rows[i], rows[i - 1]
        if all(zero(x, threshold) for x, threshold in zip(row, thresholds[i])):
            degree = n - (i - 1)                    # the auxiliary polynomial of the row above
            rows[i] = [rules.simplify((degree - 2 * k) * above[k]) if degree - 2 * k > 0 else rules.zero
                       for k in range(width)]
            events.append(("zero row", i, degree, list(above)))
        elif zero(row[0], thresholds[i][0]):
            row[0] = rules.epsilon
            events.append(("zero first element", i, None, None))
        i += 1
    return rows, events


def routh_table(coefficients):
    """The Routh array of ``a0 s^n + a1 s^(n-1) + ... + an``.

    The first two rows hold the coefficients ``a0, a2, a4, ...`` and
    ``a1, a3, a5, ...``; each further entry is
    ``(b1 c(j+1) - c1 b(j+1)) / b1`` from the two rows above it (``c`` two
    rows up, ``b`` one row up). Row ``k`` (from 0) belongs to ``s^(n-k)``.

    The special cases are handled as in the textbooks:

    - a **zero first element** in a row that is not all zero is replaced by a small
      ``epsilon > 0`` (numbers: :data:`EPSILON` times the largest coefficient;
      symbols: the sympy symbol ``epsilon``, positive, to be taken to 0);
    - a **row of zeros** is replaced by the coefficients of the derivative of the
      auxiliary polynomial formed from the row above (its roots, symmetric about
      the origin, are also roots of the polynomial: on the imaginary axis, for
      instance). With numbers, a computed entry counts as 0 when it is below
      :data:`ZERO_TOLERANCE` times the size of the two products it is formed of,
      so that the rounding of float coefficients does not hide such a row.

    Parameters
    ----------
    coefficients : sequence of float, or of sympy expressions
        The polynomial's coefficients, highest power first (``a0 != 0``). When
        one of them is a sympy object (a gain ``K``, or ``sympy.Integer(1)`` to
        ask for exact arithmetic), the array is computed symbolically; floats, alone
        or inside an expression (``0.04*K``), then count as the exact rationals of
        their decimal form (``0.04`` is ``1/25``).

    Returns
    -------
    numpy.ndarray or sympy.Matrix
        ``n + 1`` rows and ``n // 2 + 1`` columns (zeros pad the rows): floats
        for numbers, simplified sympy expressions for symbols.

    Examples
    --------
    >>> routh_table([1.0, 5.0, 3.0, 2.0])[:, 0].round(3).tolist()
    [1.0, 5.0, 2.6, 2.0]
    >>> import sympy
    >>> K = sympy.Symbol("K")
    >>> list(routh_table([1, 5, K - 6, K])[:, 0])
    [1, 5, 2*(2*K - 15)/5, K]
    """
    values = _coefficient_list(coefficients)
    symbolic = _is_symbolic(values)
    values, rules = (_symbolic_rules if symbolic else _numeric_rules)(values)
    if (rules.is_zero(values[0]) if symbolic else values[0] == 0.0):
        raise ValueError("The leading coefficient a0 (of the highest power) must not be 0: drop leading zeros.")
    rows, _ = _build(values, rules, symbolic)
    if symbolic:
        import sympy

        return sympy.Matrix(rows)
    return np.array(rows, dtype=float)


@dataclass(frozen=True)
class RouthCount:
    """What the Routh array of a polynomial with numeric coefficients says about its roots.

    Attributes
    ----------
    table : numpy.ndarray
        The array (:func:`routh_table`).
    first_column : numpy.ndarray
        Its first column.
    right_half_plane : int
        Roots with a positive real part: the sign changes of the first column.
    imaginary_axis : int
        Roots on the imaginary axis (0 included), found through the auxiliary
        polynomial of a row of zeros.
    cases : tuple of str
        The special cases met, as sentences.
    auxiliary : numpy.ndarray or None
        Coefficients (highest power first) of the first auxiliary polynomial.
    """

    table: np.ndarray
    first_column: np.ndarray
    right_half_plane: int
    imaginary_axis: int
    cases: tuple
    auxiliary: np.ndarray | None

    @property
    def stable(self) -> bool:
        """All roots in the open left half plane."""
        return self.right_half_plane == 0 and self.imaginary_axis == 0

    @property
    def verdict(self) -> str:
        """``"stable"``, ``"marginally stable"`` (roots on the axis, none right) or ``"unstable"``."""
        if self.right_half_plane:
            return "unstable"
        return "marginally stable" if self.imaginary_axis else "stable"


def _sign_changes(column) -> int:
    signs = np.sign(column[column != 0.0])
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def routh_count(coefficients) -> RouthCount:
    """Count the roots in the right half plane (and on the imaginary axis) by the Routh array.

    The number of sign changes in the first column is the number of roots with a
    positive real part. After a row of zeros, the auxiliary polynomial ``p(s)`` of
    degree ``d`` above it has roots symmetric about the origin; the sign changes
    from its row down are its roots in the right half plane, so
    ``d - 2 * changes`` of its roots lie on the imaginary axis.

    Parameters
    ----------
    coefficients : sequence of float
        Real coefficients, highest power first.

    Returns
    -------
    RouthCount

    Examples
    --------
    Example 17 of lecture viii at K = 5 and at K = 10, ``s^3 + 5 s^2 + (K - 6) s + K``:

    >>> routh_count([1, 5, -1, 5]).right_half_plane, routh_count([1, 5, 4, 10]).right_half_plane
    (2, 0)
    """
    values = _coefficient_list(coefficients)
    if _is_symbolic(values, with_symbols=True):
        raise ValueError("routh_count needs numbers; for a symbolic array use routh_table and require its "
                         "first column to be positive.")
    values, rules = _numeric_rules(values)
    if values[0] == 0.0:
        raise ValueError("The leading coefficient a0 (of the highest power) must not be 0: drop leading zeros.")
    rows, events = _build(values, rules, False)
    table = np.array(rows, dtype=float)
    column = table[:, 0]
    n = len(values) - 1
    cases, auxiliary, imaginary = [], None, 0
    for kind, row, degree, above in events:
        power = n - row
        if kind == "zero first element":
            cases.append(f"row s^{power}: its first element is 0, replaced by a small ε > 0")
        else:
            aux = np.zeros(degree + 1)
            aux[0::2] = np.asarray(above, dtype=float)[:degree // 2 + 1]
            cases.append(f"row s^{power}: all zeros, replaced by the derivative of the auxiliary polynomial "
                         f"of row s^{power + 1}")
            if auxiliary is None:
                auxiliary = aux
                imaginary = degree - 2 * _sign_changes(column[row - 1:])
    return RouthCount(table, column, _sign_changes(column), int(imaginary), tuple(cases), auxiliary)
