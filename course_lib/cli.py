"""The ``course-lab`` command: release student versions of labs and grade submissions.

::

    course-lab release LAB.ipynb [LAB.ipynb ...] --out DIR
    course-lab grade SOURCE.ipynb SUBMISSION [SUBMISSION ...] --out grades.csv [--timeout S] [--jobs N]

Exit codes: 0 done (every submission graded, whatever the scores); 1 some
submissions could not be graded (see their ``status``); 2 bad arguments, a
lab that cannot be used, or outputs that would overwrite inputs.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from . import __version__
from .grading import (
    LabError, ReleaseError, RunOptions, SubmissionGrade, feedback_folder, grade_submissions, load_lab, release_labs,
    submission_labels, write_feedback, write_gradebook,
)
from .grading.gradebook import feedback_names, format_points

__all__ = ["build_parser", "main"]

EXIT_OK, EXIT_UNGRADED, EXIT_USAGE = 0, 1, 2


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _positive_seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be more than 0 seconds, got {text}")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``course-lab`` and its subcommands."""
    parser = argparse.ArgumentParser(prog="course-lab", description="Release and grade the course's lab notebooks.")
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    release = commands.add_parser(
        "release", help="write the student version of labs (solutions replaced, exercise outputs cleared)",
        description="Write the student version of each lab into DIR under the same file name: solution regions "
                    "replaced by a line raising NotImplementedError, outputs of exercise and check cells cleared, "
                    "everything else kept.")
    release.add_argument("labs", nargs="+", metavar="LAB.ipynb", help="instructor notebooks (executed .ipynb)")
    release.add_argument("--out", required=True, metavar="DIR", help="folder for the student versions "
                         "(not the folder of a lab)")

    grade = commands.add_parser(
        "grade", help="grade submitted notebooks against the instructor's checks",
        description="Run each submission (a copy, in a fresh folder) with the instructor's check cells in place "
                    "of the student's, and write a CSV gradebook and one feedback file per submission.")
    grade.add_argument("source", metavar="SOURCE.ipynb", help="the instructor's notebook of the lab")
    grade.add_argument("submissions", nargs="+", metavar="SUBMISSION", help="submitted notebooks")
    grade.add_argument("--out", required=True, metavar="CSV", help="gradebook to write; feedback goes into "
                       "<CSV stem>-feedback/ next to it")
    grade.add_argument("--timeout", type=_positive_seconds, default=60.0, metavar="SECONDS",
                       help="time limit per cell (default: %(default)g); the whole notebook gets about the "
                            "number of cells times this")
    grade.add_argument("--jobs", type=_positive_int, default=1, metavar="N",
                       help="grade N submissions at once (default: %(default)s)")
    return parser


def _refuse(command: str, message: str) -> int:
    print(f"course-lab {command}: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def _release(args: argparse.Namespace) -> int:
    try:
        released = release_labs([Path(lab) for lab in args.labs], Path(args.out))
    except ReleaseError as error:
        return _refuse("release", str(error))
    for lab in released:
        for warning in lab.warnings:
            print(f"course-lab release: warning: {warning}", file=sys.stderr)
        print(f"{lab.source} -> {Path(args.out) / lab.source.name}")
    return EXIT_OK


def _output_clash(out: Path, lab_path: Path, submissions: Sequence[Path]) -> str | None:
    """Why writing the gradebook or feedback would overwrite an input, or ``None``."""
    inputs = {path.resolve(): path for path in [lab_path, *submissions]}
    if out.is_dir():
        return f"--out {out} is a folder; give the CSV file to write, e.g. {out / 'grades.csv'}"
    if out.resolve() in inputs:
        return f"--out {out} is one of the inputs ({inputs[out.resolve()]}); it would be overwritten"
    folder = feedback_folder(out)
    labels = submission_labels([str(path) for path in submissions])
    for name in feedback_names(labels):
        if (folder / name).resolve() in inputs:
            return f"the feedback file {folder / name} would overwrite an input; choose another --out"
    return None


def _progress_line(done: int, total: int, label: str, grade: SubmissionGrade, max_points: float) -> str:
    score = format_points(grade.total) or "-"
    line = f"[{done}/{total}] {label} {score}/{format_points(max_points)} {grade.status}"
    return line if grade.graded else f"{line} ({grade.detail})"


def _grade(args: argparse.Namespace) -> int:
    try:
        lab = load_lab(Path(args.source))
    except LabError as error:
        return _refuse("grade", str(error))
    out = Path(args.out)
    submissions = [Path(path) for path in args.submissions]
    clash = _output_clash(out, lab.path, submissions)
    if clash is not None:
        return _refuse("grade", clash)
    out.parent.mkdir(parents=True, exist_ok=True)
    labels = submission_labels(args.submissions)
    finished = 0

    def show_progress(index: int, grade: SubmissionGrade) -> None:
        nonlocal finished
        finished += 1
        print(_progress_line(finished, len(submissions), labels[index], grade, lab.max_points),
              file=sys.stderr, flush=True)

    options = RunOptions(cell_timeout=args.timeout)
    grades = grade_submissions(lab, submissions, options, jobs=args.jobs, on_done=show_progress)
    write_gradebook(out, lab, labels, grades)
    write_feedback(feedback_folder(out), lab, labels, grades)
    ungraded = [label for label, grade in zip(labels, grades) if not grade.graded]
    print(f"course-lab grade: {len(grades) - len(ungraded)} of {len(grades)} submissions graded; "
          f"gradebook {out}, feedback in {feedback_folder(out)}", file=sys.stderr)
    if ungraded:
        print(f"course-lab grade: not graded: {', '.join(ungraded)} (see the status column)", file=sys.stderr)
        return EXIT_UNGRADED
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``course-lab`` with ``argv`` (default: the command line); return the exit code."""
    args = build_parser().parse_args(argv)
    return _release(args) if args.command == "release" else _grade(args)


if __name__ == "__main__":
    sys.exit(main())
