"""Solution regions of exercise cells and their placeholders.

A solution region is the block of lines from a line ``# BEGIN SOLUTION`` to a
line ``# END SOLUTION`` (indentation may precede both markers). Releasing a lab
replaces each region, markers included, by one line that raises
``NotImplementedError`` at the indentation of the ``BEGIN`` marker, so the cell
stays valid Python and tells the student which exercise to answer.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass

__all__ = ["SolutionMarkerError", "SolutionRegion", "find_solution_regions", "placeholder", "strip_solutions"]

BEGIN_MARKER = "# BEGIN SOLUTION"
END_MARKER = "# END SOLUTION"

_MARKER = re.compile(r"^(?P<indent>[ \t]*)# (?P<kind>BEGIN|END) SOLUTION[ \t]*$")
# Anything that looks like a marker but is not exactly one would leak a solution if ignored.
_NEAR_MARKER = re.compile(r"#\s*(BEGIN|END)[ _-]*SOLUTION", re.IGNORECASE)


class SolutionMarkerError(ValueError):
    """Solution markers that do not pair up, or a malformed marker."""


@dataclass(frozen=True)
class SolutionRegion:
    """Lines ``begin`` to ``end`` (0-based, both markers included) of a cell's source."""

    begin: int
    end: int
    indent: str


def find_solution_regions(source: str) -> list[SolutionRegion]:
    """The solution regions of a cell's source, in order.

    Parameters
    ----------
    source : str
        The cell's source.

    Returns
    -------
    list of SolutionRegion

    Raises
    ------
    SolutionMarkerError
        For a BEGIN without END, an END without BEGIN, nested regions, or a
        line that resembles a marker without being one (e.g. ``#BEGIN SOLUTION``).
    """
    regions: list[SolutionRegion] = []
    opened: tuple[int, str] | None = None
    for number, line in enumerate(source.splitlines()):
        marker = _MARKER.match(line)
        if marker is None:
            if _NEAR_MARKER.search(line):
                raise SolutionMarkerError(
                    f"line {number + 1} looks like a solution marker but is not exactly "
                    f"'{BEGIN_MARKER}' or '{END_MARKER}': {line.strip()!r}")
            continue
        if marker["kind"] == "BEGIN":
            if opened is not None:
                raise SolutionMarkerError(f"line {number + 1}: '{BEGIN_MARKER}' inside the solution region "
                                          f"opened at line {opened[0] + 1} (regions cannot nest)")
            opened = (number, marker["indent"])
        else:
            if opened is None:
                raise SolutionMarkerError(f"line {number + 1}: '{END_MARKER}' without a '{BEGIN_MARKER}' before it")
            regions.append(SolutionRegion(opened[0], number, opened[1]))
            opened = None
    if opened is not None:
        raise SolutionMarkerError(f"line {opened[0] + 1}: '{BEGIN_MARKER}' is never closed by '{END_MARKER}'")
    return regions


def placeholder(exercise: str, indent: str = "") -> str:
    """The line that stands in for a solution: it raises ``NotImplementedError`` naming ``exercise``."""
    message = f"{exercise}: replace this line with your solution"
    return f"{indent}raise NotImplementedError({json.dumps(message)})"  # a JSON string is a Python literal


def strip_solutions(source: str, exercise: str) -> tuple[str, list[str]]:
    """Replace every solution region of ``source`` by a placeholder.

    Parameters
    ----------
    source : str
        The instructor's cell source.
    exercise : str
        The exercise id the placeholder names, e.g. ``"01.task1"``.

    Returns
    -------
    released : str
        The source without solutions.
    removed : list of str
        The solution lines that were removed (markers excluded), for checking
        that none of them is left anywhere.

    Raises
    ------
    SolutionMarkerError
        See :func:`find_solution_regions`.
    """
    lines = source.splitlines()
    regions = find_solution_regions(source)
    released: list[str] = []
    removed: list[str] = []
    start = 0
    for region in regions:
        released.extend(lines[start:region.begin])
        released.append(placeholder(exercise, region.indent))
        removed.extend(lines[region.begin + 1:region.end])
        start = region.end + 1
    released.extend(lines[start:])
    text = "\n".join(released)
    if source.endswith("\n") and regions:
        text += "\n"
    return (text if regions else source), removed
