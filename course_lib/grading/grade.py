"""Grade submissions: read, match, run, and turn the cells' outcomes into points.

Status values of a graded submission (the gradebook's ``status`` column):

``ok``
    Graded: every check ran (or scored zero for a stated reason).
``not found``, ``not a notebook``, ``invalid JSON``
    The file could not be read as a notebook.
``wrong lab``
    None of the lab's exercise or check ids is in it and it shares little else with the lab.
``ids missing``
    It resembles the lab, but none of its cells carries an exercise or check id.
``environment broken``
    The kernel could not start, or could not import what the lab imports
    (``course_lib``, ``control``, ...): a problem of the grading machine, not the student.
``kernel died``
    The kernel stopped part-way (a crash, ``exit()``, or a cell that would not
    stop at the time limit); checks after that point scored zero.
``timed out``
    The whole notebook overran its time limit and was killed; checks it had
    not reached scored zero.
``unreadable``
    The file exists but cannot be read (permissions).
``grader error``
    The grader itself failed on this submission (details in the feedback).
"""

from __future__ import annotations

import signal
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

from .notebooks import Lab, UnreadableSubmission, read_submission
from .prepare import PreparedSubmission, check_same_lab, prepare_submission
from .run import RunOptions, RunRecord, run_prepared

__all__ = ["CheckResult", "OK", "SubmissionGrade", "grade_submission", "grade_submissions"]

OK = "ok"
_VERDICT_MARKS = ("✅", "❌", "⏳")
#: Statuses after which the cells' outcomes say nothing about the student's work.
_NOTHING_TO_SCORE = ("environment broken", "grader error")
#: Errors by which a check says the answer is wrong; their message is the hint.
_HINT_ERRORS = ("CheckFailed", "AssertionError")


@dataclass(frozen=True)
class CheckResult:
    """The outcome of one check for one submission.

    Attributes
    ----------
    grade_id : str
    points : float
        Points earned.
    max_points : float
        Points the check is worth.
    verdict : str
        The check's printed verdict line (``✅ ...``, ``❌ ...``), if it printed one.
    problem : str
        Why it failed: the check's hint or error, or why it did not run.
    """

    grade_id: str
    points: float
    max_points: float
    verdict: str = ""
    problem: str = ""


@dataclass
class SubmissionGrade:
    """Everything known about one graded submission.

    Attributes
    ----------
    path : Path
        The submitted file, as given.
    status : str
        ``"ok"`` or why it could not be graded (see the module's docstring).
    detail : str
        One sentence explaining a status other than ``ok``.
    checks : list of CheckResult or None
        One per check of the lab in source order; ``None`` when nothing could be run.
    cell_problems : list of str
        Errors and timeouts in the student's own cells.
    notes : list of str
        What the grader changed in the notebook (e.g. a check cell put back).
    seconds : float
        Wall time spent on it.
    """

    path: Path
    status: str
    detail: str = ""
    checks: list[CheckResult] | None = None
    cell_problems: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0

    @property
    def graded(self) -> bool:
        """Whether the status is ``ok``."""
        return self.status == OK

    @property
    def total(self) -> float | None:
        """Points earned, or ``None`` when nothing could be run."""
        return None if self.checks is None else sum(check.points for check in self.checks)


def _verdict_line(stdout: str) -> str:
    return next((line.strip() for line in stdout.splitlines() if line.strip().startswith(_VERDICT_MARKS)), "")


def _unanswered(prepared: PreparedSubmission, record: RunRecord) -> set[str]:
    """Exercise ids whose cell still raises the release's NotImplementedError placeholder."""
    unanswered = set()
    for index, role in enumerate(prepared.roles):
        outcome = record.cells.get(index)
        if (role.kind == "student" and role.exercise and outcome is not None and outcome.outcome == "error"
                and outcome.ename == "NotImplementedError"):
            unanswered.add(role.exercise)
    return unanswered


def _check_results(lab: Lab, prepared: PreparedSubmission, record: RunRecord, cell_timeout: float) -> list[CheckResult]:
    results = []
    unanswered = _unanswered(prepared, record)
    for item in lab.items:
        missing = prepared.missing_exercises.get(item.grade_id)
        index = prepared.check_index(item.grade_id)
        outcome = record.cells.get(index) if index is not None else None
        if missing is not None:
            results.append(CheckResult(item.grade_id, 0.0, item.points, problem=missing))
        elif outcome is None:
            results.append(CheckResult(item.grade_id, 0.0, item.points, problem="the check did not run "
                                       "(the notebook stopped before it)."))
        elif outcome.passed:
            results.append(CheckResult(item.grade_id, item.points, item.points, _verdict_line(outcome.stdout)))
        else:
            if item.grade_id in unanswered:
                problem = "not answered yet: the exercise cell still raises NotImplementedError."
            elif outcome.outcome == "timeout":
                problem = f"the check did not finish within {cell_timeout:g} s."
            elif outcome.outcome == "error" and outcome.ename in _HINT_ERRORS:
                problem = outcome.evalue  # the check's hint
            elif outcome.outcome == "error":
                problem = f"{outcome.ename}: {outcome.evalue}"
            else:
                problem = "the check could not run to its end: the kernel had stopped."
            results.append(CheckResult(item.grade_id, 0.0, item.points, _verdict_line(outcome.stdout), problem))
    return results


