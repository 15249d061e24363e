"""The gradebook (one CSV row per submission) and the students' feedback files.

``grades.csv`` has the columns ``submission``, one per grade id in the lab's
order (points earned), ``total``, ``max`` and ``status``. A submission that
could not be run at all has empty point cells; one that ran part-way (``kernel
died``, ``timed out``) has the points it earned before it stopped.

Feedback goes into ``<csv stem>-feedback/`` next to the CSV, one Markdown file
per submission, named after the submission's file name.
"""

from __future__ import annotations

import csv
from collections import Counter
from collections.abc import Sequence
from pathlib import Path, PurePath

from .grade import SubmissionGrade
from .notebooks import Lab

__all__ = ["feedback_folder", "feedback_names", "format_points", "render_feedback", "submission_labels",
           "write_feedback", "write_gradebook"]


def format_points(points: float | None) -> str:
    """Points as the gradebook writes them: ``2``, ``1.5``; empty for ``None``."""
    return "" if points is None else f"{points:g}"


def submission_labels(given: Sequence[str]) -> list[str]:
    """How the gradebook names each submission: its file name, or the path as given when names clash.

    Parameters
    ----------
    given : sequence of str
        The submission paths as given on the command line.

    Returns
    -------
    list of str
        Unique labels in the same order; a path given twice gets ``" (2)"``, ... appended.
    """
    names = Counter(PurePath(path).name for path in given)
    labels = [PurePath(path).name if names[PurePath(path).name] == 1 else path for path in given]
    seen: Counter[str] = Counter()
    unique = []
    for label in labels:
        seen[label] += 1
        unique.append(label if seen[label] == 1 else f"{label} ({seen[label]})")
    return unique


def feedback_folder(csv_path: Path) -> Path:
    """The folder of the feedback files that belong to ``csv_path``."""
    return csv_path.with_name(f"{csv_path.stem}-feedback")


def feedback_names(labels: Sequence[str]) -> list[str]:
    """Unique, safe file names (``.md``) for the feedback of each label.

    ``alice.ipynb`` gives ``alice.md``; ``section-a/alice.ipynb`` gives
    ``section-a__alice.md``; other file types keep their suffix (``notes.txt.md``).
    """
    names: list[str] = []
    for label in labels:
        parts = [part for part in PurePath(label.replace("\\", "/")).parts if part not in ("/", ".", "..")]
        stem = "__".join(parts).lstrip(".") or "submission"
        stem = stem[:-len(".ipynb")] if stem.endswith(".ipynb") else stem
        name, number = f"{stem}.md", 1
        while name in names:
            number += 1
            name = f"{stem}-{number}.md"
        names.append(name)
    return names


def write_gradebook(csv_path: Path, lab: Lab, labels: Sequence[str], grades: Sequence[SubmissionGrade]) -> None:
    """Write the gradebook: one row per submission, in the order given.

    Parameters
    ----------
    csv_path : Path
        The CSV file to write (its folder must exist).
    lab : Lab
        The lab graded (its grade ids are the columns).
    labels : sequence of str
        The ``submission`` column, from :func:`submission_labels`.
    grades : sequence of SubmissionGrade
        The grades, in the same order as ``labels``.
    """
    with open(csv_path, "w", newline="", encoding="utf-8") as file:
        writer = csv.writer(file)
        writer.writerow(["submission", *lab.grade_ids, "total", "max", "status"])
        for label, grade in zip(labels, grades, strict=True):
            points = [None] * len(lab.items) if grade.checks is None else [check.points for check in grade.checks]
            writer.writerow([label, *map(format_points, points), format_points(grade.total),
                             format_points(lab.max_points), grade.status])


def render_feedback(label: str, lab: Lab, grade: SubmissionGrade) -> str:
    """The Markdown feedback for one submission."""
    lines = [f"# Feedback on {label}", "", f"Lab: {lab.path.name}", ""]
    if grade.checks is None:
        lines += [f"**Not graded: {grade.status}.** {grade.detail}".rstrip(), ""]
    else:
        lines += [f"**Score: {format_points(grade.total)} / {format_points(lab.max_points)}**"
                  + ("" if grade.graded else f" (status: {grade.status})"), ""]
        if not grade.graded:
            lines += [grade.detail, ""]
        lines += ["| Check | Points | Result |", "|---|---|---|"]
        for check in grade.checks:
            result = check.verdict or ("✅ passed" if check.points == check.max_points else "❌ failed")
            lines.append(f"| {check.grade_id} | {format_points(check.points)} / {format_points(check.max_points)} "
                         f"| {result.replace('|', '/')} |")
        failed = [check for check in grade.checks if check.problem]
        if failed:
            lines += ["", "## What to look at", ""]
            for check in failed:
                lines.append(f"- **{check.grade_id}**: {' '.join(check.problem.split())}")
    if grade.cell_problems:
        lines += ["", "## Errors in your cells", ""] + [f"- {' '.join(problem.split())}" for problem in grade.cell_problems]
    if grade.notes:
        lines += ["", "## Notes", ""] + [f"- {note}" for note in grade.notes]
    return "\n".join(lines).rstrip() + "\n"


def write_feedback(folder: Path, lab: Lab, labels: Sequence[str], grades: Sequence[SubmissionGrade]) -> list[Path]:
    """Write one feedback file per submission into ``folder`` (created if missing); return their paths."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for label, name, grade in zip(labels, feedback_names(labels), grades, strict=True):
        path = folder / name
        path.write_text(render_feedback(label, lab, grade), encoding="utf-8")
        paths.append(path)
    return paths
