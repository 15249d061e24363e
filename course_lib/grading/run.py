"""Run one prepared notebook with nbval, in a fresh folder, within time limits.

Each run gets its own temporary folder::

    <run>/pytest.ini        empty: the project's pytest configuration is not used
    <run>/record.jsonl      written by :mod:`course_lib.grading.recorder`
    <run>/pytest.log        pytest's own output, for diagnosing a grader error
    <run>/work/<lab>.ipynb  the prepared notebook; the kernel's working folder,
                            with copies of the lab's sibling data files

pytest runs with this interpreter (``sys.executable``) and no plugins but
nbval and the recorder, and nbval starts a kernel of this same environment
(``--nbval-current-env``). Every cell is bounded by the cell time limit (nbval
interrupts it); the whole run is bounded too, and when it overruns, pytest, the
kernel and anything the submission started are killed. The folder is removed
afterwards; the submitted file itself is never touched.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

from .notebooks import Lab
from .prepare import PreparedSubmission
from .processes import RUN_TOKEN_VARIABLE, end_marked_processes, kill_process_group, new_run_token

__all__ = ["CellOutcome", "RunOptions", "RunRecord", "copy_data_files", "run_prepared"]

#: Files next to a lab that are never copied into the working folder: notebooks and
#: Python sources (the labs' own sources hold the solutions).
_NOT_DATA_SUFFIXES = {".ipynb", ".py", ".pyc"}


@dataclass(frozen=True)
class RunOptions:
    """Time limits of one run.

    Attributes
    ----------
    cell_timeout : float
        Seconds one cell may run before it is interrupted (it then fails).
    total_timeout : float or None
        Seconds the whole run may take before everything is killed. ``None``:
        kernel start-up allowance plus, per code cell, the cell limit and a margin.
    kernel_startup_timeout : float
        Seconds the kernel may take to start.
    """

    cell_timeout: float = 60.0
    total_timeout: float | None = None
    kernel_startup_timeout: float = 60.0

    def limit_for(self, code_cells: int) -> float:
        """The whole-run limit for a notebook with ``code_cells`` code cells."""
        if self.total_timeout is not None:
            return self.total_timeout
        return 2 * self.kernel_startup_timeout + code_cells * (self.cell_timeout + 10.0)


@dataclass(frozen=True)
class CellOutcome:
    """How one code cell of the prepared notebook ran (see :mod:`.recorder` for ``outcome``)."""

    index: int
    outcome: str
    stdout: str = ""
    ename: str = ""
    evalue: str = ""
    message: str = ""
    seconds: float = 0.0
    kernel_exit: int | None = None
    grade_id: str | None = None

    @property
    def passed(self) -> bool:
        """Whether the cell executed without error."""
        return self.outcome == "passed"


@dataclass
class RunRecord:
    """What one run produced.

    Attributes
    ----------
    cells : dict
        Code-cell index -> :class:`CellOutcome`, for the cells that ran.
    setup_error : str or None
        Why the kernel could not start, if it could not.
    finished : bool
        Whether pytest got to the end of the notebook.
    timed_out : bool
        Whether the whole-run limit was hit (and everything killed).
    limit : float
        The whole-run limit that applied, in seconds.
    log_tail : str
        The end of pytest's output.
    seconds : float
        Wall time of the run.
    """

    cells: dict[int, CellOutcome] = field(default_factory=dict)
    setup_error: str | None = None
    finished: bool = False
    timed_out: bool = False
    limit: float = 0.0
    log_tail: str = ""
    seconds: float = 0.0


def copy_data_files(lab_folder: Path, work: Path) -> list[str]:
    """Copy the regular files next to the lab (no notebooks, Python sources or hidden files) into ``work``."""
    copied = []
    for path in sorted(lab_folder.iterdir()):
        if path.is_file() and not path.name.startswith(".") and path.suffix not in _NOT_DATA_SUFFIXES:
            shutil.copy2(path, work / path.name)
            copied.append(path.name)
    return copied


def _pytest_command(notebook: Path, ini: Path, record: Path, options: RunOptions) -> list[str]:
    return [
        sys.executable, "-m", "pytest", str(notebook),
        "-c", str(ini), "--rootdir", str(ini.parent), "-o", "addopts=", "--noconftest",
        "-p", "no:cacheprovider", "-p", "nbval.plugin", "-p", "course_lib.grading.recorder",
        "--nbval", "--nbval-current-env",
        f"--nbval-cell-timeout={options.cell_timeout:g}",
        f"--nbval-kernel-startup-timeout={options.kernel_startup_timeout:g}",
        f"--grading-record={record}", "-q", "--color=no",
    ]


def _environment(token: str) -> dict[str, str]:
    environment = {name: value for name, value in os.environ.items()
                   if name not in ("PYTEST_ADDOPTS", "PYTEST_PLUGINS")}
    environment.update({
        "PYTEST_DISABLE_PLUGIN_AUTOLOAD": "1",  # only the plugins named on the command line
        "PYTHONDONTWRITEBYTECODE": "1",
        RUN_TOKEN_VARIABLE: token,
    })
    return environment


def _read_record(path: Path, record: RunRecord) -> None:
    if not path.exists():
        return
    for line in path.read_text(encoding="utf-8", errors="replace").splitlines():
        try:
            event = json.loads(line)
        except json.JSONDecodeError:  # a line cut short by a kill
            continue
        kind = event.get("event")
        if kind == "cell" and isinstance(event.get("index"), int):
            record.cells[event["index"]] = CellOutcome(
                event["index"], str(event.get("outcome", "internal")), str(event.get("stdout", "")),
                str(event.get("ename", "")), str(event.get("evalue", "")), str(event.get("message", "")),
                float(event.get("seconds", 0.0)),
                event["kernel_exit"] if isinstance(event.get("kernel_exit"), int) else None,
                event["grade_id"] if isinstance(event.get("grade_id"), str) else None)
        elif kind == "setup error":
            record.setup_error = str(event.get("message", ""))
        elif kind == "finished":
            record.finished = True


def run_prepared(prepared: PreparedSubmission, lab: Lab, options: RunOptions) -> RunRecord:
    """Run ``prepared`` with nbval and collect every cell's outcome.

    Parameters
    ----------
    prepared : PreparedSubmission
        The notebook to run.
    lab : Lab
        Its lab (for the notebook's file name and the data files next to it).
    options : RunOptions
        Time limits.

    Returns
    -------
    RunRecord
    """
    record = RunRecord(limit=options.limit_for(len(prepared.notebook.cells)))
    token = new_run_token()
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="course-lab-grade-", ignore_cleanup_errors=True) as folder:
        run = Path(folder)
        work = run / "work"
        work.mkdir()
        copy_data_files(lab.path.parent, work)
        notebook = work / lab.path.name
        nbformat.write(prepared.notebook, notebook)
        ini = run / "pytest.ini"
        ini.write_text("[pytest]\n", encoding="utf-8")
        record_path, log_path = run / "record.jsonl", run / "pytest.log"
        with open(log_path, "wb") as log:
            process = subprocess.Popen(
                _pytest_command(notebook, ini, record_path, options), cwd=run, env=_environment(token),
                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
            try:
                process.wait(timeout=record.limit)
            except subprocess.TimeoutExpired:
                record.timed_out = True
                kill_process_group(process)
            finally:
                end_marked_processes(token)
                process.wait()
        _read_record(record_path, record)
        record.log_tail = log_path.read_text(encoding="utf-8", errors="replace")[-3000:]
    record.seconds = time.monotonic() - start
    return record
