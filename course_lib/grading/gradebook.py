"""The gradebook (one CSV row per submission) and the students' feedback files.

``grades.csv`` has the columns ``submission``, one per grade id in the lab's
order (points earned), ``total``, ``max`` and ``status``. A submission that
could not be run at all has empty point cells; one that ran part-way (``kernel
died``, ``timed out``) has the points it earned before it stopped.

Feedback goes into ``<csv stem>-feedback/`` next to the CSV, one Markdown file
per submission, named after the submission's file name.

A large class is graded in shards (:func:`shard`: disjoint slices of the
submissions sorted by name, one per machine or array task), whose gradebooks and
feedback :func:`merge_gradebooks` joins.
"""

from __future__ import annotations

import csv
from collections import Counter
from collections.abc import Sequence
from pathlib import Path, PurePath

from .grade import SubmissionGrade
from .notebooks import Lab

__all__ = ["MergeError", "feedback_folder", "feedback_names", "format_points", "merge_gradebooks", "render_feedback",
           "shard", "submission_labels", "write_feedback", "write_gradebook"]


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


def shard(items: Sequence, number: int, count: int) -> list[int]:
    """Indices of the ``number``-th (1-based) of ``count`` disjoint, contiguous slices of ``items`` sorted by name.

    Every item is in exactly one slice; slice sizes differ by at most one.

    Raises
    ------
    ValueError
        Unless ``1 <= number <= count``.
    """
    if not 1 <= number <= count:
        raise ValueError(f"shard {number}/{count}: K must be between 1 and N")
    order = sorted(range(len(items)), key=lambda index: (str(items[index]), index))
    size, extra = divmod(len(order), count)
    start = (number - 1) * size + min(number - 1, extra)
    return sorted(order[start:start + size + (1 if number <= extra else 0)])


class MergeError(ValueError):
    """Gradebooks that cannot be merged (different labs or columns, a submission in two of them, a clash)."""


def merge_gradebooks(parts: Sequence[Path], out: Path) -> int:
    """Join the gradebooks of several shards (and their feedback folders) into one.

    Parameters
    ----------
    parts : sequence of Path
        The shards' CSV files; their rows are kept in this order.
    out : Path
        The merged CSV; the feedback files of every part are copied into its feedback folder.

    Returns
    -------
    int
        Number of submissions in the merged gradebook.

    Raises
    ------
    MergeError
        When the parts' headers differ, a submission or feedback file appears in two
        parts, or ``out`` is one of the parts. Nothing is written then.
    """
    if out.resolve() in {part.resolve() for part in parts}:
        raise MergeError(f"--out {out} is one of the gradebooks to merge")
    header, rows, seen = None, [], {}
    feedback: dict[str, Path] = {}
    for part in parts:
        try:
            with open(part, newline="", encoding="utf-8") as file:
                table = list(csv.reader(file))
        except OSError as error:
            raise MergeError(f"cannot read {part}: {error.strerror}") from None
        if not table or table[0][:1] != ["submission"] or table[0][-3:] != ["total", "max", "status"]:
            raise MergeError(f"{part} is not a gradebook of course-lab grade")
        if header is None:
            header = table[0]
        elif table[0] != header:
            raise MergeError(f"{part} has other columns than {parts[0]} (another lab?): {table[0]} != {header}")
        for row in table[1:]:
            if row[0] in seen:
                raise MergeError(f"{row[0]} is in both {seen[row[0]]} and {part}")
            seen[row[0]] = part
            rows.append(row)
        folder = feedback_folder(part)
        for path in sorted(folder.glob("*.md")) if folder.is_dir() else ():
            if path.name in feedback:
                raise MergeError(f"feedback {path.name} is in both {feedback[path.name].parent} and {folder}")
            feedback[path.name] = path
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="", encoding="utf-8") as file:
        writer = csv.writer(file)
        writer.writerow(header or [])
        writer.writerows(rows)
    target = feedback_folder(out)
    target.mkdir(parents=True, exist_ok=True)
    for name, path in feedback.items():
        (target / name).write_bytes(path.read_bytes())
    return len(rows)