def _cell_problems(prepared: PreparedSubmission, record: RunRecord, cell_timeout: float) -> list[str]:
    problems = []
    for index, role in enumerate(prepared.roles):
        outcome = record.cells.get(index)
        if role.kind != "student" or outcome is None or outcome.passed:
            continue
        if outcome.outcome == "timeout":
            problems.append(f"{role.describe()}: did not finish within {cell_timeout:g} s and was interrupted.")
        elif outcome.outcome == "error":
            problems.append(f"{role.describe()}: {outcome.ename}: {outcome.evalue}")
        elif outcome.outcome == "internal":
            problems.append(f"{role.describe()}: the grader could not run it ({outcome.message})")
    return problems


def _run_status(prepared: PreparedSubmission, record: RunRecord, options: RunOptions) -> tuple[str, str]:
    if record.setup_error is not None:
        return "environment broken", f"the kernel did not start: {record.setup_error}"
    probe = record.cells.get(0)
    if probe is not None and not probe.passed:
        reason = f"{probe.ename}: {probe.evalue}" if probe.ename else probe.message
        return "environment broken", f"the grading kernel cannot import what the lab needs ({reason})"
    numbering = [index for index, outcome in record.cells.items()
                 if index >= len(prepared.roles) or outcome.grade_id != prepared.roles[index].grade_id]
    if numbering:
        return "grader error", (f"nbval's cell {numbering[0]} is not the cell the grader put there; "
                                "the results cannot be matched to the checks")
    if record.timed_out:
        return "timed out", (f"the notebook did not finish within {record.limit:g} s and was stopped; "
                             "checks it had not reached score zero")
    for index in sorted(record.cells):
        outcome = record.cells[index]
        if outcome.outcome == "kernel stopped":
            where = prepared.roles[index].describe() if index < len(prepared.roles) else f"cell {index}"
            if "Timeout" in outcome.message and outcome.kernel_exit in (None, -signal.SIGKILL):
                why = f"did not stop at the time limit of {options.cell_timeout:g} s, so the kernel was killed"
            else:
                code = "" if outcome.kernel_exit is None else f", exit code {outcome.kernel_exit}"
                why = f"stopped the kernel (a crash, exit(), or running out of memory{code})"
            return "kernel died", f"{where} {why}; the checks after it score zero"
    if not record.finished or probe is None:
        return "grader error", "the grader's notebook run ended unexpectedly: " + record.log_tail[-500:].strip()
    return OK, ""


def grade_submission(lab: Lab, path: Path, options: RunOptions) -> SubmissionGrade:
    """Grade one submitted file against ``lab``.

    Never raises for anything about the file: what goes wrong is its status.
    The file is only read; all work happens on a copy in a temporary folder.

    Parameters
    ----------
    lab : Lab
        The instructor's lab.
    path : Path
        The submitted file.
    options : RunOptions
        Time limits.

    Returns
    -------
    SubmissionGrade
    """
    start = time.monotonic()
    try:
        grade = _grade(lab, path, options)
    except UnreadableSubmission as refusal:
        grade = SubmissionGrade(path, refusal.status, refusal.detail)
    except Exception as error:  # keep grading the others; the instructor sees this one's reason
        grade = SubmissionGrade(path, "grader error", f"{type(error).__name__}: {error}")
    grade.seconds = time.monotonic() - start
    return grade


def _grade(lab: Lab, path: Path, options: RunOptions) -> SubmissionGrade:
    submission = read_submission(path)
    check_same_lab(lab, submission)
    prepared = prepare_submission(lab, submission)
    record = run_prepared(prepared, lab, options)
    status, detail = _run_status(prepared, record, options)
    checks = None if status in _NOTHING_TO_SCORE else _check_results(lab, prepared, record, options.cell_timeout)
    return SubmissionGrade(path, status, detail, checks, _cell_problems(prepared, record, options.cell_timeout),
                           list(prepared.notes))


def grade_submissions(lab: Lab, paths: Sequence[Path], options: RunOptions, jobs: int = 1,
                      on_done: Callable[[int, SubmissionGrade], None] | None = None) -> list[SubmissionGrade]:
    """Grade many submissions, ``jobs`` at a time.

    Parameters
    ----------
    lab : Lab
        The instructor's lab.
    paths : sequence of Path
        The submitted files.
    options : RunOptions
        Time limits.
    jobs : int
        How many submissions run at once (each in its own pytest and kernel processes).
    on_done : callable, optional
        Called as ``on_done(index, grade)`` as each submission is finished
        (in the order they finish), e.g. to show progress.

    Returns
    -------
    list of SubmissionGrade
        In the order of ``paths``.
    """
    grades: list[SubmissionGrade | None] = [None] * len(paths)
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        futures = {pool.submit(grade_submission, lab, path, options): index for index, path in enumerate(paths)}
        for future in as_completed(futures):
            index = futures[future]
            grades[index] = future.result()
            if on_done is not None:
                on_done(index, grades[index])
    return [grade for grade in grades if grade is not None]
